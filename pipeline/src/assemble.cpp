// A sketch or a scene file becomes a SceneDef: strokes fitted, mapped to world metres,
// clamped at the chosen end, split at corners into glued pieces, given materials, rest
// shapes and the default gust (animate.h lists the scene keys read here).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>

#include "stage_clock.h"
#include "superclothoid/fitting/fit.h"
#include "superclothoid/fitting/sketch.h"
#include "superclothoid/geometry/curves_file.h"
#include "superclothoid/geometry/input_error.h"
#include "superclothoid/geometry/json_view.h"
#include "superclothoid/geometry/sketch_frame.h"
#include "superclothoid/io/scene_io.h"
#include "superclothoid/physics/inverse_statics.h"
#include "superclothoid/pipeline/animate.h"
#include "superclothoid/pipeline/model_choice.h"

namespace sc::pipeline {
using namespace sc::geometry;
using namespace sc::fitting;
using namespace sc::physics;
using namespace sc::render;
namespace {

using detail::Clock;
using detail::since;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// Default material of a rod made from a sketch stroke: a light stem (20 g/m) whose first
// mode sways at ~0.6-1.7 Hz for 0.3-0.5 m strokes; inverse statics raises EI when the drawing
// needs it to stand.
Material defaultMaterial() {
  Material m;
  m.bendingStiffness = 1.5e-3;
  m.massPerLength = 0.02;
  m.internalDamping = 0.01;
  m.airDrag = 0.02;
  return m;
}

// A glue between the end of one piece and the start of the next, by rod name (resolved
// once every rod of the scene is known).
struct PendingGlue {
  std::string parent, child;
  std::string where;
};

// The strokes of a sketch as rods of a scene: fitted at the requested tolerance with the
// model's own basis (clothoids for super-clothoids, arcs for super-circles, polylines for
// rigid chains), mapped to world metres (y up), clamped at the requested end.
class StrokeRodBuilder {
 public:
  StrokeRodBuilder(const Sketch& sketch, const SketchFrame& page, double tolerance,
                   std::optional<ModelChoice> choice, const Vec2& gravity,
                   const InverseStaticsOptions& statics, std::vector<std::string>& notes)
      : sketch_(sketch),
        page_(page),
        tolerance_(tolerance),
        choice_(std::move(choice)),
        gravity_(gravity),
        statics_(statics),
        notes_(notes) {}

  // Appends the rods of stroke `index` (one per piece when split at corners) to `rods`,
  // from the `spec` object (model, elements, material, ...).
  void add(std::size_t index, const JsonView& spec, std::vector<RodDef>& rods) {
    const SketchStroke& stroke = sketch_.strokes.at(index);
    // Everything but the geometry, as for any rod; "name" defaults to the stroke's.
    const std::string base = stroke.name.empty() ? "stroke" + std::to_string(index) : stroke.name;
    RodDef proto;
    proto.name = base;
    proto.where = spec.path();
    const io::RodKeys given =
        io::readRodProperties(spec, proto, {"stroke", "clamp", "model", "elements"});
    // --accuracy picks the model and the least element count, unless the scene says.
    const bool chosen = choice_ && !given.model && !given.elements;
    const std::string modelName =
        chosen ? std::string(rodModelName(choice_->model)) : spec.string("model", "super-clothoid");
    const auto model = parseRodModel(modelName);
    if (!model)
      spec.at("model").fail("expected \"super-clothoid\", \"super-circle\" or \"rigid-chain\"");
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
    if (result.status == FitStatus::Skipped) {
      notes_.push_back("stroke '" + base + "' skipped: " + result.message);
      return;
    }
    ++strokes_;
    segments_ += result.segments;
    rmsWorst_ = std::max(rmsWorst_, result.rmsError);
    if (result.status != FitStatus::Ok)  // missed its tolerance, or its solve did not converge
      notes_.push_back("stroke '" + base + "': " + result.message);
    if (stroke.closed || (!result.pieces.empty() && result.pieces.front().closed))
      notes_.push_back("stroke '" + base +
                       "' is closed; simulated as an open rod clamped at its first point");
    // The pieces in order from the clamped end, in world metres.
    std::vector<AngleBasisCurve> chain;
    for (const CurveRecord& piece : result.pieces) chain.push_back(page_.toWorld(piece.curve));
    const bool reverse =
        clamp == "last" ||
        (clamp == "lowest" && chain.back().nodePositions().back().y() < chain.front().origin().y());
    if (reverse) {
      std::reverse(chain.begin(), chain.end());
      for (AngleBasisCurve& c : chain) c = c.reversed();
    }
    std::vector<RodDef> pieces;
    for (std::size_t p = 0; p < chain.size(); ++p) {
      RodDef rod = proto;
      if (chain.size() > 1) rod.name.append(".").append(std::to_string(p));
      rod.model = *model;
      rod.curve = chain[p];
      rod.elements = chain[p].elementCount();
      if (!given.material) rod.material = defaultMaterial();
      if (!given.rest) rod.rest = RestShape::InverseStatics;
      if (!given.color && stroke.color) rod.color = *stroke.color;
      if (!given.width && stroke.width) rod.width = *stroke.width;
      pieces.push_back(std::move(rod));
    }
    if (chain.size() > 1) gluePieces(*model, chain, pieces, spec);
    for (RodDef& rod : pieces) rods.push_back(std::move(rod));
  }

