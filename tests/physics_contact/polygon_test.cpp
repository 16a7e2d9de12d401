// Polygon obstacles in contact (docs/DESIGN.md, 6): a strand pushed onto a non-convex polygon
// head never sinks deeper than 1e-3 L, and the part of a strand drawn inside a polygon
// ignores it while the rest drapes on it.
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "fixtures.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::physics;
namespace {

constexpr double kG = 9.81;
// No point deeper than this fraction of the rod's length inside an obstacle (issue 16).
constexpr double kPenetrationTol = 1e-3;
using test::finiteState;

Material strandMaterial() {
  Material m;
  m.bendingStiffness = 2e-4;
  m.massPerLength = 0.01;
  m.internalDamping = 0.02;
  return m;
}

// A head of radius 0.1 m as a non-convex 32-gon: its vertices alternate between 0.1 and
// 0.097 m from the centre (a crown of shallow notches), the first at the top.
Obstacle notchedHead(double friction) {
  std::vector<Vec2> points;
  for (int k = 0; k < 32; ++k) {
    const double a = 0.5 * std::numbers::pi + 2.0 * std::numbers::pi * k / 32.0;
    points.push_back((k % 2 ? 0.097 : 0.1) * Vec2(std::cos(a), std::sin(a)));
  }
  return Obstacle::polygon(points, friction);
}

// Adaptive steps of at most 1 ms.
struct Scene : test::ContactScene {
  explicit Scene(Integrator integrator = Integrator::SemiImplicit)
      : ContactScene(1e-3, integrator, true) {}
};

// As the circle head's test (layers_test.cpp): clamped 2 mm above the top vertex, pushed down
// at its tip, the strand wraps on the notched head; measured at 400 points per frame.
TEST(PolygonContact, StrandPushedOntoAPolygonHeadDoesNotSink) {
  const double L = 0.22, radius = 5e-4;
  for (const Integrator integrator : {Integrator::SemiImplicit, Integrator::Midpoint}) {
    Scene s(integrator);
    const Obstacle head = notchedHead(0.3);
    s.world.addRod(Rod("strand", RodModel::SuperClothoid,
                       test::straightShape(RodModel::SuperClothoid, 4, L, 0.0, Vec2(0.0, 0.102)),
                       strandMaterial(), LeftEnd{}));
    s.world.addPointForce({0, L, Vec2(0.0, -0.05), 0.0, 0.0, 1e300});
    s.hook->addObstacle(head);
    s.hook->options().radius = radius;
    s.install();
    double worst = 1e300;
    for (int k = 1; k <= 100; ++k) {
      s.world.advanceTo(k * 0.01);
      worst = std::min(worst, test::minimumGap(s.world.rod(0), head) - radius);
    }
    EXPECT_TRUE(finiteState(s.world));
    EXPECT_GE(worst, -kPenetrationTol * L);
    EXPECT_GT(s.hook->stats().maxContacts, 2);
    // Wrapped on the head: the tip well below the root, and outside the head.
    const Vec2 tip = s.world.rod(0).position(L);
    EXPECT_LT(tip.y(), 0.05);
    EXPECT_GT(obstacleGap(head, tip, nullptr), 0.0);
    std::printf("strand on polygon head: deepest %.2e L, unconverged %lld of %lld\n", -worst / L,
                s.hook->stats().unconverged, s.hook->stats().contactSolves);
  }
}

// A strand drawn level from 5 mm inside the polygon head's top: the part inside (it leaves
// the head at 14% of L) ignores it and the clamp holds it there; the ignored run ends a
// candidate past the last one within the margin (~25% of L); beyond it the strand sags onto
// the head and drapes on it without sinking.
TEST(PolygonContact, PartDrawnInsideAPolygonIgnoresIt) {
  const double L = 0.22, radius = 5e-4;
  Scene s;
  const Obstacle head = notchedHead(0.3);
  s.world.addRod(Rod("strand", RodModel::SuperClothoid,
                     test::straightShape(RodModel::SuperClothoid, 4, L, 0.0, Vec2(0.0, 0.095)),
                     strandMaterial(), LeftEnd{}));
  s.hook->addObstacle(head);
  s.hook->options().radius = radius;
  s.install();
  double worstOutside = 1e300;
  for (int k = 1; k <= 100; ++k) {
    s.world.advanceTo(k * 0.01);
    const Rod& r = s.world.rod(0);
    for (int j = 0; j <= 200; ++j) {
      const double sj = L * (0.3 + 0.7 * j / 200.0);  // beyond the ignored run
      worstOutside = std::min(worstOutside, obstacleGap(head, r.position(sj), nullptr) - radius);
    }
  }
  EXPECT_TRUE(finiteState(s.world));
  EXPECT_GE(worstOutside, -kPenetrationTol * L);
  EXPECT_GT(s.hook->stats().maxContacts, 0);  // it does drape on the head
  EXPECT_LT(obstacleGap(head, s.world.rod(0).position(0.0), nullptr), -2e-3);
}

// Bad polygons are refused by the hook with the obstacle's index.
TEST(PolygonContact, BadPolygonsAreRefused) {
  World world{Vec2(0.0, -kG)};
  world.addRod(Rod("r", RodModel::SuperClothoid,
                   test::straightShape(RodModel::SuperClothoid, 2, 0.1), strandMaterial(),
                   LeftEnd{}));
  ConstraintContactHook hook;
  hook.addObstacle(Obstacle::polygon({{0, 0}, {1, 1}, {2, 2}}, 0.0));
  try {
    hook.validate(world);
    ADD_FAILURE() << "a polygon on a line was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("obstacle 0: the polygon has no area"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace sc
