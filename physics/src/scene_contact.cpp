// Scene "constraints", "ground", "obstacles" and "contact" -> a ConstraintContactHook.
#include "superclothoid/physics/scene_contact.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace sc {

namespace {

std::size_t findRod(const World& world, const JsonView& v) {
  const std::string name = v.string();
  for (std::size_t i = 0; i < world.rods().size(); ++i)
    if (world.rods()[i].name() == name) return i;
  std::string known;
  for (const Rod& r : world.rods()) known += (known.empty() ? "" : ", ") + ("'" + r.name() + "'");
  v.fail("unknown rod '" + name + "' (rods: " + (known.empty() ? "none" : known) + ")");
}

// An abscissa: a number in [0, L] or "end" (= L) / "start" (= 0).
double abscissa(const JsonView& v, const Rod& rod) {
  if (v.isString()) {
    const std::string w = v.string();
    if (w == "end") return rod.length();
    if (w == "start") return 0.0;
    v.fail("expected a number in [0, L] or \"start\"/\"end\", got \"" + w + "\"");
  }
  const double s = v.number();
  // Abscissae drawn at the end of a rod may be off by rounding of the fitted length.
  const double slack = 1e-9 * rod.length();
  if (s < -slack || s > rod.length() + slack) {
    std::ostringstream os;
    os << "s = " << s << " is outside [0, " << rod.length() << "] of rod '" << rod.name() << "'";
    v.fail(os.str());
  }
  return std::clamp(s, 0.0, rod.length());
}

int continuityOf(const JsonView& c, const char* fallback) {
  const auto f = c.find("continuity");
  const std::string k = f ? f->string() : std::string(fallback);
  if (k == "G0") return 0;
  if (k == "G1") return 1;
  if (k == "G2") return 2;
  (f ? *f : c).fail("expected \"G0\", \"G1\" or \"G2\", got \"" + k + "\"");
}

void requireCurvature(const JsonView& where, const Rod& rod) {
  if (rod.model() == RodModel::RigidChain)
    where.fail("curvature continuity needs a super-clothoid or super-circle rod; '" +
               rod.name() + "' is a rigid chain");
}

void parseConstraint(const JsonView& c, const World& world, ConstraintContactHook& hook) {
  c.requireObject();
  const JsonView typeView = c.at("type");
  const std::string type = typeView.string();
  const JsonView rodView = c.at("rod");
  const std::size_t ia = findRod(world, rodView);
  const Rod& ra = world.rod(ia);
  const AngleBasisCurve& ca = ra.curve();
  auto add = [&](BilateralConstraint bc) {
    bc.label = c.source() + ": " + c.path();
    validateConstraint(bc, world.rods());
    hook.addConstraint(bc);
  };
  if (type == "position" || type == "angle" || type == "curvature") {
    const double s = abscissa(c.at("s"), ra);
    const auto target = c.find("target");
    if (type == "position") {
      add(positionConstraint(ia, s, target ? target->vec2() : ra.position(s)));
    } else if (type == "angle") {
      add(angleConstraint(ia, s, target ? target->number() : ca.angle(s)));
    } else {
      requireCurvature(typeView, ra);
      add(curvatureConstraint(ia, s, target ? target->number() : ca.curvature(s)));
    }
    return;
  }
  if (type == "loop") {
    const int k = continuityOf(c, "G1");
    if (k == 2) requireCurvature(c, ra);
    for (BilateralConstraint bc : loopConstraints(ia, ca, k)) add(bc);
    return;
  }
  if (type == "glue") {
    const double sa = abscissa(c.at("s"), ra);
    std::size_t ib = ia;
    if (const auto o = c.find("other")) ib = findRod(world, *o);
    const Rod& rb = world.rod(ib);
    const JsonView sbView = c.at("other_s");
    const double sb = abscissa(sbView, rb);
    if (ib == ia && sa == sb) sbView.fail("a self-glue needs two different places of the rod");
    const int k = continuityOf(c, "G0");
    const ConstraintPlace pa{ia, sa}, pb{ib, sb};
    add(jointConstraint(ConstraintQuantity::Position, pa, pb));
    if (k >= 1) {
      // Default offset: the angle between the two places as drawn (a rigid corner); an
      // explicit offset keeps the nearest winding.
      const double drawn = ca.angle(sa) - rb.curve().angle(sb);
      double offset = drawn;
      if (const auto o = c.find("offset")) {
        offset = o->number();
        offset += 2.0 * std::numbers::pi * std::round((drawn - offset) / (2.0 * std::numbers::pi));
      }
      add(jointConstraint(ConstraintQuantity::Angle, pa, pb, offset));
    }
    if (k >= 2) {
      requireCurvature(c, ra);
      requireCurvature(c, rb);
      add(jointConstraint(ConstraintQuantity::Curvature, pa, pb));
    }
    return;
  }
  typeView.fail("unknown constraint type \"" + type +
                "\" (expected position, angle, curvature, loop or glue)");
}

Vec2 unitNormal(const JsonView& v) {
  const Vec2 n = v.vec2();
  if (!(n.norm() > 0.0)) v.fail("the normal must be a non-zero vector");
  return n.normalized();
}

double frictionOf(const JsonView& o) {
  const auto f = o.find("friction");
  return f ? f->nonNegativeNumber() : 0.5;
}

Obstacle parseObstacle(const JsonView& o) {
  o.requireObject();
  const JsonView typeView = o.at("type");
  const std::string type = typeView.string();
  const double mu = frictionOf(o);
  if (type == "halfplane") return Obstacle::halfPlane(o.at("point").vec2(), unitNormal(o.at("normal")), mu);
  if (type == "segment") {
    const Vec2 a = o.at("a").vec2();
    const JsonView bv = o.at("b");
    const Vec2 b = bv.vec2();
    if (!((b - a).norm() > 0.0)) bv.fail("the segment has zero length");
    return Obstacle::segment(a, b, mu);
  }
  if (type == "circle") return Obstacle::circle(o.at("center").vec2(), o.at("radius").positiveNumber(), mu);
  typeView.fail("unknown obstacle type \"" + type + "\" (expected halfplane, segment or circle)");
}

}  // namespace

