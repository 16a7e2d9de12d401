// A scene's constraints, ground, obstacles and contact -> one ConstraintContactHook
// (scene.h; the rows are built by constraints.h, the solve is contact.h's).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "superclothoid/geometry/angles.h"
#include "superclothoid/geometry/input_error.h"
#include "superclothoid/physics/scene.h"

namespace sc::physics {
using namespace sc::geometry;
namespace {

// An abscissa in [0, L] of `rod`; `where` names it in messages.
double resolveAbscissa(const Abscissa& a, const Rod& rod, const std::string& source,
                       const std::string& where) {
  if (a.atEnd) return rod.length();
  // Abscissae drawn at the end of a rod may be off by rounding of the fitted length.
  const double slack = 1e-9 * rod.length();
  if (a.s < -slack || a.s > rod.length() + slack) {
    std::ostringstream os;
    os << "s = " << a.s << " is outside [0, " << rod.length() << "] of rod '" << rod.name() << "'";
    throw InputError(source, where, os.str());
  }
  return std::clamp(a.s, 0.0, rod.length());
}

void requireCurvature(const Rod& rod, const std::string& source, const std::string& where) {
  if (rod.model() == RodModel::RigidChain)
    throw InputError(source, where,
                     "curvature continuity needs a super-clothoid or super-circle rod; '" +
                         rod.name() + "' is a rigid chain");
}

void addConstraint(const ConstraintDef& c, const World& world, const std::string& source,
                   ConstraintContactHook& hook) {
  const std::size_t ia = c.rod;
  const Rod& ra = world.rod(ia);
  const AngleBasisCurve& ca = ra.curve();
  auto add = [&](BilateralConstraint bc) {
    bc.label = source + ": " + c.where;
    validateConstraint(bc, world.rods());
    hook.addConstraint(bc);
  };
  using Type = ConstraintDef::Type;
  switch (c.type) {
    case Type::Position:
    case Type::Angle:
    case Type::Curvature: {
      const double s = resolveAbscissa(c.s, ra, source, c.where + ".s");
      if (c.type == Type::Position) {
        add(positionConstraint(ia, s, c.targetPosition.value_or(ra.position(s))));
      } else if (c.type == Type::Angle) {
        add(angleConstraint(ia, s, c.target.value_or(ca.angle(s))));
      } else {
        requireCurvature(ra, source, c.where + ".type");
        add(curvatureConstraint(ia, s, c.target.value_or(ca.curvature(s))));
      }
      return;
    }
    case Type::Loop:
      if (c.continuity == 2) requireCurvature(ra, source, c.where);
      for (BilateralConstraint bc : loopConstraints(ia, ca, c.continuity)) add(bc);
      return;
    case Type::Glue: {
      const double sa = resolveAbscissa(c.s, ra, source, c.where + ".s");
      const std::size_t ib = c.other;
      const Rod& rb = world.rod(ib);
      const double sb = resolveAbscissa(c.otherS, rb, source, c.where + ".other_s");
      if (ib == ia && sa == sb)
        throw InputError(source, c.where + ".other_s",
                         "a self-glue needs two different places of the rod");
      const ConstraintPlace pa{ia, sa}, pb{ib, sb};
      add(jointConstraint(ConstraintQuantity::Position, pa, pb));
      if (c.continuity >= 1) {
        // Default offset: the angle between the two places as drawn (a rigid corner); an
        // explicit offset keeps the nearest winding.
        const double drawn = ca.angle(sa) - rb.curve().angle(sb);
        double offset = drawn;
        if (c.offset) {
          offset = unwrapNear(*c.offset, drawn);
        }
        add(jointConstraint(ConstraintQuantity::Angle, pa, pb, offset));
      }
      if (c.continuity >= 2) {
        requireCurvature(ra, source, c.where);
        requireCurvature(rb, source, c.where);
        add(jointConstraint(ConstraintQuantity::Curvature, pa, pb));
      }
      return;
    }
  }
}

}  // namespace

std::shared_ptr<ConstraintContactHook> installConstraintsAndContact(World& world,
                                                                    const SceneDef& scene,
                                                                    ContactStatsSink* stats) {
  auto hook = std::make_shared<ConstraintContactHook>(scene.contact);
  for (const ConstraintDef& c : scene.constraints) addConstraint(c, world, scene.source, *hook);
  if (scene.ground)
    hook->addObstacle(Obstacle::ground(
        scene.ground->y, scene.ground->friction,
        scene.ground->normal ? Vec2(scene.ground->normal->normalized()) : Vec2(0.0, 1.0)));
  for (const Obstacle& o : scene.obstacles) hook->addObstacle(o);
  // Collision groups by name, numbered in order of appearance (docs/DESIGN.md, 6).
  std::vector<std::string> names;
  std::vector<int> groups;
  for (const RodDef& r : scene.rods) {
    const auto it = std::find(names.begin(), names.end(), r.collisionGroup);
    groups.push_back(static_cast<int>(it - names.begin()));
    if (it == names.end()) names.push_back(r.collisionGroup);
  }
  if (names.size() > 1) hook->setCollisionGroups(std::move(groups));
  if (hook->constraints().empty() && hook->obstacles().empty() && !hook->options().selfContact &&
      !hook->options().rodContact)
    return nullptr;
  hook->validate(world);
  if (stats) hook->setExternalSink(stats);
  world.addHook(hook);
  return hook;
}

}  // namespace sc::physics
