// Scene parsing (DESIGN.md section 8), building rods and worlds, and trajectory recording.
#include "superclothoid/physics/scene.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <numbers>
#include <sstream>

#include "superclothoid/geometry/curves_file.h"
#include "superclothoid/physics/inverse_statics.h"
#include "superclothoid/physics/scene_contact.h"

namespace sc {
namespace {

const char* kModelNames = "\"super-clothoid\", \"super-circle\" or \"rigid-chain\"";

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
    keys.emplace_back(t, item.at(column).number());
  }
  return keys;
}

// "clamped" | "free" | {"keyframes": ...} | {"sine": {...}}. For positions, `axis` is 0 or 1
// and values are [x, y] pairs; for the angle axis = -1.
EndCoordinate parseEnd(const JsonView& v, int axis, double drawn) {
  EndCoordinate end;
  if (v.isString()) {
    const std::string s = v.string();
    if (s == "clamped") end.mode = EndMode::Clamped;
    else if (s == "free") end.mode = EndMode::Free;
    else v.fail("expected \"clamped\", \"free\" or a motion object, got \"" + s + "\"");
    return end;
  }
  if (!v.isObject()) v.fail("expected \"clamped\", \"free\" or a motion object");
  end.mode = EndMode::Driven;
  const bool relative = v.boolean("relative", false);
  if (const auto keys = v.find("keyframes")) {
    const bool smooth = v.boolean("smooth", false);
    auto k = axis < 0 ? parseKeyframes(*keys, 1, 2)
                      : parseKeyframes(*keys, static_cast<std::size_t>(axis) + 1, 3);
    if (relative)
      for (auto& kv : k) kv.second += drawn;
    end.motion = Motion::fromKeyframes(std::move(k), smooth);
  } else if (const auto sine = v.find("sine")) {
    sine->requireObject();
    double amplitude = 0.0;
    const JsonView a = sine->at("amplitude");
    if (axis < 0) amplitude = a.number();
    else amplitude = a.isArray() ? a.vec2()[axis] : (axis == 0 ? a.number() : 0.0);
    const double frequency = sine->at("frequency").nonNegativeNumber();
    const double phase = sine->number("phase", 0.0);
    // Centred on the drawn value, so the motion starts there when phase = 0.
    end.motion = Motion::sine(drawn, amplitude, frequency, phase);
  } else {
    v.fail("expected a motion with \"keyframes\" or \"sine\"");
  }
  return end;
}

RestShape parseRest(const JsonView& v) {
  const std::string s = v.string();
  if (s == "as-drawn") return RestShape::AsDrawn;
  if (s == "straight") return RestShape::Straight;
  if (s == "inverse-statics") return RestShape::InverseStatics;
  v.fail("expected \"as-drawn\", \"straight\", \"inverse-statics\" or an array of rest "
         "curvatures, got \"" + s + "\"");
}

