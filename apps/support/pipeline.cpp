#include "pipeline.h"

#include "model_choice.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>

#include "superclothoid/fitting/fit.h"
#include "superclothoid/fitting/sketch.h"
#include "superclothoid/geometry/curves_file.h"
#include "superclothoid/geometry/input_error.h"
#include "superclothoid/geometry/json_view.h"
#include "superclothoid/physics/inverse_statics.h"
#include "superclothoid/physics/scene.h"
#include "superclothoid/render/render_options.h"
#include "superclothoid/render/sequence.h"
#include "superclothoid/render/trajectory.h"

namespace sc::app {
namespace {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// Default material of a rod made from a sketch stroke: a light stem (20 g/m) whose first
// mode sways at ~0.6-1.7 Hz for 0.3-0.5 m strokes; inverse statics raises EI when the drawing
// needs it to stand.
json defaultMaterial() {
  return {{"EI", 1.5e-3}, {"rhoS", 0.02}, {"damping", 0.01}, {"air", 0.02}};
}

// The strokes of a sketch as rods of a scene: fitted at the requested tolerance with the
// model's own basis (clothoids for super-clothoids, arcs for super-circles, polylines for
// rigid chains), mapped to world metres (y up), clamped at the requested end.
class StrokeRodBuilder {
 public:
  StrokeRodBuilder(const Sketch& sketch, double pixelsPerMeter, double canvasHeight,
                   double tolerance, std::optional<ModelChoice> choice, const Vec2& gravity,
                   const InverseStaticsOptions& statics, std::vector<std::string>& notes)
      : sketch_(sketch),
        ppm_(pixelsPerMeter),
        height_(canvasHeight),
        tolerance_(tolerance),
        choice_(std::move(choice)),
        gravity_(gravity),
        statics_(statics),
        notes_(notes) {}

  // Appends the rods of stroke `index` (one per piece when split at corners) to `rods`,
  // starting from the `spec` object (model, elements, material, ...).
  void add(std::size_t index, const JsonView& spec, json& rods) {
    const SketchStroke& stroke = sketch_.strokes.at(index);
    // --accuracy picks the model and the least element count, unless the scene says.
    const bool chosen = choice_ && !spec.has("model") && !spec.has("elements");
    const std::string modelName =
        chosen ? std::string(rodModelName(choice_->model)) : spec.string("model", "super-clothoid");
    const auto model = parseRodModel(modelName);
    if (!model) spec.at("model").fail("expected \"super-clothoid\", \"super-circle\" or \"rigid-chain\"");
    FitOptions fit;
    fit.model = toCurveModel(*model);
    fit.tolerance = tolerance_;
    if (const auto e = spec.find("elements")) {
      const long long n = e->integer();
      if (n < 1 || n > 1000) e->fail("expected an integer in [1, 1000]");
      fit.segments = static_cast<int>(n);
    }
    const std::string clamp = spec.string("clamp", "first");
    if (clamp != "first" && clamp != "last" && clamp != "lowest")
      spec.at("clamp").fail("expected \"first\", \"last\" or \"lowest\", got \"" + clamp + "\"");

    const auto start = Clock::now();
    StrokeFit result = fitStroke(stroke.points, fit, stroke.closed);
    if (chosen && result.status != FitStatus::Skipped && result.pieces.size() == 1 &&
        result.segments < choice_->elements) {
      // The dynamics needs more elements than the shape: refit with the chosen count.
      fit.segments = elementsForRod(*choice_, result.segments);
      result = fitStroke(stroke.points, fit, stroke.closed);
    }
    fitSeconds_ += since(start);
    const std::string base = stroke.name.empty() ? "stroke" + std::to_string(index) : stroke.name;
    if (result.status == FitStatus::Skipped) {
      notes_.push_back("stroke '" + base + "' skipped: " + result.message);
      return;
    }
    ++strokes_;
    segments_ += result.segments;
    rmsWorst_ = std::max(rmsWorst_, result.rmsError);
    if (result.status != FitStatus::Ok)
      notes_.push_back("stroke '" + base + "': " + result.message);
    if (stroke.closed || (!result.pieces.empty() && result.pieces.front().closed))
      notes_.push_back("stroke '" + base +
                       "' is closed; simulated as an open rod clamped at its first point");
    // The pieces in order from the clamped end, mapped to world metres.
    const double k = 1.0 / ppm_;
    std::vector<AngleBasisCurve> chain;
    for (const CurveRecord& piece : result.pieces)
      chain.push_back(piece.curve.mapped(k, true, Vec2(0.0, height_ * k)));
    const bool reverse =
        clamp == "last" ||
        (clamp == "lowest" && chain.back().nodePositions().back().y() < chain.front().origin().y());
    if (reverse) {
      std::reverse(chain.begin(), chain.end());
      for (AngleBasisCurve& c : chain) c = c.reversed();
    }
    std::vector<json> pieces;
    for (std::size_t p = 0; p < chain.size(); ++p) {
      json rod = spec.raw();
      rod.erase("stroke");
      rod.erase("clamp");
      rod.erase("elements");
      const std::string name = rod.value("name", base);
      rod["name"] = chain.size() == 1 ? name : name + "." + std::to_string(p);
      rod["model"] = rodModelName(*model);
      rod["curve"] = toJson(chain[p]);
      if (!rod.contains("material")) rod["material"] = defaultMaterial();
      if (!rod.contains("rest")) rod["rest"] = "inverse-statics";
      if (!rod.contains("color") && stroke.color) rod["color"] = *stroke.color;
      if (!rod.contains("width") && stroke.width) rod["width"] = *stroke.width;
      pieces.push_back(std::move(rod));
    }
    if (chain.size() > 1) gluePieces(*model, chain, pieces, spec);
    for (json& rod : pieces) rods.push_back(std::move(rod));
  }

