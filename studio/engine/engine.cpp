// The studio engine (engine.h; docs/DESIGN.md, 14).
#include "engine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "superclothoid/fitting/fit.h"
#include "superclothoid/geometry/curves_file.h"
#include "superclothoid/geometry/input_error.h"
#include "superclothoid/geometry/json_view.h"
#include "superclothoid/io/scene_io.h"
#include "superclothoid/physics/limits.h"
#include "superclothoid/pipeline/animate.h"

#ifndef SUPERCLOTHOID_VERSION
#define SUPERCLOTHOID_VERSION "0.1.0"
#endif

namespace sc::studio {
using namespace sc::geometry;
using namespace sc::physics;
using nlohmann::json;

namespace {

#ifdef __EMSCRIPTEN__
constexpr const char* kFlavour = " (wasm)";
#else
constexpr const char* kFlavour = " (native)";
#endif

// The bound on one advance() call, wall clock: the page stays responsive even when a scene
// asks for far more work than real time allows (the call returns RunStopped's line).
constexpr double kAdvanceWallSeconds = 10.0;
// The most one advance() call may simulate (a page asks for a frame's worth).
constexpr double kMaxAdvance = 3600.0;
// The renderer's margin around a derived canvas (render::RenderOptions::margin), px.
constexpr double kRenderMargin = 40.0;

std::string errorJson(const std::string& message) {
  return json{{"ok", false}, {"error", message}}.dump();
}

}  // namespace

std::string version() { return std::string(SUPERCLOTHOID_VERSION) + kFlavour; }

std::string fitStrokeJson(const std::string& pointsJson, const std::string& optionsJson) {
  try {
    const JsonView::Document pointsDoc = JsonView::parseString(pointsJson, "points");
    const std::vector<Vec2> points = pointsDoc.root().points();
    fitting::FitOptions options;
    bool closed = false;
    const JsonView::Document optionsDoc =
        JsonView::parseString(optionsJson.empty() ? std::string("{}") : optionsJson, "options");
    const JsonView o = optionsDoc.root();
    o.requireObject();
    o.requireKeys({"model", "tolerance", "closed"});
    if (const auto m = o.find("model")) {
      const std::string name = m->string();
      const std::optional<CurveModel> model = parseCurveModel(name);
      if (!model)
        throw InputError("options", m->path(),
                         "expected \"clothoid\", \"arcs\" or \"polyline\", got \"" + name + "\"");
      options.model = *model;
    }
    if (const auto t = o.find("tolerance")) options.tolerance = t->positiveNumber();
    closed = o.boolean("closed", false);
    if (const std::string problem = options.validate(); !problem.empty())
      throw InputError("options", "", problem);

    const auto start = std::chrono::steady_clock::now();
    const fitting::StrokeFit fit = fitting::fitStroke(points, options, closed);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (fit.status == fitting::FitStatus::Skipped || fit.pieces.empty())
      return errorJson("points: " +
                       (fit.message.empty() ? std::string("nothing to fit") : fit.message));
    json pieces = json::array();
    for (const CurveRecord& piece : fit.pieces) pieces.push_back(toJson(piece));
    return json{{"ok", true},
                {"curve", pieces.front()},
                {"pieces", pieces},
                {"status", fitting::fitStatusName(fit.status)},
                {"message", fit.message},
                {"rmsPx", fit.rmsError},
                {"maxPx", fit.maxError},
                {"segments", fit.segments},
                {"ms", ms}}
        .dump();
  } catch (const std::exception& e) {
    return errorJson(e.what());
  }
}

std::string sceneFromSketchJson(const std::string& sketchJson, const std::string& optionsJson) {
  // assembleScene reads a file (its extension says what it is): the sketch goes through one,
  // in the temporary folder (emscripten's in-memory file system in the WebAssembly build), and
  // messages name it "sketch" as the studio knows it.
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / "superclothoid-studio-sketch.json";
  const std::string source = file.string();
  try {
    pipeline::AnimateOptions options;
    const JsonView::Document optionsDoc =
        JsonView::parseString(optionsJson.empty() ? std::string("{}") : optionsJson, "options");
    const JsonView o = optionsDoc.root();
    o.requireObject();
    o.requireKeys({"tolerance", "gust", "gust_strength", "duration", "fps", "world_height",
                   "integrator", "accuracy", "strict", "safety"});
    if (const auto v = o.find("tolerance")) options.tolerance = v->positiveNumber();
    options.gust = o.boolean("gust", options.gust);
    if (const auto v = o.find("gust_strength")) options.gustStrength = v->nonNegativeNumber();
    if (const auto v = o.find("duration")) options.duration = v->positiveNumber();
    if (const auto v = o.find("fps")) options.fps = v->positiveNumber();
    if (const auto v = o.find("world_height")) options.worldHeight = v->positiveNumber();
    if (const auto v = o.find("accuracy")) options.accuracy = v->positiveNumber();
    if (const auto v = o.find("integrator")) {
      options.integrator = parseIntegrator(v->string());
      if (!options.integrator)
        throw InputError(
            "options", v->path(),
            "expected \"semi-implicit\" or \"implicit-midpoint\", got \"" + v->string() + "\"");
    }
    options.strict = o.boolean("strict", options.strict);
    if (const auto v = o.find("safety")) options.safety = v->positiveNumber();
    {
      std::ofstream out(file, std::ios::binary | std::ios::trunc);
      out << sketchJson;
      if (!out) throw InputError("sketch", "", "cannot write " + source);
    }
    options.input = file;
    std::vector<std::string> notes;
    std::vector<pipeline::StageReport> stages;
    const SceneDef scene = pipeline::assembleScene(options, notes, stages);
    std::filesystem::remove(file);
    return json{{"ok", true}, {"scene", io::sceneToJson(scene)}, {"notes", notes}}.dump();
  } catch (const std::exception& e) {
    std::error_code ec;
    std::filesystem::remove(file, ec);
    std::string message = e.what();
    if (message.rfind(source, 0) == 0) message = "sketch" + message.substr(source.size());
    return errorJson(message);
  }
}

// The grab spring (docs/DESIGN.md, 14): a point force F = k (x - r(s)) - c r'(s) on the
// world's point-force list, recomputed before every piece of at most the scene's dt. It is
// explicit in the spring, so k is capped where the step stays stable for the point's
// effective mass m (k h^2 / m <= 1/4, from the mass matrix), and c = 2 sqrt(k m) is critical
// damping (c h / m <= 1). The world accounts its work like any load (the energy guard).
struct Simulation::State {
  std::string text;  // the scene loaded, for reset()
  SceneDef scene;
  std::unique_ptr<World> world;
  std::shared_ptr<ConstraintContactHook> hook;
  long long frame = 0;  // last frame time k / fps the world landed on
  bool grabbed = false;
  std::size_t rod = 0;
  double s = 0.0;
  Vec2 target{0.0, 0.0};
  double stiffness = 0.0;
  std::optional<std::size_t> force;  // index into the world's point forces
  double viewMin[2] = {0.0, 0.0}, viewMax[2] = {1.0, 1.0};
  double canvas[2] = {0.0, 0.0};