RodDef parseRod(const JsonView& v, std::size_t index, const SceneDef& scene,
                const std::filesystem::path& baseDir) {
  v.requireObject();
  RodDef rod;
  rod.name = v.string("name", "rod" + std::to_string(index));
  std::optional<RodModel> model;
  if (const auto m = v.find("model")) model = parseModel(*m);
  std::optional<std::size_t> elements;
  if (const auto e = v.find("elements")) {
    const long long n = e->integer();
    if (n < 1 || n > 100000) e->fail("expected an integer >= 1");
    elements = static_cast<std::size_t>(n);
  }

  if (const auto c = v.find("curve")) {
    c->requireObject();
    AngleBasisCurve curve;
    try {
      curve = parseCurve(*c, model ? std::optional<CurveModel>(toCurveModel(*model)) : std::nullopt);
    } catch (const std::invalid_argument& e) {
      c->fail(e.what());
    }
    if (!(curve.length() > 0.0)) c->fail("expected a curve of positive length");
    rod.curve = curve;
  } else if (const auto p = v.find("points")) {
    rod.points = p->points();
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
    if (!v.has("name") && !record.name.empty()) rod.name = record.name;
    if (record.color) rod.color = *record.color;
    if (record.strokeWidth) rod.width = *record.strokeWidth;
    const std::string units = v.string("curves_units", "pixels");
    if (units == "pixels") {
      const double height = doc.height > 0 ? doc.height : scene.height;
      const double k = 1.0 / scene.pixelsPerMeter;
      rod.curve = record.curve.mapped(k, true, Vec2(0.0, height * k));
    } else if (units == "meters") {
      rod.curve = record.curve;
    } else {
      v.at("curves_units").fail("expected \"pixels\" or \"meters\"");
    }
  } else if (v.has("stroke")) {
    v.at("stroke").fail(
        "rods from sketch strokes are built by the pipeline (superclothoid animate); give "
        "\"curve\", \"points\" or \"curves_file\"");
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
    for (std::size_t i = 1; i < rod.points.size(); ++i) length += (rod.points[i] - rod.points[i - 1]).norm();
    if (!(length > 0.0)) v.fail("the rod has zero length");
    if (rod.model == RodModel::RigidChain && rod.elements < 1) v.fail("a rigid chain needs >= 1 element");
  }

  if (const auto mat = v.find("material")) {
    mat->requireObject();
    rod.material.EI = optionalPositive(*mat, "EI", rod.material.EI);
    rod.material.rhoS = optionalPositive(*mat, "rhoS", rod.material.rhoS);
    rod.material.damping = optionalNonNegative(*mat, "damping", 0.0);
    rod.material.air = optionalNonNegative(*mat, "air", 0.0);
    rod.material.angleDamping = optionalNonNegative(*mat, "angle_damping", 0.0);
  }
  if (const auto r = v.find("rest")) {
    if (r->isArray()) {
      rod.rest = RestShape::Explicit;
      rod.restCoordinates = r->numbers();
    } else {
      rod.rest = parseRest(*r);
    }
  }

  // Drawn base values (for sine centres and relative keyframes).
  Vec2 r0 = rod.curve ? rod.curve->origin() : rod.points.front();
  double theta0 = rod.curve ? rod.curve->startAngle()
                            : std::atan2(rod.points[1].y() - rod.points[0].y(),
                                         rod.points[1].x() - rod.points[0].x());
  if (const auto end = v.find("left_end")) {
    end->requireObject();
    if (const auto p = end->find("position")) {
      rod.leftEnd.x = parseEnd(*p, 0, r0.x());
      rod.leftEnd.y = parseEnd(*p, 1, r0.y());
    }
    if (const auto x = end->find("x")) rod.leftEnd.x = parseEnd(*x, -1, r0.x());
    if (const auto y = end->find("y")) rod.leftEnd.y = parseEnd(*y, -1, r0.y());
    if (const auto a = end->find("angle")) rod.leftEnd.angle = parseEnd(*a, -1, theta0);
  }
  if (const auto iv = v.find("initial_velocity")) rod.initialVelocity = iv->vec2();
  rod.initialAngularVelocity = v.number("initial_angular_velocity", 0.0);
  if (const auto c = v.find("color")) rod.color = c->string();
  if (const auto w = v.find("width")) rod.width = w->nonNegativeNumber();
  return rod;
}

ForceDef parseForce(const JsonView& v, const SceneDef& scene) {
  v.requireObject();
  ForceDef f;
  const std::string type = v.string("type", "point");
  if (type == "point") f.kind = ForceDef::Kind::Point;
  else if (type == "gust") f.kind = ForceDef::Kind::Gust;
  else v.at("type").fail("expected \"point\" or \"gust\", got \"" + type + "\"");
  const JsonView rod = v.at("rod");
  f.rod = rod.string();
  const bool known = std::any_of(scene.rods.begin(), scene.rods.end(),
                                 [&](const RodDef& r) { return r.name == f.rod; });
  if (!known) rod.fail("no rod named \"" + f.rod + "\"");
  if (f.kind == ForceDef::Kind::Point) f.s = v.at("s").nonNegativeNumber();
  f.force = v.at("force").vec2();
  f.from = v.number("from", 0.0);
  f.to = v.number("to", 1e300);
  if (!(f.to > f.from)) v.at("to").fail("expected \"to\" > \"from\"");
  return f;
}

}  // namespace