  // Pieces of a stroke split at corners become rods glued at their joints with the drawn
  // angle (a rigid corner: a G1 glue, constraints.h), the first clamped and the others
  // hanging on their parents. Composite inverse statics, from the tip piece to the root:
  // each piece is solved as if clamped at its joint under gravity and the load its children
  // put on its tip (their weight and the moment of their weight about the joint); that load
  // is what the glue transmits at rest, so the drawing is an equilibrium of the glued
  // assembly. The rest curvatures are explicit. Rigid chains keep the pieces clamped at the
  // joints (their root-spring clamp shift has no explicit form).
  void gluePieces(RodModel model, std::vector<AngleBasisCurve> chain, std::vector<RodDef>& pieces,
                  const JsonView& spec) {
    const bool inverseStatics = pieces.front().rest == RestShape::InverseStatics;
    if (model == RodModel::RigidChain || !inverseStatics) {
      for (std::size_t p = 1; p < pieces.size(); ++p)
        notes_.push_back("rod '" + pieces[p].name +
                         "' meets the previous piece at a corner; clamped at the joint");
      return;
    }
    // The fit leaves pieces within a fraction of its tolerance of each other at a corner;
    // the glue closes that gap at the first step. Snap each piece onto its parent's end so
    // that the drawing itself satisfies the constraint.
    for (std::size_t p = 1; p < chain.size(); ++p) {
      chain[p].setOrigin(chain[p - 1].nodePositions().back());
      pieces[p].curve = chain[p];
    }
    Vec2 tipForce(0.0, 0.0);  // N: the subtree beyond the current joint, acting on it
    double tipTorque = 0.0;   // N m, counter-clockwise
    for (std::size_t p = chain.size(); p-- > 0;) {
      RodDef& rod = pieces[p];
      Material m;
      m.bendingStiffness = rod.material.bendingStiffness;
      m.massPerLength = rod.material.massPerLength;
      Rod probe(rod.name, model, chain[p], m);
      InverseStaticsOptions options = statics_;
      if (p + 1 < chain.size()) options.loads = {PointLoad{chain[p].length(), tipForce, tipTorque}};
      const InverseStaticsResult r = applyInverseStatics(probe, gravity_, options);
      if (!r.ok)
        throw InputError(spec.source(), spec.path() + ".material", "inverse statics: " + r.message);
      notes_.push_back(r.message +
                       (p > 0 ? "; glued to the previous piece at the drawn corner" : ""));
      if (r.stiffnessRaised) rod.material.bendingStiffness = r.stiffness;
      const Eigen::VectorXd& rest = probe.restCoordinates();
      rod.rest = RestShape::Explicit;
      rod.restCoordinates.assign(rest.data(), rest.data() + rest.size());
      // The subtree's load about this piece's base joint.
      const Vec2 joint = chain[p].origin();
      const Vec2 end = chain[p].nodePositions().back();
      const double mass = m.massPerLength * chain[p].length();
      const Vec2 arm = probe.centerOfMass() - joint;
      auto cross = [](const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); };
      tipTorque += cross(end - joint, tipForce) + mass * cross(arm, gravity_);
      tipForce += mass * gravity_;
      if (p > 0) {
        EndSpec free;
        free.end.mode = EndMode::Free;
        rod.leftEnd = {free, free, free};
        glues_.push_back({pieces[p - 1].name, rod.name, spec.path()});
      }
    }
  }