  // The world's point-force list. World only exposes it read-only; the object itself is not
  // const (the world is ours), so changing the grab force in place is well defined and
  // needs no change to the physics library.
  std::vector<PointForce>& forces() {
    return const_cast<std::vector<PointForce>&>(world->pointForces());
  }

  void setGrabForce() {
    if (!force) return;
    PointForce& f = forces()[*force];
    f.rod = rod;
    f.s = s;
    f.force = Vec2(0.0, 0.0);
    if (!grabbed) return;
    const Rod& r = world->rod(rod);
    const Vec2 p = r.position(s);
    const AngleBasisCurve::Jacobian J = r.positionJacobian(s);
    const std::vector<int> free = r.freeIndices();
    if (free.empty() || J.cols() != static_cast<Eigen::Index>(r.size())) return;
    const Eigen::Vector2d v = J * r.velocities();
    // The inverse effective mass of the point over the free coordinates: J_F M_FF^-1 J_F^T.
    const RodDynamics d = r.evaluate(world->gravity(), world->time());
    const auto nf = static_cast<Eigen::Index>(free.size());
    Eigen::MatrixXd M(nf, nf);
    Eigen::MatrixXd JF(2, nf);
    for (Eigen::Index a = 0; a < nf; ++a) {
      JF.col(a) = J.col(free[a]);
      for (Eigen::Index b = 0; b < nf; ++b) M(a, b) = d.mass(free[a], free[b]);
    }
    const Eigen::Matrix2d G = JF * M.llt().solve(JF.transpose());
    const double gMax = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(G).eigenvalues().maxCoeff();
    if (!(gMax > 0.0) || !std::isfinite(gMax)) return;  // the point cannot move
    const double mEff = 1.0 / gMax;
    const double h = scene.dt;
    const double k = std::min(stiffness, 0.25 * mEff / (h * h));
    const double c = 2.0 * std::sqrt(k * mEff);
    const Vec2 F = k * (target - p) - c * Vec2(v.x(), v.y());
    if (F.allFinite()) f.force = F;
  }
};

Simulation::Simulation() : state_(std::make_unique<State>()) {}
Simulation::~Simulation() = default;

std::string Simulation::load(const std::string& sceneJson) {
  try {
    auto next = std::make_unique<State>();
    const JsonView::Document doc = JsonView::parseString(sceneJson, "scene");
    next->scene = io::parseScene(doc.root());
    next->scene.source = "scene";
    if (const std::string why = checkRunLimits(next->scene, 32, RunLimits{}); !why.empty())
      throw InputError("scene", "", why.substr(why.find(": ") + 2));
    next->world = std::make_unique<World>(buildWorld(next->scene));
    next->hook = installConstraintsAndContact(*next->world, next->scene);
    next->text = sceneJson;

    // The renderer's frame (render/src/frame_drawing.cpp, canvasMapping): the scene's canvas,
    // else the rods' box at t = 0 and the drawing's shapes plus the margin.
    const SceneDef& sc = next->scene;
    const double ppm = sc.pixelsPerMeter;
    if (sc.width > 0.0 && sc.height > 0.0) {
      next->viewMin[0] = 0.0;
      next->viewMin[1] = 0.0;
      next->viewMax[0] = sc.width / ppm;
      next->viewMax[1] = sc.height / ppm;
      next->canvas[0] = sc.width;
      next->canvas[1] = sc.height;
    } else {
      bool first = true;
      double lo[2] = {0.0, 0.0}, hi[2] = {0.0, 0.0};
      auto extend = [&](const Vec2& p) {
        for (int a = 0; a < 2; ++a) {
          lo[a] = first ? p[a] : std::min(lo[a], p[a]);
          hi[a] = first ? p[a] : std::max(hi[a], p[a]);
        }
        first = false;
      };
      for (const Rod& r : next->world->rods())
        for (const Vec2& p : r.sample(8 * r.elementCount() + 1)) extend(p);
      for (const Shape& shape : sc.render.shapes)
        for (const ShapePath& path : shape.paths)
          for (const Vec2& p : path.points) extend(p);
      const double w0 = std::max(16.0, std::ceil((hi[0] - lo[0]) * ppm + 2.0 * kRenderMargin));
      const double h0 = std::max(16.0, std::ceil((hi[1] - lo[1]) * ppm + 2.0 * kRenderMargin));
      next->viewMin[0] = lo[0] - kRenderMargin / ppm;
      next->viewMax[1] = hi[1] + kRenderMargin / ppm;
      next->viewMax[0] = next->viewMin[0] + w0 / ppm;
      next->viewMin[1] = next->viewMax[1] - h0 / ppm;
      next->canvas[0] = w0;
      next->canvas[1] = h0;
    }
    state_ = std::move(next);
    return "";
  } catch (const std::exception& e) {
    return e.what();
  }
}

std::string Simulation::advance(double seconds) {
  State& st = *state_;
  if (!st.world) return "no scene loaded";
  if (!std::isfinite(seconds) || seconds < 0.0 || seconds > kMaxAdvance)
    return "advance: expected seconds in [0, " + readableNumber(kMaxAdvance) + "], got " +
           readableNumber(seconds);
  try {
    World& world = *st.world;
    const SceneDef& sc = st.scene;
    const double target = world.time() + seconds;
    // Landing tolerance: a frame time within this of the target is the target (the caller
    // sums 1/fps in floating point; simulateScene computes k / fps).
    const double eps = 1e-12 * std::max(1.0, std::abs(target));
    // The step budget of this call, as simulateScene's for a run of `seconds`.
    const double nominal = seconds / sc.dt;
    world.options().maxAttempts =
        world.stats().attempts + static_cast<long long>(std::max(1e5, 100.0 * nominal));
    world.options().deadline = std::chrono::steady_clock::now() +
                               std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                   std::chrono::duration<double>(kAdvanceWallSeconds));
    while (target - world.time() > eps) {
      const double frameTime = static_cast<double>(st.frame + 1) / sc.fps;
      double next = target;
      bool onFrame = false;
      if (frameTime <= target + eps) {
        next = frameTime;
        onFrame = true;
      }
      if (st.grabbed && next - world.time() > sc.dt) {
        next = world.time() + sc.dt;
        onFrame = false;
      }
      st.setGrabForce();
      world.advanceTo(next);
      if (onFrame) ++st.frame;
    }
    return "";
  } catch (const std::exception& e) {
    return e.what();
  }
}