SceneDef parseScene(const JsonView& root) {
  root.requireObject();
  SceneDef scene;
  scene.source = root.source();
  scene.raw = root.raw();
  if (const auto g = root.find("gravity")) scene.gravity = g->vec2();
  scene.duration = optionalPositive(root, "duration", scene.duration);
  scene.dt = optionalPositive(root, "dt", scene.dt);
  scene.adaptive = root.boolean("adaptive", scene.adaptive);
  scene.fps = optionalPositive(root, "fps", scene.fps);
  scene.pixelsPerMeter = optionalPositive(root, "pixels_per_meter", scene.pixelsPerMeter);
  scene.width = optionalNonNegative(root, "width", 0.0);
  scene.height = optionalNonNegative(root, "height", 0.0);
  if (const auto ground = root.find("ground")) {
    ground->requireObject();
    scene.groundY = ground->number("y", 0.0);
  }
  if (const auto render = root.find("render")) scene.render = render->raw();
  const std::filesystem::path baseDir =
      std::filesystem::path(root.source()).has_parent_path() ? std::filesystem::path(root.source()).parent_path()
                                                             : std::filesystem::path(".");
  const JsonView rods = root.at("rods");
  const std::vector<JsonView> items = rods.elements();
  if (items.empty()) rods.fail("expected at least one rod");
  for (std::size_t i = 0; i < items.size(); ++i) {
    scene.rods.push_back(parseRod(items[i], i, scene, baseDir));
    for (std::size_t k = 0; k < i; ++k)
      if (scene.rods[k].name == scene.rods[i].name)
        items[i].fail("duplicate rod name \"" + scene.rods[i].name + "\"");
  }
  if (const auto forces = root.find("forces"))
    for (const JsonView& f : forces->elements()) scene.forces.push_back(parseForce(f, scene));
  return scene;
}

SceneDef loadScene(const std::filesystem::path& file) {
  const JsonView::Document doc = JsonView::parseFile(file);
  return parseScene(doc.root());
}

AngleBasisCurve approximatePolyline(const std::vector<Vec2>& input, RodModel model,
                                    std::size_t elements) {
  std::vector<Vec2> pts;
  for (const Vec2& p : input) {
    if (!p.allFinite()) throw std::invalid_argument("polyline point is not finite");
    if (pts.empty() || (p - pts.back()).norm() > 1e-12) pts.push_back(p);
  }
  if (pts.size() < 2) throw std::invalid_argument("polyline has zero length");
  if (elements < 1) throw std::invalid_argument("need at least one element");
  // Arc length and unwrapped segment angles.
  std::vector<double> s(pts.size(), 0.0), mid, ang;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const Vec2 d = pts[i] - pts[i - 1];
    s[i] = s[i - 1] + d.norm();
    double a = std::atan2(d.y(), d.x());
    if (!ang.empty()) {
      while (a - ang.back() > std::numbers::pi) a -= 2 * std::numbers::pi;
      while (a - ang.back() < -std::numbers::pi) a += 2 * std::numbers::pi;
    }
    ang.push_back(a);
    mid.push_back(0.5 * (s[i] + s[i - 1]));
  }
  const double L = s.back();
  // Tangent angle at arc length x: linear between segment midpoints.
  auto angleAt = [&](double x) {
    if (x <= mid.front()) return ang.front();
    if (x >= mid.back()) return ang.back();
    const std::size_t k = static_cast<std::size_t>(std::upper_bound(mid.begin(), mid.end(), x) - mid.begin());
    const double w = (x - mid[k - 1]) / (mid[k] - mid[k - 1]);
    return ang[k - 1] + w * (ang[k] - ang[k - 1]);
  };
  auto pointAt = [&](double x) {
    const std::size_t k = std::min<std::size_t>(
        pts.size() - 1, static_cast<std::size_t>(std::upper_bound(s.begin(), s.end(), x) - s.begin()));
    if (k == 0) return pts.front();
    const double w = (x - s[k - 1]) / std::max(1e-300, s[k] - s[k - 1]);
    return Vec2(pts[k - 1] + w * (pts[k] - pts[k - 1]));
  };
  const std::size_t N = elements;
  const double l = L / static_cast<double>(N);
  std::vector<double> theta(N + 1);
  for (std::size_t j = 0; j <= N; ++j) theta[j] = angleAt(l * static_cast<double>(j));
  switch (model) {
    case RodModel::SuperClothoid: {
      // Nodal curvatures from the angle differences (central inside, one-sided at the ends).
      std::vector<double> k(N + 1);
      for (std::size_t j = 0; j <= N; ++j) {
        const std::size_t a = j == 0 ? 0 : j - 1, b = j == N ? N : j + 1;
        k[j] = (theta[b] - theta[a]) / (l * static_cast<double>(b - a));
      }
      return AngleBasisCurve(CurveModel::Clothoid, pts.front(), theta[0], std::vector<double>(N, l), k);
    }
    case RodModel::SuperCircle: {
      std::vector<double> k(N);
      for (std::size_t e = 0; e < N; ++e) k[e] = (theta[e + 1] - theta[e]) / l;
      return AngleBasisCurve(CurveModel::Arcs, pts.front(), theta[0], std::vector<double>(N, l), k);
    }
    case RodModel::RigidChain: {
      // Chords between points of the polyline at uniform arc length.
      std::vector<Vec2> nodes(N + 1);
      for (std::size_t j = 0; j <= N; ++j) nodes[j] = pointAt(l * static_cast<double>(j));
      std::vector<double> lengths(N), angles(N);
      for (std::size_t e = 0; e < N; ++e) {
        const Vec2 d = nodes[e + 1] - nodes[e];
        lengths[e] = std::max(d.norm(), 1e-9 * L);
        double a = std::atan2(d.y(), d.x());
        if (e > 0) {
          while (a - angles[e - 1] > std::numbers::pi) a -= 2 * std::numbers::pi;
          while (a - angles[e - 1] < -std::numbers::pi) a += 2 * std::numbers::pi;
        }
        angles[e] = a;
      }
      std::vector<double> joints(N - 1);
      for (std::size_t j = 0; j + 1 < N; ++j) joints[j] = angles[j + 1] - angles[j];
      return AngleBasisCurve(CurveModel::Polyline, pts.front(), angles[0], lengths, joints);
    }
  }
  throw std::invalid_argument("unknown rod model");
}