  // Pieces of a stroke split at corners become rods glued at their joints with the drawn
  // angle (a rigid corner: "glue" with G1 continuity, constraints.h), the first clamped and
  // the others hanging on their parents. Composite inverse statics, from the tip piece to the
  // root: each piece is solved as if clamped at its joint under gravity and the load its
  // children put on its tip (their weight and the moment of their weight about the joint);
  // that load is what the glue transmits at rest, so the drawing is an equilibrium of the
  // glued assembly. The rest curvatures are written explicitly ("rest": [...]). Rigid chains
  // keep the pieces clamped at the joints (their root-spring clamp shift has no explicit form).
  void gluePieces(RodModel model, std::vector<AngleBasisCurve> chain, std::vector<json>& pieces,
                  const JsonView& spec) {
    const bool inverseStatics = pieces.front().value("rest", json("inverse-statics")) == "inverse-statics";
    if (model == RodModel::RigidChain || !inverseStatics) {
      for (std::size_t p = 1; p < pieces.size(); ++p)
        notes_.push_back("rod '" + pieces[p]["name"].get<std::string>() +
                         "' meets the previous piece at a corner; clamped at the joint");
      return;
    }
    // The fit leaves pieces within a fraction of its tolerance of each other at a corner;
    // the glue closes that gap at the first step. Snap each piece onto its parent's end so
    // that the drawing itself satisfies the constraint.
    for (std::size_t p = 1; p < chain.size(); ++p) {
      chain[p].setOrigin(chain[p - 1].nodePositions().back());
      pieces[p]["curve"] = toJson(chain[p]);
    }
    Vec2 tipForce(0.0, 0.0);  // N: the subtree beyond the current joint, acting on it
    double tipTorque = 0.0;   // N m, counter-clockwise
    for (std::size_t p = chain.size(); p-- > 0;) {
      json& rod = pieces[p];
      const JsonView material(rod["material"], spec.source(), spec.path() + ".material");
      Material m;
      m.bendingStiffness = material.number("EI", MaterialDef{}.EI);
      m.massPerLength = material.number("rhoS", MaterialDef{}.rhoS);
      Rod probe(rod["name"].get<std::string>(), model, chain[p], m);
      InverseStaticsOptions options = statics_;
      if (p + 1 < chain.size()) options.loads = {PointLoad{chain[p].length(), tipForce, tipTorque}};
      const InverseStaticsResult r = applyInverseStatics(probe, gravity_, options);
      if (!r.ok) throw InputError(spec.source(), spec.path() + ".material", "inverse statics: " + r.message);
      notes_.push_back(r.message + (p > 0 ? "; glued to the previous piece at the drawn corner" : ""));
      if (r.stiffnessRaised) rod["material"]["EI"] = r.stiffness;
      const Eigen::VectorXd& rest = probe.restCoordinates();
      rod["rest"] = std::vector<double>(rest.data(), rest.data() + rest.size());
      // The subtree's load about this piece's base joint.
      const Vec2 joint = chain[p].origin();
      const Vec2 end = chain[p].nodePositions().back();
      const double mass = m.massPerLength * chain[p].length();
      const Vec2 arm = probe.centerOfMass() - joint;
      auto cross = [](const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); };
      tipTorque += cross(end - joint, tipForce) + mass * cross(arm, gravity_);
      tipForce += mass * gravity_;
      if (p > 0) {
        rod["left_end"] = {{"position", "free"}, {"angle", "free"}};
        constraints_.push_back({{"type", "glue"},
                                {"rod", pieces[p - 1]["name"]},
                                {"s", "end"},
                                {"other", rod["name"]},
                                {"other_s", 0.0},
                                {"continuity", "G1"}});
      }
    }
  }