double Simulation::time() const { return state_->world ? state_->world->time() : 0.0; }

double Simulation::steps() const {
  return state_->world ? static_cast<double>(state_->world->stats().steps) : 0.0;
}

int Simulation::rodCount() const {
  return state_->world ? static_cast<int>(state_->world->rods().size()) : 0;
}

std::vector<double> Simulation::centreline(int rod, int samplesPerElement) const {
  std::vector<double> out;
  if (!state_->world || rod < 0 || rod >= rodCount()) return out;
  const Rod& r = state_->world->rod(static_cast<std::size_t>(rod));
  const std::size_t per = static_cast<std::size_t>(std::clamp(samplesPerElement, 1, 256));
  const std::vector<Vec2> points = r.sample(per * r.elementCount() + 1);
  out.reserve(2 * points.size());
  for (const Vec2& p : points) {
    out.push_back(p.x());
    out.push_back(p.y());
  }
  return out;
}

std::string Simulation::viewJson() const {
  const State& st = *state_;
  return json{{"xmin", st.viewMin[0]},
              {"ymin", st.viewMin[1]},
              {"xmax", st.viewMax[0]},
              {"ymax", st.viewMax[1]},
              {"pixels_per_meter", st.scene.pixelsPerMeter},
              {"width", st.canvas[0]},
              {"height", st.canvas[1]}}
      .dump();
}

