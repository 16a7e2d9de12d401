// Scene files <-> SceneDef (scene_io.h; the format is docs/FORMATS.md, "Scene").
#include "superclothoid/io/scene_io.h"

#include <algorithm>
#include <cmath>

#include "json_parts.h"
#include "superclothoid/geometry/curves_file.h"
#include "superclothoid/geometry/sketch_frame.h"
#include "superclothoid/physics/limits.h"

namespace sc::io {
using namespace sc::geometry;
using namespace sc::physics;
namespace {

using json = nlohmann::json;

const char* kModelNames = "\"super-clothoid\", \"super-circle\" or \"rigid-chain\"";

// Values within the documented magnitudes (physics/limits.h): past them the dynamics has no
// meaningful digits left, so the file is refused here, by path, before any work.
std::string unitSuffix(std::string_view unit) {
  std::string suffix;
  if (!unit.empty()) suffix.append(" ").append(unit);
  return suffix;
}
double positiveAtMost(const JsonView& v, double hi, std::string_view unit) {
  const double x = v.number();
  if (!(x > 0.0 && x <= hi))
    v.fail("expected a number in (0, " + readableNumber(hi) + "]" + unitSuffix(unit) + ", got " +
           readableNumber(x));
  return x;
}
double optionalPositiveAtMost(const JsonView& obj, const std::string& key, double fallback,
                              double hi, std::string_view unit) {
  const auto v = obj.find(key);
  return v ? positiveAtMost(*v, hi, unit) : fallback;
}
double optionalInRange(const JsonView& obj, const std::string& key, double fallback, double lo,
                       double hi, std::string_view unit) {
  const auto v = obj.find(key);
  return v ? v->numberIn(lo, hi, unit) : fallback;
}
// A vector whose length is at most `hi` (a position, a force, a velocity).
Vec2 vectorAtMost(const JsonView& v, double hi, std::string_view unit) {
  const Vec2 x = v.vec2();
  if (!(x.norm() <= hi))
    v.fail("expected a vector of length at most " + readableNumber(hi) + unitSuffix(unit) +
           ", got [" + readableNumber(x.x()) + ", " + readableNumber(x.y()) + "]");
  return x;
}
Vec2 position(const JsonView& v) { return vectorAtMost(v, limits::kMaxCoordinate, "m"); }
std::vector<Vec2> positions(const JsonView& v) {
  std::vector<Vec2> out;
  for (const JsonView& p : v.elements()) out.push_back(position(p));
  return out;
}
double coordinate(const JsonView& v) {
  return v.numberIn(-limits::kMaxCoordinate, limits::kMaxCoordinate, "m");
}
// The arc length of a rod as read (its curve, or its polyline).
double lengthOf(const RodDef& rod) {
  if (rod.curve) return rod.curve->length();
  double length = 0.0;
  for (std::size_t i = 1; i < rod.points.size(); ++i)
    length += (rod.points[i] - rod.points[i - 1]).norm();
  return length;
}

RodModel parseModel(const JsonView& v) {
  const std::string name = v.string();
  const auto model = parseRodModel(name);
  if (!model) v.fail(std::string("expected ") + kModelNames + ", got \"" + name + "\"");
  return *model;
}

double optionalPositive(const JsonView& obj, const std::string& key, double fallback) {
  const auto v = obj.find(key);
  return v ? v->positiveNumber() : fallback;
}

double optionalNonNegative(const JsonView& obj, const std::string& key, double fallback) {
  const auto v = obj.find(key);
  return v ? v->nonNegativeNumber() : fallback;
}

// Keyframes [[t, v], ...] with strictly increasing t; `column` picks v (1) or, for
// positions [[t, x, y], ...], x (1) or y (2).
std::vector<std::pair<double, double>> parseKeyframes(const JsonView& v, std::size_t column,
                                                      std::size_t width) {
  std::vector<std::pair<double, double>> keys;
  const std::vector<JsonView> items = v.elements();
  if (items.empty()) v.fail("expected at least one keyframe");
  for (const JsonView& item : items) {
    if (!item.isArray() || item.size() != width)
      item.fail(width == 2 ? "expected a keyframe [t, value]" : "expected a keyframe [t, x, y]");
    const double t = item.at(0).number();
    if (!keys.empty() && !(t > keys.back().first)) item.at(0).fail("expected increasing times");
    keys.emplace_back(t, width == 3 ? coordinate(item.at(column)) : item.at(column).number());
  }
  return keys;
}

// "clamped" | "free" | {"keyframes": ..., "smooth", "relative"} | {"sine": {...}}. For
// positions, `axis` is 0 or 1 and values are [x, y] pairs; for the angle axis = -1.
EndSpec parseEnd(const JsonView& v, int axis) {
  EndSpec spec;
  EndCoordinate& end = spec.end;
  if (v.isString()) {
    const std::string s = v.string();
    if (s == "clamped") end.mode = EndMode::Clamped;
    else if (s == "free") end.mode = EndMode::Free;
    else v.fail("expected \"clamped\", \"free\" or a motion object, got \"" + s + "\"");
    return spec;
  }
  if (!v.isObject()) v.fail("expected \"clamped\", \"free\" or a motion object");
  v.requireKeys({"keyframes", "smooth", "relative", "sine"});
  end.mode = EndMode::Driven;
  if (const auto keys = v.find("keyframes")) {
    const bool smooth = v.boolean("smooth", false);
    auto k = axis < 0 ? parseKeyframes(*keys, 1, 2)
                      : parseKeyframes(*keys, static_cast<std::size_t>(axis) + 1, 3);
    end.motion = Motion::fromKeyframes(std::move(k), smooth);
    spec.relativeToDrawn = v.boolean("relative", false);
  } else if (const auto sine = v.find("sine")) {
    sine->requireKeys({"amplitude", "frequency", "phase"});
    double amplitude = 0.0;
    const JsonView a = sine->at("amplitude");
    if (axis < 0) amplitude = a.number();
    else amplitude = a.isArray() ? position(a)[axis] : (axis == 0 ? coordinate(a) : 0.0);
    // A drive faster than the step samples is checked against dt with the run's limits.
    const double frequency = sine->at("frequency").numberIn(0.0, limits::kMaxDriveFrequency, "Hz");
    const double phase = sine->number("phase", 0.0);
    // Centred on the drawn value, so the motion starts there when phase = 0.
    end.motion = Motion::sine(0.0, amplitude, frequency, phase);
    spec.relativeToDrawn = true;
  } else {
    v.fail("expected a motion with \"keyframes\" or \"sine\"");
  }
  return spec;
}

RestShape parseRest(const JsonView& v) {
  const std::string s = v.string();
  if (s == "as-drawn") return RestShape::AsDrawn;
  if (s == "straight") return RestShape::Straight;
  if (s == "inverse-statics") return RestShape::InverseStatics;
  v.fail(
      "expected \"as-drawn\", \"straight\", \"inverse-statics\" or an array of rest "
      "curvatures, got \"" +
      s + "\"");
}

std::size_t findRod(const SceneDef& scene, const JsonView& v) {
  const std::string name = v.string();
  if (const auto i = scene.rodIndex(name)) return *i;
  std::string known;
  for (const RodDef& r : scene.rods) known += (known.empty() ? "" : ", ") + ("'" + r.name + "'");
  v.fail("unknown rod '" + name + "' (rods: " + (known.empty() ? "none" : known) + ")");
}

void parseForce(const JsonView& v, SceneDef& scene) {
  v.requireObject();
  const std::string type = v.string("type", "point");
  if (type != "point" && type != "gust")
    v.at("type").fail("expected \"point\" or \"gust\", got \"" + type + "\"");
  if (type == "point") v.requireKeys({"type", "rod", "s", "force", "torque", "from", "to"});
  else v.requireKeys({"type", "rod", "force", "from", "to"});
  const JsonView rodView = v.at("rod");
  const std::string name = rodView.string();
  const auto rod = scene.rodIndex(name);
  if (!rod) rodView.fail("no rod named \"" + name + "\"");
  const double length = lengthOf(scene.rods[*rod]);
  const double s = type == "point"
                       ? v.at("s").numberIn(0.0, length * (1.0 + 1e-12), "m (the rod's length)")
                       : 0.0;
  const Vec2 force = vectorAtMost(v.at("force"), limits::kMaxForce, type == "point" ? "N" : "N/m");
  const double from = v.number("from", 0.0);
  const double to = v.number("to", 1e300);
  if (!(to > from)) v.at("to").fail("expected \"to\" > \"from\"");
  if (type == "point")
    scene.pointForces.push_back(
        {*rod, std::min(s, length), force,
         optionalInRange(v, "torque", 0.0, -limits::kMaxForce, limits::kMaxForce, "N m"), from,
         to});
  else scene.distributedForces.push_back({*rod, force, from, to});
}

// An abscissa: a number (checked against the rod's length when the world is built) or
// "end" (= L) / "start" (= 0).
Abscissa parseAbscissa(const JsonView& v) {
  if (v.isString()) {
    const std::string w = v.string();
    if (w == "end") return {0.0, true};
    if (w == "start") return {0.0, false};
    v.fail("expected a number in [0, L] or \"start\"/\"end\", got \"" + w + "\"");
  }
  return {v.number(), false};
}

int continuityOf(const JsonView& c, const char* fallback) {
  const auto f = c.find("continuity");
  const std::string k = f ? f->string() : std::string(fallback);
  if (k == "G0") return 0;
  if (k == "G1") return 1;
  if (k == "G2") return 2;
  (f ? *f : c).fail("expected \"G0\", \"G1\" or \"G2\", got \"" + k + "\"");
}

ConstraintDef parseConstraint(const JsonView& c, const SceneDef& scene) {
  c.requireObject();
  ConstraintDef def;
  def.where = c.path();
  const JsonView typeView = c.at("type");
  const std::string type = typeView.string();
  def.rod = findRod(scene, c.at("rod"));
  using Type = ConstraintDef::Type;
  if (type == "position" || type == "angle" || type == "curvature") {
    c.requireKeys({"type", "rod", "s", "target"});
    def.type = type == "position" ? Type::Position
               : type == "angle"  ? Type::Angle
                                  : Type::Curvature;
    def.s = parseAbscissa(c.at("s"));
    if (const auto target = c.find("target")) {
      if (def.type == Type::Position) def.targetPosition = position(*target);
      else def.target = target->number();
    }
  } else if (type == "loop") {
    c.requireKeys({"type", "rod", "continuity"});
    def.type = Type::Loop;
    def.continuity = continuityOf(c, "G1");
  } else if (type == "glue") {
    c.requireKeys({"type", "rod", "s", "other", "other_s", "continuity", "offset"});
    def.type = Type::Glue;
    def.s = parseAbscissa(c.at("s"));
    def.other = def.rod;
    if (const auto o = c.find("other")) def.other = findRod(scene, *o);
    def.otherS = parseAbscissa(c.at("other_s"));
    def.continuity = continuityOf(c, "G0");
    if (const auto o = c.find("offset")) def.offset = o->number();
  } else {
    typeView.fail("unknown constraint type \"" + type +
                  "\" (expected position, angle, curvature, loop or glue)");
  }
  return def;
}

// "ground": y | {"y" (default 0), "friction" (default 0.5), "normal"} | false.
std::optional<GroundDef> parseGround(const JsonView& g) {
  if (g.raw().is_boolean() && !g.raw().get<bool>()) return std::nullopt;
  GroundDef ground;
  if (g.isNumber()) {
    ground.y = coordinate(g);
    return ground;
  }
  if (!g.isObject())
    g.fail("expected a number (y), an object {\"y\", \"friction\", \"normal\"} or false");
  g.requireKeys({"y", "friction", "normal"});
  ground.y = optionalInRange(g, "y", 0.0, -limits::kMaxCoordinate, limits::kMaxCoordinate, "m");
  ground.friction = detail::frictionOf(g);
  if (const auto n = g.find("normal")) {
    detail::unitNormalOf(*n);  // checks it is non-zero
    ground.normal = n->vec2();
  }
  return ground;
}

InverseStaticsOptions parseInverseStatics(const JsonView& v, InverseStaticsOptions defaults) {
  v.requireKeys({"safety", "strict"});
  defaults.safety = v.number("safety", defaults.safety);
  defaults.strict = v.boolean("strict", defaults.strict);
  if (const std::string why = defaults.validate(); !why.empty()) v.at("safety").fail(why);
  return defaults;
}

RenderHints parseRenderHints(const JsonView& v) {
  v.requireKeys({"background", "style", "shapes", "page_color", "photo"});
  RenderHints hints;
  if (const auto bg = v.find("background")) hints.background = bg->string();
  if (const auto photo = v.find("photo")) hints.photo = detail::parsePhotoHint(*photo);
  if (const auto shapes = v.find("shapes"))
    for (const JsonView& shape : shapes->elements())
      hints.shapes.push_back(detail::parseShape(shape));
  if (const auto page = v.find("page_color")) {
    const std::string c = page->string();
    if (!detail::isColour(c)) page->fail("expected a colour \"#rrggbb\", got \"" + c + "\"");
    hints.pageColor = c;
  }
  if (const auto style = v.find("style")) {
    style->requireKeys({"background_color", "ground_color", "obstacle_color", "rod_width",
                        "segment_width", "comb_scale"});
    for (const auto& item : style->raw().items()) {
      if (item.key() == JsonView::kCommentKey) continue;
      const JsonView value = style->at(item.key());
      if (item.key().ends_with("_color")) {
        const std::string c = value.string();
        if (!detail::isColour(c)) value.fail("expected a colour \"#rrggbb\", got \"" + c + "\"");
        hints.style[item.key()] = c;
      } else {
        hints.style[item.key()] = value.positiveNumber();
      }
    }
  }
  return hints;
}

json endToJson(const EndSpec& spec) {
  const EndCoordinate& end = spec.end;
  if (end.mode == EndMode::Clamped) return "clamped";
  if (end.mode == EndMode::Free) return "free";
  const Motion& m = end.motion;
  if (m.kind == Motion::Kind::Sine)
    return {{"sine", {{"amplitude", m.amplitude}, {"frequency", m.frequency}, {"phase", m.phase}}}};
  json keys = json::array();
  if (m.kind == Motion::Kind::Keyframes)
    for (const auto& [t, value] : m.keyframes) keys.push_back({t, value});
  else keys.push_back({0.0, m.offset});
  return {{"keyframes", keys}, {"smooth", m.smooth}, {"relative", spec.relativeToDrawn}};
}

json abscissaToJson(const Abscissa& a) { return a.atEnd ? json("end") : json(a.s); }

json vec(const Vec2& v) { return {v.x(), v.y()}; }

}  // namespace

void readSettings(const JsonView& root, SceneDef& scene,
                  std::initializer_list<std::string_view> extraKeys,
                  InverseStaticsOptions statics) {
  std::vector<std::string_view> known = {
      "$schema",    "gravity",          "duration",    "dt",        "adaptive", "fps",
      "integrator", "pixels_per_meter", "width",       "height",    "ground",   "render",
      "rods",       "forces",           "constraints", "obstacles", "contact",  "inverse_statics",
      "threads"};
  known.insert(known.end(), extraKeys.begin(), extraKeys.end());
  root.requireKeys(known);
  scene.source = root.source();
  if (const auto g = root.find("gravity"))
    scene.gravity = vectorAtMost(*g, limits::kMaxGravity, "m/s^2");
  scene.duration =
      optionalPositiveAtMost(root, "duration", scene.duration, limits::kMaxDuration, "s");
  scene.dt = optionalInRange(root, "dt", scene.dt, limits::kMinStep, limits::kMaxStep, "s");
  // "adaptive": true | false | {"tolerance": fraction of each rod's length} (on).
  if (const auto a = root.find("adaptive"); a && a->isObject()) {
    a->requireKeys({"tolerance"});
    scene.adaptive = true;
    scene.tolerance = optionalPositive(*a, "tolerance", scene.tolerance);
  } else {
    scene.adaptive = root.boolean("adaptive", scene.adaptive);
  }
  if (const auto in = root.find("integrator")) {
    const auto integrator = physics::parseIntegrator(in->string());
    if (!integrator)
      in->fail("unknown integrator '" + in->string() +
               "' (expected \"implicit-midpoint\" or \"semi-implicit\")");
    scene.integrator = *integrator;
  }
  // "threads": worker threads for the stepping, 0 = every core (the motion is the same).
  if (const auto t = root.find("threads")) {
    constexpr long long kMaxThreads = 256;
    const long long n = t->integer();
    if (n < 0 || n > kMaxThreads)
      t->fail("expected an integer from 0 (every core) to " + std::to_string(kMaxThreads) +
              ", got " + readableNumber(double(n)));
    scene.threads = static_cast<int>(n);
  }
  scene.fps = optionalPositiveAtMost(root, "fps", scene.fps, limits::kMaxFrameRate, "frames/s");
  scene.pixelsPerMeter = optionalPositiveAtMost(root, "pixels_per_meter", scene.pixelsPerMeter,
                                                limits::kMaxPixelsPerMeter, "px/m");
  scene.width = optionalNonNegative(root, "width", scene.width);
  scene.height = optionalNonNegative(root, "height", scene.height);
  scene.inverseStatics = statics;
  if (const auto v = root.find("inverse_statics"))
    scene.inverseStatics = parseInverseStatics(*v, statics);
  if (const auto r = root.find("render")) scene.render = parseRenderHints(*r);
}

RodKeys readRodProperties(const JsonView& v, RodDef& rod,
                          std::initializer_list<std::string_view> extraKeys) {
  std::vector<std::string_view> known = {"name",
                                         "material",
                                         "rest",
                                         "left_end",
                                         "initial_velocity",
                                         "initial_angular_velocity",
                                         "color",
                                         "width",
                                         "paint",
                                         "order",
                                         "group"};
  known.insert(known.end(), extraKeys.begin(), extraKeys.end());
  v.requireKeys(known);
  RodKeys given;
  given.model = v.has("model");
  given.elements = v.has("elements");
  if (const auto n = v.find("name")) rod.name = n->string();
  if (const auto mat = v.find("material")) {
    mat->requireKeys({"EI", "rhoS", "damping", "air", "angle_damping"});
    const Material defaults;
    rod.material.bendingStiffness = optionalPositiveAtMost(*mat, "EI", defaults.bendingStiffness,
                                                           limits::kMaxStiffness, "N m^2");
    rod.material.massPerLength = optionalPositiveAtMost(*mat, "rhoS", defaults.massPerLength,
                                                        limits::kMaxMassPerLength, "kg/m");
    rod.material.internalDamping =
        optionalInRange(*mat, "damping", 0.0, 0.0, limits::kMaxInternalDamping, "s");
    rod.material.airDrag = optionalInRange(*mat, "air", 0.0, 0.0, limits::kMaxDrag, "kg/(m s)");
    rod.material.angleDamping =
        optionalInRange(*mat, "angle_damping", 0.0, 0.0, limits::kMaxDrag, "N m s");
    if (const std::string why = rod.material.validate(); !why.empty()) mat->fail(why);
    given.material = true;
  }
  if (const auto r = v.find("rest")) {
    if (r->isArray()) {
      rod.rest = RestShape::Explicit;
      rod.restCoordinates = r->numbers();
    } else {
      rod.rest = parseRest(*r);
    }
    given.rest = true;
  }
  if (const auto end = v.find("left_end")) {
    end->requireKeys({"position", "x", "y", "angle"});
    if (const auto p = end->find("position")) {
      rod.leftEnd.x = parseEnd(*p, 0);
      rod.leftEnd.y = parseEnd(*p, 1);
    }
    if (const auto x = end->find("x")) rod.leftEnd.x = parseEnd(*x, -1);
    if (const auto y = end->find("y")) rod.leftEnd.y = parseEnd(*y, -1);
    if (const auto a = end->find("angle")) rod.leftEnd.angle = parseEnd(*a, -1);
  }
  if (const auto iv = v.find("initial_velocity"))
    rod.initialVelocity = vectorAtMost(*iv, limits::kMaxSpeed, "m/s");
  rod.initialAngularVelocity =
      optionalInRange(v, "initial_angular_velocity", rod.initialAngularVelocity,
                      -limits::kMaxAngularSpeed, limits::kMaxAngularSpeed, "rad/s");
  if (const auto c = v.find("color")) {
    rod.color = c->string();
    if (!detail::isColour(rod.color))
      c->fail("expected a colour \"#rrggbb\", got \"" + rod.color + "\"");
    given.color = true;
  }
  if (const auto w = v.find("width")) {
    rod.width = w->nonNegativeNumber();
    given.width = true;
  }
  if (const auto p = v.find("paint")) rod.paint = detail::parsePaint(*p);
  if (const auto o = v.find("order")) rod.order = detail::orderOf(*o);
  if (const auto g = v.find("group")) rod.collisionGroup = g->string();  // contact: DESIGN.md 6
  return given;
}

RodDef readRod(const JsonView& v, std::size_t index, const SceneDef& scene,
               const std::filesystem::path& baseDir) {
  v.requireObject();
  if (v.has("stroke"))
    v.at("stroke").fail(
        "rods from sketch strokes are built by the pipeline (superclothoid animate); give "
        "\"curve\", \"points\" or \"curves_file\"");
  RodDef rod;
  rod.where = v.path();
  rod.name = "rod" + std::to_string(index);
  std::optional<RodModel> model;
  if (const auto m = v.find("model")) model = parseModel(*m);
  std::optional<std::size_t> elements;
  if (const auto e = v.find("elements")) {
    // The upper limit is the run's (RunLimits::elements, checked before the run).
    const long long n = e->integer();
    if (n < 1) e->fail("expected an integer >= 1, got " + readableNumber(double(n)));
    elements = static_cast<std::size_t>(n);
  }
  // Exactly one source of geometry: with two, one would be silently ignored.
  std::vector<std::string> sources;
  for (const char* key : {"curve", "points", "curves_file"})
    if (v.has(key)) sources.emplace_back(key);
  if (sources.size() > 1)
    v.at(sources[1])
        .fail("a rod takes one of \"curve\", \"points\" or \"curves_file\", not both \"" +
              sources[0] + "\" and \"" + sources[1] + "\"");
  // A scene rod's stiffness and weight have no default that fits every scale (a sketch's do:
  // they follow the stroke width, docs/DESIGN.md 9).
  if (!v.has("material"))
    v.fail(
        "missing required field \"material\" (EI in N m^2 and rhoS in kg/m; for example "
        "{\"EI\": 0.001, \"rhoS\": 0.01})");

  if (const auto c = v.find("curve")) {
    c->requireKeys({"model", "r0", "theta0", "lengths", "kappa"});
    AngleBasisCurve curve;
    try {
      curve =
          parseCurve(*c, model ? std::optional<CurveModel>(toCurveModel(*model)) : std::nullopt);
    } catch (const std::invalid_argument& e) {
      c->fail(e.what());
    }
    if (!(curve.length() > 0.0)) c->fail("expected a curve of positive length");
    rod.curve = curve;
  } else if (const auto p = v.find("points")) {
    rod.points = positions(*p);
    if (rod.points.size() < 2) p->fail("expected at least 2 points");
  } else if (const auto file = v.find("curves_file")) {
    const std::filesystem::path path = baseDir / file->string();
    const CurvesDocument doc = readCurvesFile(path);
    std::size_t which = 0;
    if (const auto i = v.find("index")) {
      const long long k = i->integer();
      if (k < 0 || static_cast<std::size_t>(k) >= doc.curves.size())
        i->fail("expected a curve index in [0, " + std::to_string(doc.curves.size()) + ")");
      which = static_cast<std::size_t>(k);
    } else if (doc.curves.empty()) {
      file->fail("the curves file has no curves");
    }
    const CurveRecord& record = doc.curves[which];
    if (!record.name.empty()) rod.name = record.name;
    if (record.color) rod.color = *record.color;
    if (record.strokeWidth) rod.width = *record.strokeWidth;
    const std::string units = v.string("curves_units", "pixels");
    if (units == "pixels") {
      const SketchFrame page{scene.pixelsPerMeter, doc.height > 0 ? doc.height : scene.height};
      rod.curve = page.toWorld(record.curve);
    } else if (units == "meters") {
      rod.curve = record.curve;
    } else {
      v.at("curves_units").fail("expected \"pixels\" or \"meters\"");
    }
  } else {
    v.fail("expected one of \"curve\", \"points\" or \"curves_file\"");
  }

  if (rod.curve) {
    const AngleBasisCurve& curve = *rod.curve;
    const RodModel curveModel = toRodModel(curve.model());
    rod.model = model.value_or(curveModel);
    rod.elements = elements.value_or(curve.elementCount());
    if (rod.model != curveModel || rod.elements != curve.elementCount()) {
      // Re-approximate the given curve with the requested model and element count.
      rod.points = curve.sample(std::max<std::size_t>(64, 16 * rod.elements));
      rod.curve.reset();
    }
  } else {
    rod.model = model.value_or(RodModel::SuperClothoid);
    rod.elements = elements.value_or(8);
  }
  if (!rod.curve) {
    double length = 0.0;
    for (std::size_t i = 1; i < rod.points.size(); ++i)
      length += (rod.points[i] - rod.points[i - 1]).norm();
    if (!(length > 0.0)) v.fail("the rod has zero length");
  }
  readRodProperties(
      v, rod, {"model", "elements", "curve", "points", "curves_file", "index", "curves_units"});
  return rod;
}

void readInteractions(const JsonView& root, SceneDef& scene,
                      std::initializer_list<std::string_view> extraContactKeys) {
  if (const auto forces = root.find("forces"))
    for (const JsonView& f : forces->elements()) parseForce(f, scene);
  if (const auto cs = root.find("constraints"))
    for (const JsonView& c : cs->elements()) scene.constraints.push_back(parseConstraint(c, scene));
  if (const auto g = root.find("ground")) scene.ground = parseGround(*g);
  if (const auto os = root.find("obstacles"))
    for (const JsonView& o : os->elements()) scene.obstacles.push_back(detail::parseObstacle(o));
  if (const auto c = root.find("contact")) {
    std::vector<std::string_view> known{"radius", "margin",   "self",
                                        "rods",   "friction", "restitution"};
    known.insert(known.end(), extraContactKeys.begin(), extraContactKeys.end());
    c->requireKeys(known);
    ContactOptions& opt = scene.contact;
    if (const auto r = c->find("radius")) opt.radius = r->nonNegativeNumber();
    if (const auto m = c->find("margin")) opt.margin = m->positiveNumber();
    if (const auto f = c->find("friction")) opt.rodFriction = f->nonNegativeNumber();
    if (const auto e = c->find("restitution")) {
      opt.restitution = e->nonNegativeNumber();
      if (opt.restitution > 1.0) e->fail("expected a restitution in [0, 1]");
    }
    opt.selfContact = c->boolean("self", false);
    opt.rodContact = c->boolean("rods", false);
    if (const std::string why = opt.validate(); !why.empty()) c->fail(why);
  }
}

SceneDef parseScene(const JsonView& root) {
  SceneDef scene;
  root.requireObject();
  for (const char* key : {"sketch", "defaults", "fit", "gust", "parts", "world_height"})
    if (root.has(key))
      root.at(key).fail(
          "a scene with a sketch (\"sketch\", \"defaults\", \"fit\", \"gust\") is "
          "built by `superclothoid animate`; `simulate` runs the scene it writes "
          "(DIR/scene.json)");
  readSettings(root, scene);
  const std::filesystem::path source(root.source());
  const std::filesystem::path baseDir = source.has_parent_path() ? source.parent_path() : ".";
  const JsonView rods = root.at("rods");
  const std::vector<JsonView> items = rods.elements();
  if (items.empty()) rods.fail("expected at least one rod");
  for (std::size_t i = 0; i < items.size(); ++i) {
    scene.rods.push_back(readRod(items[i], i, scene, baseDir));
    if (scene.rodIndex(scene.rods[i].name) != i)
      items[i].fail("duplicate rod name \"" + scene.rods[i].name + "\"");
  }
  readInteractions(root, scene);
  for (std::size_t i = 0; i < scene.render.shapes.size(); ++i)
    if (const auto& a = scene.render.shapes[i].attachment; a && !scene.rodIndex(a->rod))
      root.at("render")
          .at("shapes")
          .at(i)
          .at("attachment")
          .at("rod")
          .fail("no rod named \"" + a->rod + "\"");
  if (const auto& photo = scene.render.photo) {
    // The photo's traced parts name rods; its files are resolved against the scene's folder
    // (as pipeline::trajectoryOf reads them) and must exist.
    const JsonView view = root.at("render").at("photo");
    for (std::size_t i = 0; i < photo->parts.size(); ++i)
      if (!scene.rodIndex(photo->parts[i].rod))
        view.at("parts").at(i).at("rod").fail("no rod named \"" + photo->parts[i].rod + "\"");
    std::vector<std::pair<const char*, std::string>> files = {{"image", photo->image}};
    if (photo->cleanPlate) files.emplace_back("clean_plate", *photo->cleanPlate);
    for (const auto& [key, name] : files) {
      std::filesystem::path file = name;
      if (file.is_relative()) file = baseDir / file;
      std::error_code ec;
      if (!std::filesystem::is_regular_file(file, ec))
        view.at(key).fail("the picture \"" + file.string() + "\" does not exist");
    }
  }
  return scene;
}

SceneDef loadScene(const std::filesystem::path& file) {
  const JsonView::Document doc = JsonView::parseFile(file);
  return parseScene(doc.root());
}

json sceneToJson(const SceneDef& scene) {
  json out = {{"gravity", vec(scene.gravity)},
              {"duration", scene.duration},
              {"dt", scene.dt},
              {"adaptive", scene.adaptive && scene.tolerance != StepOptions{}.tolerance
                               ? json{{"tolerance", scene.tolerance}}
                               : json(scene.adaptive)},
              {"integrator", std::string(physics::integratorName(scene.integrator))},
              {"fps", scene.fps},
              {"pixels_per_meter", scene.pixelsPerMeter},
              {"width", scene.width},
              {"height", scene.height},
              {"inverse_statics",
               {{"safety", scene.inverseStatics.safety}, {"strict", scene.inverseStatics.strict}}}};
  if (scene.threads != SceneDef{}.threads) out["threads"] = scene.threads;
  json rods = json::array();
  for (const RodDef& rod : scene.rods) {
    json r = {{"name", rod.name},
              {"model", std::string(rodModelName(rod.model))},
              {"elements", rod.elements}};
    if (rod.curve) r["curve"] = toJson(*rod.curve);
    else
      r["points"] = [&] {
        json points = json::array();
        for (const Vec2& p : rod.points) points.push_back(vec(p));
        return points;
      }();
    const Material& m = rod.material;
    r["material"] = {{"EI", m.bendingStiffness},
                     {"rhoS", m.massPerLength},
                     {"damping", m.internalDamping},
                     {"air", m.airDrag},
                     {"angle_damping", m.angleDamping}};
    switch (rod.rest) {
      case RestShape::AsDrawn: r["rest"] = "as-drawn"; break;
      case RestShape::Straight: r["rest"] = "straight"; break;
      case RestShape::InverseStatics: r["rest"] = "inverse-statics"; break;
      case RestShape::Explicit: r["rest"] = rod.restCoordinates; break;
    }
    r["left_end"] = {{"x", endToJson(rod.leftEnd.x)},
                     {"y", endToJson(rod.leftEnd.y)},
                     {"angle", endToJson(rod.leftEnd.angle)}};
    if (rod.initialVelocity != Vec2(0.0, 0.0)) r["initial_velocity"] = vec(rod.initialVelocity);
    if (rod.initialAngularVelocity != 0.0)
      r["initial_angular_velocity"] = rod.initialAngularVelocity;
    if (!rod.color.empty()) r["color"] = rod.color;
    if (rod.width > 0.0) r["width"] = rod.width;
    if (rod.paint) r["paint"] = detail::paintToJson(*rod.paint);
    if (rod.order) r["order"] = *rod.order;
    if (!rod.collisionGroup.empty()) r["group"] = rod.collisionGroup;
    rods.push_back(std::move(r));
  }
  out["rods"] = std::move(rods);

  auto rodName = [&](std::size_t i) { return scene.rods.at(i).name; };
  auto window = [](json& f, double from, double to) {
    f["from"] = from;
    if (to < 1e300) f["to"] = to;
  };
  json forces = json::array();
  for (const PointForce& f : scene.pointForces) {
    json j = {{"type", "point"}, {"rod", rodName(f.rod)}, {"s", f.s}, {"force", vec(f.force)}};
    if (f.torque != 0.0) j["torque"] = f.torque;
    window(j, f.from, f.to);
    forces.push_back(std::move(j));
  }
  for (const DistributedForce& f : scene.distributedForces) {
    json j = {{"type", "gust"}, {"rod", rodName(f.rod)}, {"force", vec(f.forcePerLength)}};
    window(j, f.from, f.to);
    forces.push_back(std::move(j));
  }
  if (!forces.empty()) out["forces"] = std::move(forces);

  json constraints = json::array();
  for (const ConstraintDef& c : scene.constraints) {
    using Type = ConstraintDef::Type;
    static const char* kContinuity[] = {"G0", "G1", "G2"};
    json j = {{"rod", rodName(c.rod)}};
    switch (c.type) {
      case Type::Position:
      case Type::Angle:
      case Type::Curvature:
        j["type"] = c.type == Type::Position ? "position"
                    : c.type == Type::Angle  ? "angle"
                                             : "curvature";
        j["s"] = abscissaToJson(c.s);
        if (c.targetPosition) j["target"] = vec(*c.targetPosition);
        if (c.target) j["target"] = *c.target;
        break;
      case Type::Loop:
        j["type"] = "loop";
        j["continuity"] = kContinuity[c.continuity];
        break;
      case Type::Glue:
        j["type"] = "glue";
        j["s"] = abscissaToJson(c.s);
        j["other"] = rodName(c.other);
        j["other_s"] = abscissaToJson(c.otherS);
        j["continuity"] = kContinuity[c.continuity];
        if (c.offset) j["offset"] = *c.offset;
        break;
    }
    constraints.push_back(std::move(j));
  }
  if (!constraints.empty()) out["constraints"] = std::move(constraints);

  if (scene.ground) {
    json g = {{"y", scene.ground->y}, {"friction", scene.ground->friction}};
    if (scene.ground->normal) g["normal"] = vec(*scene.ground->normal);
    out["ground"] = std::move(g);
  }
  json obstacles = json::array();
  for (const Obstacle& o : scene.obstacles) obstacles.push_back(detail::obstacleToJson(o));
  if (!obstacles.empty()) out["obstacles"] = std::move(obstacles);
  const ContactOptions& c = scene.contact;
  const ContactOptions defaults;
  if (c.radius != defaults.radius || c.margin != defaults.margin || c.selfContact || c.rodContact ||
      c.rodFriction != defaults.rodFriction || c.restitution != defaults.restitution)
    out["contact"] = {{"radius", c.radius},        {"margin", c.margin},
                      {"self", c.selfContact},     {"rods", c.rodContact},
                      {"friction", c.rodFriction}, {"restitution", c.restitution}};
  json render = json::object();
  if (scene.render.background) render["background"] = *scene.render.background;
  if (!scene.render.style.empty()) {
    json style = json::object();
    for (const auto& [key, value] : scene.render.style)
      // A named copy of the binding: clang 14 (the fuzz build) cannot capture a structured binding.
      std::visit([&, &name = key](const auto& v) { style[name] = v; }, value);
    render["style"] = std::move(style);
  }
  if (!scene.render.shapes.empty()) {
    json shapes = json::array();
    for (const Shape& shape : scene.render.shapes) shapes.push_back(detail::shapeToJson(shape));
    render["shapes"] = std::move(shapes);
  }
  if (scene.render.pageColor) render["page_color"] = *scene.render.pageColor;
  if (scene.render.photo) render["photo"] = detail::photoHintToJson(*scene.render.photo);
  if (!render.empty()) out["render"] = std::move(render);
  return out;
}

namespace detail {

Obstacle parseObstacle(const JsonView& o) {
  o.requireObject();
  const JsonView typeView = o.at("type");
  const std::string type = typeView.string();
  const double mu = frictionOf(o);
  Obstacle out;
  if (type == "halfplane" || type == "half-plane" || type == "half_plane") {
    o.requireKeys({"type", "point", "normal", "friction", "visible"});
    out = Obstacle::halfPlane(position(o.at("point")), unitNormalOf(o.at("normal")), mu);
  } else if (type == "segment") {
    o.requireKeys({"type", "a", "b", "friction", "visible"});
    const Vec2 a = position(o.at("a"));
    const JsonView bv = o.at("b");
    const Vec2 b = position(bv);
    if (!((b - a).norm() > 0.0)) bv.fail("the segment has zero length");
    out = Obstacle::segment(a, b, mu);
  } else if (type == "circle") {
    o.requireKeys({"type", "center", "radius", "friction", "visible"});
    out = Obstacle::circle(position(o.at("center")),
                           positiveAtMost(o.at("radius"), limits::kMaxCoordinate, "m"), mu);
  } else if (type == "polygon") {
    o.requireKeys({"type", "points", "friction", "visible"});
    const JsonView pv = o.at("points");
    if (pv.raw().is_array() && pv.raw().size() > limits::kMaxPolygonPoints)
      pv.fail("at most " + std::to_string(limits::kMaxPolygonPoints) + " points, got " +
              std::to_string(pv.raw().size()));
    out = Obstacle::polygon(positions(pv), mu);
    if (const std::string why = polygonProblem(out.points); !why.empty()) pv.fail(why);
  } else {
    typeView.fail("unknown obstacle type \"" + type +
                  "\" (expected halfplane, segment, circle or polygon)");
  }
  out.visible = o.boolean("visible", true);
  return out;
}

nlohmann::json obstacleToJson(const Obstacle& o) {
  nlohmann::json j;
  switch (o.kind) {
    case Obstacle::Kind::HalfPlane:
      j = {{"type", "halfplane"},
           {"point", {o.a.x(), o.a.y()}},
           {"normal", {o.normal.x(), o.normal.y()}}};
      break;
    case Obstacle::Kind::Segment:
      j = {{"type", "segment"}, {"a", {o.a.x(), o.a.y()}}, {"b", {o.b.x(), o.b.y()}}};
      break;
    case Obstacle::Kind::Circle:
      j = {{"type", "circle"}, {"center", {o.a.x(), o.a.y()}}, {"radius", o.radius}};
      break;
    case Obstacle::Kind::Polygon: {
      nlohmann::json pts = nlohmann::json::array();
      for (const Vec2& q : o.points) pts.push_back({q.x(), q.y()});
      j = {{"type", "polygon"}, {"points", std::move(pts)}};
      break;
    }
  }
  j["friction"] = o.friction;
  if (!o.visible) j["visible"] = false;
  return j;
}

std::string colourOf(const JsonView& v) {
  std::string c = v.string();
  if (!isColour(c)) v.fail("expected a colour \"#rrggbb\", got \"" + c + "\"");
  return c;
}

double unitNumber(const JsonView& v) {
  const double x = v.number();
  if (x < 0.0 || x > 1.0) v.fail("expected a number in [0, 1], got " + std::to_string(x));
  return x;
}

// A colour or null (none).
std::optional<std::string> optionalColour(const JsonView& v) {
  if (v.raw().is_null()) return std::nullopt;
  return colourOf(v);
}

// {"fill": "#rrggbb"|null, "fill_opacity", "fill_rule": "evenodd"|"nonzero", "stroke",
//  "stroke_opacity", "stroke_width" (px), "cap", "join", "miter_limit", "opacity"}: every
// key optional, defaults of geometry::Paint (SVG's, except that an absent fill is none).
Paint parsePaint(const JsonView& v) {
  v.requireObject();
  v.requireKeys({"fill", "fill_opacity", "fill_rule", "stroke", "stroke_opacity", "stroke_width",
                 "cap", "join", "miter_limit", "opacity"});
  Paint p;
  if (auto f = v.find("fill")) p.fill = optionalColour(*f);
  if (auto f = v.find("fill_opacity")) p.fillOpacity = unitNumber(*f);
  if (auto f = v.find("fill_rule")) {
    const std::string rule = f->string();
    if (rule != "evenodd" && rule != "nonzero")
      f->fail("expected \"evenodd\" or \"nonzero\", got \"" + rule + "\"");
    p.evenOdd = rule == "evenodd";
  }
  if (auto f = v.find("stroke")) p.stroke = optionalColour(*f);
  if (auto f = v.find("stroke_opacity")) p.strokeOpacity = unitNumber(*f);
  if (auto f = v.find("stroke_width")) p.strokeWidth = f->nonNegativeNumber();
  if (auto f = v.find("cap")) {
    const auto cap = parseLineCap(f->string());
    if (!cap) f->fail("expected \"butt\", \"round\" or \"square\", got \"" + f->string() + "\"");
    p.cap = *cap;
  }
  if (auto f = v.find("join")) {
    const auto join = parseLineJoin(f->string());
    if (!join) f->fail("expected \"miter\", \"round\" or \"bevel\", got \"" + f->string() + "\"");
    p.join = *join;
  }
  if (auto f = v.find("miter_limit")) {
    p.miterLimit = f->number();
    if (p.miterLimit < 1.0) f->fail("expected a number >= 1, got " + std::to_string(p.miterLimit));
  }
  if (auto f = v.find("opacity")) p.opacity = unitNumber(*f);
  return p;
}

nlohmann::json paintToJson(const Paint& p) {
  using json = nlohmann::json;
  return {{"fill", p.fill ? json(*p.fill) : json(nullptr)},
          {"fill_opacity", p.fillOpacity},
          {"fill_rule", p.evenOdd ? "evenodd" : "nonzero"},
          {"stroke", p.stroke ? json(*p.stroke) : json(nullptr)},
          {"stroke_opacity", p.strokeOpacity},
          {"stroke_width", p.strokeWidth},
          {"cap", lineCapName(p.cap)},
          {"join", lineJoinName(p.join)},
          {"miter_limit", p.miterLimit},
          {"opacity", p.opacity}};
}

int orderOf(const JsonView& v) {
  const long long o = v.integer();
  if (o < -1000000000LL || o > 1000000000LL) v.fail("expected an order within +-1e9");
  return static_cast<int>(o);
}

// {"id", "order", "paint", "paths": [{"points", "closed"}], "text": {...},
//  "attachment": {"rod", "s", "anchor", "angle"}} (json_parts.h).
Shape parseShape(const JsonView& v) {
  v.requireObject();
  v.requireKeys({"id", "order", "paint", "paths", "text", "attachment"});
  Shape sh;
  sh.id = v.string("id", "");
  if (auto o = v.find("order")) sh.order = orderOf(*o);
  if (auto p = v.find("paint")) sh.paint = parsePaint(*p);
  if (auto paths = v.find("paths"))
    for (const JsonView& pv : paths->elements()) {
      pv.requireObject();
      pv.requireKeys({"points", "closed"});
      ShapePath path;
      const JsonView points = pv.at("points");
      path.points = points.points();
      if (path.points.size() < 2) points.fail("expected at least 2 points");
      path.closed = pv.boolean("closed", false);
      sh.paths.push_back(std::move(path));
    }
  if (auto t = v.find("text")) {
    t->requireObject();
    t->requireKeys(
        {"text", "position", "angle", "font_size", "font_family", "bold", "italic", "anchor"});
    ShapeText text;
    text.text = t->at("text").string();
    text.position = t->at("position").vec2();
    text.angle = t->number("angle", 0.0);
    if (auto f = t->find("font_size")) text.fontSize = f->positiveNumber();
    text.fontFamily = t->string("font_family", text.fontFamily);
    text.bold = t->boolean("bold", false);
    text.italic = t->boolean("italic", false);
    if (auto a = t->find("anchor")) {
      text.anchor = a->string();
      if (text.anchor != "start" && text.anchor != "middle" && text.anchor != "end")
        a->fail("expected \"start\", \"middle\" or \"end\", got \"" + text.anchor + "\"");
    }
    sh.text = std::move(text);
  }
  if (auto a = v.find("attachment")) {
    a->requireObject();
    a->requireKeys({"rod", "s", "anchor", "angle"});
    Shape::Attachment at;
    at.rod = a->at("rod").string();
    at.s = a->at("s").nonNegativeNumber();
    at.anchor = a->at("anchor").vec2();
    at.angle = a->at("angle").number();
    sh.attachment = at;
  }
  if (sh.paths.empty() && !sh.text) v.fail("a shape needs \"paths\" or \"text\"");
  return sh;
}

nlohmann::json shapeToJson(const Shape& sh) {
  using json = nlohmann::json;
  auto vec = [](const Vec2& p) { return json{p.x(), p.y()}; };
  json j = {{"id", sh.id}, {"order", sh.order}, {"paint", paintToJson(sh.paint)}};
  json paths = json::array();
  for (const ShapePath& p : sh.paths) {
    json points = json::array();
    for (const Vec2& q : p.points) points.push_back(vec(q));
    paths.push_back({{"points", std::move(points)}, {"closed", p.closed}});
  }
  j["paths"] = std::move(paths);
  if (sh.text) {
    const ShapeText& t = *sh.text;
    j["text"] = {{"text", t.text},          {"position", vec(t.position)}, {"angle", t.angle},
                 {"font_size", t.fontSize}, {"font_family", t.fontFamily}, {"bold", t.bold},
                 {"italic", t.italic},      {"anchor", t.anchor}};
  }
  if (sh.attachment) {
    const Shape::Attachment& a = *sh.attachment;
    j["attachment"] = {{"rod", a.rod}, {"s", a.s}, {"anchor", vec(a.anchor)}, {"angle", a.angle}};
  }
  return j;
}

double frictionOf(const JsonView& o) {
  const auto f = o.find("friction");
  return f ? f->nonNegativeNumber() : 0.5;
}

bool isColour(const std::string& s) {
  return (s.size() == 7 || s.size() == 9) && s[0] == '#' &&
         std::all_of(s.begin() + 1, s.end(),
                     [](char c) { return std::isxdigit(static_cast<unsigned char>(c)); });
}

Vec2 unitNormalOf(const JsonView& v) {
  const Vec2 n = v.vec2();
  if (!(n.norm() > 0.0)) v.fail("the normal must be a non-zero vector");
  return n.normalized();
}

}  // namespace detail

}  // namespace sc::io