  const json& constraints() const { return constraints_; }

  std::string summary(std::size_t rods) const {
    std::ostringstream os;
    os << strokes_ << " strokes -> " << rods << " rods, " << segments_
       << " elements, worst RMS " << rmsWorst_ << " px";
    return os.str();
  }
  double seconds() const { return fitSeconds_; }

 private:
  const Sketch& sketch_;
  double ppm_, height_, tolerance_;
  std::optional<ModelChoice> choice_;
  Vec2 gravity_;
  InverseStaticsOptions statics_;
  std::vector<std::string>& notes_;
  json constraints_ = json::array();
  int strokes_ = 0, segments_ = 0;
  double rmsWorst_ = 0.0;
  double fitSeconds_ = 0.0;
};

// A smooth gust: `strength` x weight per length along `direction`, sin^2 in time over
// [from, to], as eight piecewise-constant windows (the simulator's distributed force is
// constant over a window).
void addGust(json& scene, const json& rod, double strength, const Vec2& direction, double from,
             double to) {
  // The rod's mass per length (the physics default when the scene gives no material).
  const json material = rod.value("material", json::object());
  const json rhoSValue = material.is_object() ? material.value("rhoS", json()) : json();
  const double rhoS = rhoSValue.is_number() ? rhoSValue.get<double>() : MaterialDef{}.rhoS;
  const double g = 9.81;
  const Vec2 dir = direction.normalized();
  constexpr int kWindows = 8;
  for (int w = 0; w < kWindows; ++w) {
    const double a = from + (to - from) * w / kWindows;
    const double b = from + (to - from) * (w + 1) / kWindows;
    const double envelope = std::pow(std::sin(std::numbers::pi * (w + 0.5) / kWindows), 2);
    const Vec2 f = strength * envelope * rhoS * g * dir;
    scene["forces"].push_back({{"type", "gust"},
                               {"rod", rod.at("name")},
                               {"force", {f.x(), f.y()}},
                               {"from", a},
                               {"to", b}});
  }
}

}  // namespace

