#include "superclothoid/render/trajectory.h"

#include <algorithm>
#include <cmath>

#include "superclothoid/geometry/curves_file.h"

namespace sc {
namespace {

SceneObstacle parseObstacle(const JsonView& view) {
  view.requireObject();
  SceneObstacle o;
  const std::string type = view.at("type").string();
  if (type == "segment") {
    o.type = SceneObstacle::Type::Segment;
    o.a = view.at("a").vec2();
    o.b = view.at("b").vec2();
  } else if (type == "circle") {
    o.type = SceneObstacle::Type::Circle;
    o.a = view.at("center").vec2();
    o.radius = view.at("radius").positiveNumber();
  } else if (type == "halfplane" || type == "half-plane" || type == "half_plane") {
    o.type = SceneObstacle::Type::HalfPlane;
    o.a = view.at("point").vec2();
    const Vec2 n = view.at("normal").vec2();
    if (n.norm() == 0.0) view.at("normal").fail("expected a non-zero normal");
    o.b = n.normalized();
  } else {
    view.at("type").fail("unknown obstacle type \"" + type +
                         "\" (expected segment, circle or halfplane)");
  }
  return o;
}

RodStyle parseRodStyle(const JsonView& view) {
  view.requireObject();
  RodStyle r;
  r.name = view.string("name", "");
  r.model = view.string("model", "");
  if (auto e = view.find("elements")) r.elements = static_cast<int>(e->integer());
  if (auto l = view.find("length")) r.length = l->nonNegativeNumber();
  if (auto c = view.find("color")) {
    r.color = c->string();
    const std::string& s = *r.color;
    const bool hex = (s.size() == 7 || s.size() == 9) && s[0] == '#' &&
                     std::all_of(s.begin() + 1, s.end(), [](char ch) { return std::isxdigit(
                                                             static_cast<unsigned char>(ch)); });
    if (!hex) c->fail("expected a colour \"#rrggbb\", got \"" + s + "\"");
  }
  if (auto w = view.find("width")) r.width = w->positiveNumber();
  if (auto w = view.find("tip_width")) r.tipWidth = w->nonNegativeNumber();
  if (auto rc = view.find("rest_curve")) r.restCurve = parseCurve(*rc);
  return r;
}

RodState parseRodState(const JsonView& view) {
  view.requireObject();
  RodState r;
  r.name = view.string("name", "");
  const JsonView points = view.at("points");
  r.points = points.points();
  if (r.points.size() < 2) points.fail("expected at least 2 points");
  if (auto c = view.find("curve")) r.curve = parseCurve(*c);
  if (auto c = view.find("contacts")) r.contacts = c->points();
  if (auto e = view.find("energy")) {
    e->requireObject();
    r.kinetic = e->number("kinetic", 0.0);
    r.elastic = e->number("elastic", 0.0);
    r.gravity = e->number("gravity", 0.0);
  }
  return r;
}

// Linear blend of two curves with the same model and lengths; std::nullopt otherwise.
std::optional<AngleBasisCurve> blend(const AngleBasisCurve& a, const AngleBasisCurve& b,
                                     double w) {
  if (a.model() != b.model() || a.lengths() != b.lengths()) return std::nullopt;
  std::vector<double> c(a.coordinateCount());
  for (std::size_t i = 0; i < c.size(); ++i)
    c[i] = (1.0 - w) * a.coordinates()[i] + w * b.coordinates()[i];
  return AngleBasisCurve(a.model(), (1.0 - w) * a.origin() + w * b.origin(),
                         (1.0 - w) * a.startAngle() + w * b.startAngle(), a.lengths(),
                         std::move(c));
}

}  // namespace

double Trajectory::duration() const {
  if (scene.duration > 0.0) return scene.duration;
  return frames.empty() ? 0.0 : frames.back().t;
}

TrajectoryFrame Trajectory::at(double t) const {
  if (frames.size() == 1 || t <= frames.front().t) {
    TrajectoryFrame f = frames.front();
    f.t = t;
    return f;
  }
  if (t >= frames.back().t) {
    TrajectoryFrame f = frames.back();
    f.t = t;
    return f;
  }
  auto it = std::upper_bound(frames.begin(), frames.end(), t,
                             [](double v, const TrajectoryFrame& f) { return v < f.t; });
  const TrajectoryFrame& b = *it;
  const TrajectoryFrame& a = *(it - 1);
  const double span = b.t - a.t;
  const double w = span > 0.0 ? (t - a.t) / span : 0.0;
  // Near a recorded frame, take it as is (no blending artefacts on exact times).
  constexpr double kSnap = 1e-9;  // s, far below any frame interval
  if (t - a.t <= kSnap) {
    TrajectoryFrame f = a;
    f.t = t;
    return f;
  }
  if (b.t - t <= kSnap) {
    TrajectoryFrame f = b;
    f.t = t;
    return f;
  }
  TrajectoryFrame f = w < 0.5 ? a : b;  // contacts, energies: the nearer frame
  f.t = t;
  for (std::size_t i = 0; i < f.rods.size() && i < a.rods.size() && i < b.rods.size(); ++i) {
    const RodState& ra = a.rods[i];
    const RodState& rb = b.rods[i];
    RodState& out = f.rods[i];
    if (ra.points.size() == rb.points.size()) {
      out.points.resize(ra.points.size());
      for (std::size_t k = 0; k < ra.points.size(); ++k)
        out.points[k] = (1.0 - w) * ra.points[k] + w * rb.points[k];
    }
    out.curve.reset();
    if (ra.curve && rb.curve) out.curve = blend(*ra.curve, *rb.curve, w);
  }
  return f;
}

Trajectory parseTrajectory(const JsonView& root, const std::filesystem::path& baseDir) {
  root.requireObject();
  Trajectory tr;
  tr.source = root.source();
  const JsonView scene = root.at("scene");
  scene.requireObject();
  TrajectoryScene& s = tr.scene;
  if (auto p = scene.find("pixels_per_meter")) s.pixelsPerMeter = p->positiveNumber();
  if (auto w = scene.find("width"); w && !w->raw().is_null()) s.width = w->nonNegativeNumber();
  if (auto h = scene.find("height"); h && !h->raw().is_null()) s.height = h->nonNegativeNumber();
  if ((s.width > 0.0) != (s.height > 0.0))
    scene.fail("give both \"width\" and \"height\" (> 0), or neither");
  if (auto g = scene.find("gravity")) s.gravity = g->vec2();
  if (auto g = scene.find("ground"); g && !g->raw().is_null()) {
    s.groundY = g->at("y").number();
    s.groundFriction = g->number("friction", 0.0);
  }
  if (auto obs = scene.find("obstacles"))
    for (const JsonView& o : obs->elements()) s.obstacles.push_back(parseObstacle(o));
  if (auto f = scene.find("fps")) s.fps = f->positiveNumber();
  if (auto d = scene.find("duration")) s.duration = d->nonNegativeNumber();
  if (auto rods = scene.find("rods"))
    for (const JsonView& r : rods->elements()) s.rods.push_back(parseRodStyle(r));
  if (auto render = scene.find("render"); render && !render->raw().is_null()) {
    render->requireObject();
    if (auto bg = render->find("background"); bg && !bg->raw().is_null()) {
      std::filesystem::path p = bg->string();
      if (p.is_relative()) p = baseDir / p;
      std::error_code ec;
      if (!std::filesystem::is_regular_file(p, ec))
        bg->fail("background picture \"" + p.string() + "\" does not exist");
      s.background = p;
    }
    if (auto st = render->find("style")) {
      st->requireObject();
      s.style = st->raw();
    }
  }

  const JsonView frames = root.at("frames");
  if (frames.size() == 0) frames.fail("expected at least one frame");
  for (const JsonView& fv : frames.elements()) {
    fv.requireObject();
    TrajectoryFrame f;
    f.t = fv.at("t").number();
    if (!tr.frames.empty() && f.t < tr.frames.back().t)
      fv.at("t").fail("frame times must not decrease (previous " +
                      std::to_string(tr.frames.back().t) + ")");
    for (const JsonView& rv : fv.at("rods").elements()) f.rods.push_back(parseRodState(rv));
    tr.frames.push_back(std::move(f));
  }
  return tr;
}

Trajectory readTrajectoryFile(const std::filesystem::path& file) {
  const JsonView::Document doc = JsonView::parseFile(file);
  return parseTrajectory(doc.root(), file.parent_path());
}

}  // namespace sc