  const std::vector<PendingGlue>& glues() const { return glues_; }

  std::string summary(std::size_t rods) const {
    std::ostringstream os;
    os << strokes_ << " strokes -> " << rods << " rods, " << segments_ << " elements, worst RMS "
       << rmsWorst_ << " px";
    return os.str();
  }

 private:
  const Sketch& sketch_;
  SketchFrame page_;
  double tolerance_;
  std::optional<ModelChoice> choice_;
  Vec2 gravity_;
  InverseStaticsOptions statics_;
  std::vector<std::string>& notes_;
  std::vector<PendingGlue> glues_;
  int strokes_ = 0, segments_ = 0;
  double rmsWorst_ = 0.0;
  double fitSeconds_ = 0.0;
};

// A smooth gust on rod `rod`: `strength` x weight per length along `direction`, sin^2 in
// time over [from, to], as eight piecewise-constant windows (the simulator's distributed
// force is constant over a window).
void addGust(SceneDef& scene, std::size_t rod, double strength, const Vec2& direction, double from,
             double to) {
  const double rhoS = scene.rods[rod].material.massPerLength;
  const double g = 9.81;
  const Vec2 dir = direction.normalized();
  constexpr int kWindows = 8;
  for (int w = 0; w < kWindows; ++w) {
    const double a = from + (to - from) * w / kWindows;
    const double b = from + (to - from) * (w + 1) / kWindows;
    const double envelope = std::pow(std::sin(std::numbers::pi * (w + 0.5) / kWindows), 2);
    const Vec2 f = strength * envelope * rhoS * g * dir;
    scene.distributedForces.push_back({rod, f, a, b});
  }
}

// The stroke of the sketch a rod entry's "stroke" names (an index or a stroke name).
std::size_t strokeIndex(const JsonView& stroke, const Sketch& sketch) {
  if (stroke.isString()) {
    const std::string name = stroke.string();
    auto it = std::find_if(sketch.strokes.begin(), sketch.strokes.end(),
                           [&](const SketchStroke& s) { return s.name == name; });
    if (it == sketch.strokes.end()) stroke.fail("no stroke named \"" + name + "\" in the sketch");
    return static_cast<std::size_t>(it - sketch.strokes.begin());
  }
  const long long i = stroke.integer();
  if (i < 0 || static_cast<std::size_t>(i) >= sketch.strokes.size())
    stroke.fail("expected a stroke index in [0, " + std::to_string(sketch.strokes.size()) + ")");
  return static_cast<std::size_t>(i);
}

}  // namespace