json assembleScene(const AnimateOptions& options, std::vector<std::string>& notes,
                   std::vector<StageReport>& stages) {
  const std::filesystem::path& input = options.input;
  const std::string ext = lower(input.extension().string());
  json scene;
  std::optional<Sketch> sketch;
  std::filesystem::path baseDir = input.parent_path();
  bool bareSketch = false;
  JsonView::Document doc;
  if (ext == ".svg") {
    sketch = readSketch(input);
    bareSketch = true;
  } else if (ext == ".json") {
    doc = JsonView::parseFile(input);
    const JsonView root = doc.root();
    root.requireObject();
    if (root.has("strokes")) {
      sketch = parseSketchJson(root);
      bareSketch = true;
    } else {
      scene = doc.json;
      if (const auto s = root.find("sketch")) sketch = readSketch(baseDir / s->string());
    }
  } else {
    throw InputError(input.string(), "", "expected a sketch (.svg, .json) or a scene (.json)");
  }

  if (bareSketch) {
    scene = json::object();
    scene["duration"] = 4.0;
    scene["fps"] = 30.0;
    scene["dt"] = 0.005;
    scene["adaptive"] = true;
  }
  const JsonView root(scene, input.string());
  const double ppm = root.number("pixels_per_meter", 1000.0);
  if (!(ppm > 0)) root.at("pixels_per_meter").fail("expected a number > 0");
  if (sketch) {
    if (!scene.contains("width") && sketch->width > 0) scene["width"] = sketch->width;
    if (!scene.contains("height") && sketch->height > 0) scene["height"] = sketch->height;
  }
  const double height = root.number("height", sketch ? sketch->height : 0.0);
  double tolerance = options.tolerance;
  if (const auto fit = root.find("fit")) tolerance = fit->at("tolerance").positiveNumber();

  // --accuracy: the cheapest model and element count meeting the target on the measured
  // speed-accuracy front (docs/results/RESULTS.md).
  std::optional<ModelChoice> choice;
  if (options.accuracy) {
    if (!(*options.accuracy > 0.0) || !std::isfinite(*options.accuracy))
      throw InputError("--accuracy", "", "expected a number > 0 (error relative to the rod length)");
    choice = chooseModel(*options.accuracy);
    notes.push_back("--accuracy " + std::to_string(*options.accuracy) + ": " + choice->reason);
  }

  // Rods from strokes.
  const auto fitStart = Clock::now();
  if (sketch) {
    const Vec2 gravity = root.find("gravity") ? root.at("gravity").vec2() : Vec2(0.0, -9.81);
    InverseStaticsOptions defaults;
    defaults.safety = options.safety;
    defaults.strict = options.strict;
    const InverseStaticsOptions statics = parseInverseStaticsOptions(root, defaults);
    StrokeRodBuilder builder(*sketch, ppm, height, tolerance, choice, gravity, statics, notes);
    json rods = json::array();
    if (root.has("rods")) {
      for (const JsonView& rod : root.at("rods").elements()) {
        const auto stroke = rod.find("stroke");
        if (!stroke) {
          rods.push_back(rod.raw());
          continue;
        }
        std::size_t index = 0;
        if (stroke->isString()) {
          const std::string name = stroke->string();
          auto it = std::find_if(sketch->strokes.begin(), sketch->strokes.end(),
                                 [&](const SketchStroke& s) { return s.name == name; });
          if (it == sketch->strokes.end()) stroke->fail("no stroke named \"" + name + "\" in the sketch");
          index = static_cast<std::size_t>(it - sketch->strokes.begin());
        } else {
          const long long i = stroke->integer();
          if (i < 0 || static_cast<std::size_t>(i) >= sketch->strokes.size())
            stroke->fail("expected a stroke index in [0, " + std::to_string(sketch->strokes.size()) + ")");
          index = static_cast<std::size_t>(i);
        }
        builder.add(index, rod, rods);
      }
    } else {
      const json defaults = scene.value("defaults", json::object());
      const JsonView spec(defaults, input.string(), "$.defaults");
      spec.requireObject();
      for (std::size_t i = 0; i < sketch->strokes.size(); ++i) builder.add(i, spec, rods);
    }
    scene["rods"] = rods;
    scene.erase("defaults");
    if (!builder.constraints().empty()) {
      if (!scene.contains("constraints")) scene["constraints"] = json::array();
      for (const json& c : builder.constraints()) scene["constraints"].push_back(c);
    }
    stages.push_back({"fit", since(fitStart), builder.summary(rods.size())});
    if (rods.empty()) throw InputError(input.string(), "", "no stroke could be fitted");
  }

  // The gust: on by default for bare sketches ("something must move").
  const json gust = scene.value("gust", bareSketch && options.gust ? json::object() : json(false));
  if (gust.is_object()) {
    const JsonView g(gust, input.string(), "$.gust");
    const double strength = g.number("strength", options.gustStrength);
    const Vec2 direction = g.find("direction") ? g.at("direction").vec2() : Vec2(1.0, 0.0);
    if (direction.norm() == 0) g.at("direction").fail("expected a non-zero direction");
    const double from = g.number("from", 0.3), to = g.number("to", 1.3);
    if (!(to > from)) g.fail("expected \"to\" > \"from\"");
    if (!scene.contains("forces")) scene["forces"] = json::array();
    for (const json& rod : scene.value("rods", json::array()))
      if (rod.is_object() && rod.contains("name")) addGust(scene, rod, strength, direction, from, to);
  } else if (!gust.is_boolean()) {
    JsonView(gust, input.string(), "$.gust").fail("expected an object or false");
  }
  scene.erase("gust");
  scene.erase("sketch");
  scene.erase("fit");
  if (!scene.contains("inverse_statics"))
    scene["inverse_statics"] = {{"safety", options.safety}, {"strict", options.strict}};
  if (options.duration) scene["duration"] = *options.duration;
  if (options.fps) scene["fps"] = *options.fps;
  return scene;
}