std::shared_ptr<ConstraintContactHook> addSceneConstraintsAndContact(World& world,
                                                                     const SceneDef& scene,
                                                                     ContactStatsSink* stats) {
  if (!scene.raw.is_object()) return nullptr;
  const JsonView root(scene.raw, scene.source);
  auto hook = std::make_shared<ConstraintContactHook>();
  if (const auto cs = root.find("constraints"))
    for (const JsonView& c : cs->elements()) parseConstraint(c, world, *hook);
  if (const auto g = root.find("ground")) {
    if (g->isNumber()) {
      hook->addObstacle(Obstacle::ground(g->number(), 0.5));
    } else if (g->isObject()) {
      const double y = g->at("y").number();
      const auto n = g->find("normal");
      hook->addObstacle(Obstacle::ground(y, frictionOf(*g), n ? unitNormal(*n) : Vec2(0.0, 1.0)));
    } else if (!(g->raw().is_boolean() && !g->raw().get<bool>())) {
      g->fail("expected a number (y) or an object {\"y\", \"friction\", \"normal\"}");
    }
  }
  if (const auto os = root.find("obstacles"))
    for (const JsonView& o : os->elements()) hook->addObstacle(parseObstacle(o));
  if (const auto c = root.find("contact")) {
    c->requireObject();
    ContactOptions& opt = hook->options();
    if (const auto r = c->find("radius")) opt.radius = r->nonNegativeNumber();
    if (const auto m = c->find("margin")) opt.margin = m->positiveNumber();
    if (const auto f = c->find("friction")) opt.rodFriction = f->nonNegativeNumber();
    opt.selfContact = c->boolean("self", false);
    opt.rodContact = c->boolean("rods", false);
  }
  if (hook->constraints().empty() && hook->obstacles().empty() && !hook->options().selfContact &&
      !hook->options().rodContact)
    return nullptr;
  hook->validate(world);
  if (stats) hook->setExternalSink(stats);
  world.addHook(hook);
  return hook;
}

}  // namespace sc