SceneDef assembleScene(const AnimateOptions& options, std::vector<std::string>& notes,
                       std::vector<StageReport>& stages) {
  const std::filesystem::path& input = options.input;
  const std::string ext = lower(input.extension().string());
  std::optional<Sketch> sketch;
  const std::filesystem::path baseDir = input.parent_path();
  bool bareSketch = false;
  JsonView::Document doc{nlohmann::json::object(), input.string()};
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
      doc.json = nlohmann::json::object();  // a bare sketch: the scene is all defaults
    } else if (const auto s = root.find("sketch")) {
      sketch = readSketch(baseDir / s->string());
    }
  } else {
    throw InputError(input.string(), "", "expected a sketch (.svg, .json) or a scene (.json)");
  }
  const JsonView root = doc.root();

  SceneDef scene;
  if (bareSketch) {
    scene.duration = 4.0;
    scene.fps = 30.0;
    scene.dt = 0.005;
    scene.adaptive = true;
  }
  if (sketch) {
    scene.width = sketch->width;
    scene.height = sketch->height;
  }
  InverseStaticsOptions statics;
  statics.safety = options.safety;
  statics.strict = options.strict;
  io::readSettings(root, scene, {"sketch", "fit", "gust", "defaults"}, statics);
  double tolerance = options.tolerance;
  if (const auto fit = root.find("fit")) {
    fit->requireKeys({"tolerance"});
    tolerance = fit->at("tolerance").positiveNumber();
  }

  // --accuracy: the cheapest model and element count meeting the target on the measured
  // speed-accuracy front (docs/results/RESULTS.md).
  std::optional<ModelChoice> choice;
  if (options.accuracy) {
    if (!(*options.accuracy > 0.0) || !std::isfinite(*options.accuracy))
      throw InputError("--accuracy", "",
                       "expected a number > 0 (error relative to the rod length)");
    choice = chooseModel(*options.accuracy);
    notes.push_back("--accuracy " + std::to_string(*options.accuracy) + ": " + choice->reason);
  }

  // The rods, in the order of the scene's "rods" (each stroke rod expanded into its pieces).
  const auto fitStart = Clock::now();
  std::vector<PendingGlue> glues;
  if (sketch) {
    StrokeRodBuilder builder(*sketch, SketchFrame{scene.pixelsPerMeter, scene.height}, tolerance,
                             choice, scene.gravity, scene.inverseStatics, notes);
    if (const auto rods = root.find("rods")) {
      for (const JsonView& rod : rods->elements()) {
        if (const auto stroke = rod.find("stroke"))
          builder.add(strokeIndex(*stroke, *sketch), rod, scene.rods);
        else scene.rods.push_back(io::readRod(rod, scene.rods.size(), scene, baseDir));
      }
    } else {
      nlohmann::json none = nlohmann::json::object();
      const auto d = root.find("defaults");
      const JsonView spec = d ? *d : JsonView(none, input.string(), "$.defaults");
      spec.requireObject();
      for (std::size_t i = 0; i < sketch->strokes.size(); ++i) builder.add(i, spec, scene.rods);
    }
    glues = builder.glues();
    stages.push_back({"fit", since(fitStart), builder.summary(scene.rods.size())});
    if (scene.rods.empty()) throw InputError(input.string(), "", "no stroke could be fitted");
  } else {
    const JsonView rods = root.at("rods");
    for (const JsonView& rod : rods.elements())
      scene.rods.push_back(io::readRod(rod, scene.rods.size(), scene, baseDir));
    if (scene.rods.empty()) rods.fail("expected at least one rod");
  }
  for (std::size_t i = 0; i < scene.rods.size(); ++i)
    if (scene.rodIndex(scene.rods[i].name) != i)
      throw InputError(input.string(), scene.rods[i].where,
                       "duplicate rod name \"" + scene.rods[i].name + "\"");

  io::readInteractions(root, scene);
  for (const PendingGlue& g : glues) {
    ConstraintDef glue;
    glue.type = ConstraintDef::Type::Glue;
    glue.where = g.where;
    glue.rod = *scene.rodIndex(g.parent);
    glue.s = {0.0, true};
    glue.other = *scene.rodIndex(g.child);
    glue.otherS = {0.0, false};
    glue.continuity = 1;
    scene.constraints.push_back(glue);
  }

  // The gust: on by default for bare sketches ("something must move"); `true` is the default
  // gust, `false` none.
  const auto g = root.find("gust");
  if (g && !g->isObject() && !g->raw().is_boolean()) g->fail("expected an object, true or false");
  const bool defaultGust =
      g ? g->raw().is_boolean() && g->raw().get<bool>() : bareSketch && options.gust;
  if (g && g->isObject()) {
    g->requireKeys({"strength", "direction", "from", "to"});
    const double strength = g->number("strength", options.gustStrength);
    const Vec2 direction = g->find("direction") ? g->at("direction").vec2() : Vec2(1.0, 0.0);
    if (direction.norm() == 0) g->at("direction").fail("expected a non-zero direction");
    const double from = g->number("from", 0.3), to = g->number("to", 1.3);
    if (!(to > from)) g->fail("expected \"to\" > \"from\"");
    for (std::size_t i = 0; i < scene.rods.size(); ++i)
      addGust(scene, i, strength, direction, from, to);
  } else if (defaultGust) {
    for (std::size_t i = 0; i < scene.rods.size(); ++i)
      addGust(scene, i, options.gustStrength, Vec2(1.0, 0.0), 0.3, 1.3);
  }
  if (options.duration) scene.duration = *options.duration;
  if (options.fps) scene.fps = *options.fps;
  return scene;
}

}  // namespace sc::pipeline