AnimateResult runAnimate(const AnimateOptions& options,
                         const std::function<void(const StageReport&)>& log,
                         const std::function<void(int, int)>& progress) {
  AnimateResult result;
  auto report = [&](const StageReport& stage) {
    result.stages.push_back(stage);
    if (log) log(stage);
  };
  std::vector<StageReport> fitStages;
  const json sceneJson = assembleScene(options, result.notes, fitStages);
  for (const StageReport& s : fitStages) report(s);

  std::filesystem::create_directories(options.outputDir);
  writeFileAtomically(options.outputDir / "scene.json", sceneJson.dump(2) + "\n");

  // Simulate (inverse statics happens as the rods are built: "rest": "inverse-statics").
  const auto simStart = Clock::now();
  SceneDef scene = parseScene(JsonView(sceneJson, options.input.string()));
  scene.source = options.input.string();
  TrajectoryOptions trajectoryOptions;
  trajectoryOptions.samples = options.samples;
  const SimulationRecord record = simulateScene(scene, trajectoryOptions);
  for (const std::string& note : record.notes) result.notes.push_back(note);
  const json trajectoryJson = record.toJson();
  writeFileAtomically(options.outputDir / "trajectory.json", trajectoryJson.dump() + "\n");
  {
    std::ostringstream os;
    os << scene.rods.size() << " rods, " << scene.duration << " s: " << record.stats.steps
       << " steps, " << record.stats.retries << " retries, " << record.stats.cpuSeconds
       << " s CPU";
    report({"simulate", since(simStart), os.str()});
  }

  // Render.
  const auto renderStart = Clock::now();
  const Trajectory trajectory =
      parseTrajectory(JsonView(trajectoryJson, (options.outputDir / "trajectory.json").string()),
                      options.input.parent_path());
  RenderOptions renderOptions;
  const auto backend = parseRenderBackend(options.backend);
  if (!backend) throw InputError("--backend", "", "expected cairo or gl, got " + options.backend);
  renderOptions.backend = *backend;
  renderOptions.width = options.width;
  renderOptions.height = options.height;
  renderOptions.fps = scene.fps;
  const SequenceResult frames =
      renderSequence(trajectory, renderOptions, options.outputDir,
                     [&](int done, int total) {
                       if (progress) progress(done, total);
                     });
  result.frames = frames.frames;
  {
    std::ostringstream os;
    os << frames.frames << " frames " << frames.width << "x" << frames.height << " ("
       << options.backend << ")";
    report({"render", since(renderStart), os.str()});
  }

  if (options.video) {
    const auto videoStart = Clock::now();
    const std::filesystem::path video = options.outputDir / "animation.mp4";
    if (!ffmpegAvailable()) {
      report({"video", 0.0, "skipped: ffmpeg is not installed (frames are in the folder)"});
    } else {
      const VideoStatus status = encodeVideo(options.outputDir, frames.fps, video);
      if (!status) throw std::runtime_error("video: " + status.message);
      result.video = video;
      report({"video", since(videoStart), video.string()});
    }
  }
  return result;
}

}  // namespace sc::app