Rod buildRod(const RodDef& def, std::vector<std::string>* /*notes*/) {
  const AngleBasisCurve shape =
      def.curve ? *def.curve : approximatePolyline(def.points, def.model, std::max<std::size_t>(1, def.elements));
  Rod rod(def.name.empty() ? std::string("rod") : def.name, def.model, shape,
          def.material.toMaterial(), def.leftEnd);
  const auto m = static_cast<Eigen::Index>(rod.coordinateCount());
  switch (def.rest) {
    case RestShape::AsDrawn: break;
    case RestShape::Straight: rod.setRestCoordinates(Eigen::VectorXd::Zero(m)); break;
    case RestShape::InverseStatics: break;  // needs gravity: applied by buildWorld
    case RestShape::Explicit:
      if (def.restCoordinates.size() != static_cast<std::size_t>(m))
        throw std::invalid_argument("rod '" + rod.name() + "': \"rest\" has " +
                                    std::to_string(def.restCoordinates.size()) +
                                    " values, the rod has " + std::to_string(m) +
                                    " curvature coordinates");
      rod.setRestCoordinates(Eigen::Map<const Eigen::VectorXd>(def.restCoordinates.data(), m));
      break;
  }
  Eigen::VectorXd v = rod.velocities();
  if (!rod.isPrescribed(rod.xIndex())) v[m + 1] = def.initialVelocity.x();
  if (!rod.isPrescribed(rod.yIndex())) v[m + 2] = def.initialVelocity.y();
  if (!rod.isPrescribed(rod.angleIndex())) v[m] = def.initialAngularVelocity;
  rod.setState(rod.coordinates(), v);
  return rod;
}

InverseStaticsOptions parseInverseStaticsOptions(const JsonView& root,
                                                 InverseStaticsOptions defaults) {
  if (const auto v = root.find("inverse_statics")) {
    defaults.safety = v->number("safety", defaults.safety);
    defaults.strict = v->boolean("strict", defaults.strict);
    if (const std::string why = defaults.validate(); !why.empty()) v->at("safety").fail(why);
  }
  return defaults;
}

World buildWorld(const SceneDef& scene, std::vector<std::string>* notes) {
  World world(scene.gravity);
  const InverseStaticsOptions staticsOptions =
      scene.raw.is_object() ? parseInverseStaticsOptions(JsonView(scene.raw, scene.source))
                            : InverseStaticsOptions{};
  for (std::size_t i = 0; i < scene.rods.size(); ++i) {
    const RodDef& def = scene.rods[i];
    Rod rod = buildRod(def, notes);
    if (def.rest == RestShape::InverseStatics) {
      // Velocities are zeroed by the solve; the initial rigid motion is applied again.
      const Eigen::VectorXd v = rod.velocities();
      const InverseStaticsResult res = applyInverseStatics(rod, scene.gravity, staticsOptions);
      if (!res.ok)  // strict, and the material cannot hold the drawing: the user's input
        throw InputError(scene.source, "$.rods[" + std::to_string(i) + "].material",
                         "inverse statics: " + res.message);
      rod.setState(rod.coordinates(), v);
      if (notes && !res.message.empty()) notes->push_back(res.message);  // names the rod
    }
    world.addRod(std::move(rod));
  }
  world.options().maxStep = scene.dt;
  world.options().adaptive = scene.adaptive;
  auto rodIndex = [&](const std::string& name) {
    for (std::size_t i = 0; i < world.rods().size(); ++i)
      if (world.rods()[i].name() == name) return i;
    throw std::invalid_argument("no rod named '" + name + "'");
  };
  for (const ForceDef& f : scene.forces) {
    const std::size_t i = rodIndex(f.rod);
    if (f.kind == ForceDef::Kind::Point)
      world.addPointForce({i, std::min(f.s, world.rod(i).length()), f.force, 0.0, f.from, f.to});
    else
      world.addDistributedForce({i, f.force, f.from, f.to});
  }
  return world;
}

