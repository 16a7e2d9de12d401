#pragma once
// Shared rods and worlds for the constraint and contact tests (the straight rod and the free
// end are test_rods.h's).
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "superclothoid/physics/contact.h"
#include "superclothoid/physics/rod.h"
#include "superclothoid/physics/world.h"
#include "test_rods.h"

namespace sc::test {
using namespace sc::geometry;
using namespace sc::physics;

// A circle of radius R as a closed super-clothoid of N elements, starting at its lowest point
// relative to `up` (unit), going counter-clockwise: the falling ball of the paper (N = 4).
inline AngleBasisCurve ring(std::size_t N, double R, Vec2 bottom, Vec2 up = Vec2(0.0, 1.0)) {
  const double L = 2.0 * std::numbers::pi * R;
  const double theta0 = std::atan2(up.y(), up.x()) - 0.5 * std::numbers::pi;
  return AngleBasisCurve(CurveModel::Clothoid, bottom, theta0,
                         std::vector<double>(N, L / static_cast<double>(N)),
                         std::vector<double>(N + 1, 1.0 / R));
}

// Set a rigid velocity (translation `v`, angular velocity `omega` about `center`).
inline void setRigidVelocity(Rod& rod, const Vec2& v, double omega, const Vec2& center) {
  Eigen::VectorXd vel = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(rod.size()));
  const Vec2 r0 = rod.position(0.0);
  const Vec2 v0 = v + omega * perp(r0 - center);
  vel[static_cast<Eigen::Index>(rod.angleIndex())] = omega;
  vel[static_cast<Eigen::Index>(rod.xIndex())] = v0.x();
  vel[static_cast<Eigen::Index>(rod.yIndex())] = v0.y();
  rod.setState(rod.coordinates(), vel);
}

// Velocity of the material point s: J(s) v.
inline Vec2 pointVelocity(const Rod& rod, double s) {
  return rod.positionJacobian(s) * rod.velocities();
}

// Lowest signed distance of the rod to an obstacle over `count` uniform samples.
inline double minimumGap(const Rod& rod, const Obstacle& o, std::size_t count = 400) {
  double g = 1e300;
  for (const Vec2& p : rod.sample(count)) g = std::min(g, obstacleGap(o, p, nullptr));
  return g;
}

// A world under gravity with the constraint-and-contact hook (docs/DESIGN.md, 6), stepped at
// most at `maxStep`; `install()` after the rods, obstacles and contact options are set.
struct ContactScene {
  World world{Vec2(0.0, -9.81)};
  std::shared_ptr<ConstraintContactHook> hook = std::make_shared<ConstraintContactHook>();
  ContactScene(double maxStep, Integrator integrator, bool adaptive) {
    world.options().adaptive = adaptive;
    world.options().maxStep = maxStep;
    world.options().integrator = integrator;
  }
  void install() {
    hook->validate(world);
    world.addHook(hook);
  }
};

// Every rod's coordinates and velocities finite.
inline bool finiteState(const World& w) {
  for (const Rod& r : w.rods())
    if (!r.coordinates().allFinite() || !r.velocities().allFinite()) return false;
  return true;
}

}  // namespace sc::test