std::string Simulation::pick(double x, double y, double radius) const {
  if (!state_->world || !std::isfinite(x) || !std::isfinite(y) || !(radius >= 0.0)) return "";
  const Vec2 p(x, y);
  double best = std::numeric_limits<double>::infinity(), bestS = 0.0;
  int bestRod = -1;
  // The nearest point of each rod's centreline sampled 32 times per element (the chord's
  // sagitta is then far below a pointer's pixel).
  for (std::size_t i = 0; i < state_->world->rods().size(); ++i) {
    const Rod& r = state_->world->rod(i);
    const std::size_t count = 32 * r.elementCount() + 1;
    const std::vector<Vec2> pts = r.sample(count);
    const double ds = r.length() / static_cast<double>(count - 1);
    for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
      const Vec2 d = pts[k + 1] - pts[k];
      const double dd = d.squaredNorm();
      const double u = dd > 0.0 ? std::clamp((p - pts[k]).dot(d) / dd, 0.0, 1.0) : 0.0;
      const double dist = (pts[k] + u * d - p).norm();
      if (dist < best) {
        best = dist;
        bestS = (static_cast<double>(k) + u) * ds;
        bestRod = static_cast<int>(i);
      }
    }
  }
  if (bestRod < 0 || best > radius) return "";
  return json{{"rod", bestRod}, {"s", bestS}, {"distance", best}}.dump();
}

std::string Simulation::grab(int rod, double s, double x, double y, double stiffness) {
  State& st = *state_;
  if (!st.world) return "no scene loaded";
  if (rod < 0 || rod >= rodCount())
    return "grab: no rod " + std::to_string(rod) + " (the scene has " + std::to_string(rodCount()) +
           ")";
  const double L = st.world->rod(static_cast<std::size_t>(rod)).length();
  if (!std::isfinite(s) || s < 0.0 || s > L)
    return "grab: s must be in [0, " + readableNumber(L) + "] m, got " + readableNumber(s);
  if (!std::isfinite(x) || !std::isfinite(y)) return "grab: the target must be finite";
  if (!std::isfinite(stiffness) || !(stiffness > 0.0) || stiffness > limits::kMaxForce)
    return "grab: stiffness must be in (0, " + readableNumber(limits::kMaxForce) + "] N/m, got " +
           readableNumber(stiffness);
  st.grabbed = true;
  st.rod = static_cast<std::size_t>(rod);
  st.s = s;
  st.target = Vec2(x, y);
  st.stiffness = stiffness;
  if (!st.force) {
    st.world->addPointForce(PointForce{st.rod, s, Vec2(0.0, 0.0), 0.0, 0.0, 1e300});
    st.force = st.world->pointForces().size() - 1;
  }
  return "";
}

void Simulation::drag(double x, double y) {
  if (std::isfinite(x) && std::isfinite(y)) state_->target = Vec2(x, y);
}

void Simulation::release() {
  state_->grabbed = false;
  state_->setGrabForce();  // zero
}

std::string Simulation::reset() {
  if (state_->text.empty()) return "no scene loaded";
  const std::string text = state_->text;
  return load(text);
}

const SceneDef* Simulation::scene() const { return state_->world ? &state_->scene : nullptr; }
const World* Simulation::world() const { return state_->world.get(); }

}  // namespace sc::studio