nlohmann::json frameJson(const World& world, std::size_t samples) {
  nlohmann::json rods = nlohmann::json::array();
  for (std::size_t i = 0; i < world.rods().size(); ++i) {
    const Rod& rod = world.rods()[i];
    nlohmann::json points = nlohmann::json::array();
    for (const Vec2& p : rod.sample(samples)) points.push_back({p.x(), p.y()});
    const RodDynamics d = world.evaluate(i);
    const Eigen::VectorXd& q = rod.coordinates();
    rods.push_back({{"name", rod.name()},
                    {"points", points},
                    {"q", std::vector<double>(q.data(), q.data() + q.size())},
                    {"energy",
                     {{"kinetic", d.kineticEnergy},
                      {"elastic", d.elasticEnergy},
                      {"gravity", d.gravityEnergy}}}});
  }
  return {{"t", world.time()}, {"rods", rods}};
}

nlohmann::json SimulationRecord::toJson() const {
  nlohmann::json s = {{"steps", stats.steps},     {"retries", stats.retries},
                      {"cpu_s", stats.cpuSeconds}, {"min_step", stats.minStep},
                      {"max_step", stats.maxStep}, {"frames", frames.size()},
                      {"notes", notes}};
  if (!contactStats.is_null()) s["contact"] = contactStats;
  return {{"scene", scene}, {"frames", frames}, {"stats", s}};
}

SimulationRecord simulateScene(const SceneDef& def, const TrajectoryOptions& options) {
  SimulationRecord out;
  World world = buildWorld(def, &out.notes);
  const std::shared_ptr<ConstraintContactHook> contact = addSceneConstraintsAndContact(world, def);
  nlohmann::json rods = nlohmann::json::array();
  for (std::size_t i = 0; i < world.rods().size(); ++i) {
    const Rod& rod = world.rods()[i];
    nlohmann::json r = {{"name", rod.name()},
                        {"model", std::string(rodModelName(rod.model()))},
                        {"elements", rod.elementCount()},
                        {"length", rod.length()}};
    r["color"] = def.rods[i].color.empty() ? nlohmann::json(nullptr) : nlohmann::json(def.rods[i].color);
    r["width"] = def.rods[i].width > 0 ? nlohmann::json(def.rods[i].width) : nlohmann::json(nullptr);
    rods.push_back(r);
  }
  out.scene = {{"pixels_per_meter", def.pixelsPerMeter},
               {"width", def.width},
               {"height", def.height},
               {"gravity", {def.gravity.x(), def.gravity.y()}},
               {"fps", def.fps},
               {"duration", def.duration},
               {"rods", rods}};
  if (def.groundY) out.scene["ground"] = {{"y", *def.groundY}};
  // Obstacles for the renderer (same schema); an inclined ground is drawn as a half-plane.
  if (def.raw.is_object()) {
    nlohmann::json obstacles = def.raw.value("obstacles", nlohmann::json::array());
    const nlohmann::json ground = def.raw.value("ground", nlohmann::json());
    if (ground.is_object() && ground.contains("normal")) {
      obstacles.push_back({{"type", "halfplane"},
                           {"point", {0.0, ground.value("y", 0.0)}},
                           {"normal", ground["normal"]}});
      out.scene.erase("ground");
    }
    if (!obstacles.empty()) out.scene["obstacles"] = obstacles;
  }
  if (!def.render.is_null()) out.scene["render"] = def.render;

  const std::size_t samples = std::max<std::size_t>(2, options.samples);
  out.frames.push_back(frameJson(world, samples));
  const auto frameCount = static_cast<long long>(std::floor(def.duration * def.fps + 1e-9));
  for (long long k = 1; k <= frameCount + 1; ++k) {
    double t = static_cast<double>(k) / def.fps;
    if (k == frameCount + 1) {
      if (def.duration - world.time() <= 1e-9 * def.duration) break;
      t = def.duration;  // the last frame lands on the duration
    }
    world.advanceTo(t);
    out.frames.push_back(frameJson(world, samples));
  }
  out.stats = world.stats();
  if (contact) out.contactStats = contact->stats().toJson();
  return out;
}

}  // namespace sc
