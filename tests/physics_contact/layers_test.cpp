// Who touches whom and bounded contact (docs/DESIGN.md, 6): the broad phase against brute
// force, strands crossing as drawn never touching and finishing with finite motion, collision
// groups, a strand pushed onto a head never sinking deeper than 1e-3 L, parts drawn inside an
// obstacle ignoring it, Newton's impact law against e^2 h, and the failure message of a solve
// that cannot converge.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "fixtures.h"
#include "superclothoid/physics/broad_phase.h"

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

// Fixed steps of h (1 ms by default) unless a test turns the adaptive driver on.
struct Scene : test::ContactScene {
  explicit Scene(double h = 1e-3, Integrator integrator = Integrator::SemiImplicit)
      : ContactScene(h, integrator, false) {}
};

// The broad phase finds exactly the overlapping pairs a check of every pair finds: random
// boxes of mixed sizes (many overlaps), degenerate boxes (points, touching edges, equal x).
TEST(BroadPhase, FindsExactlyTheBruteForcePairs) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(0.0, 1.0), size(0.0, 0.15);
  for (const std::size_t n : {0, 1, 2, 10, 100, 1000}) {
    std::vector<BoundingBox> boxes;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 lo(pos(rng), pos(rng));
      boxes.push_back({lo, lo + Vec2(size(rng), size(rng))});
    }
    const auto fast = overlappingPairs(boxes);
    EXPECT_EQ(fast, overlappingPairsBruteForce(boxes)) << n << " boxes";
    if (n == 1000) {
      EXPECT_GT(fast.size(), 1000u);  // the case is not trivial
    }
  }
  // Touching edges and corners count; equal lower x; point boxes.
  const std::vector<BoundingBox> edge = {{Vec2(0, 0), Vec2(1, 1)}, {Vec2(1, 0), Vec2(2, 1)},
                                         {Vec2(2, 1), Vec2(3, 2)}, {Vec2(0, 2), Vec2(0, 2)},
                                         {Vec2(0, 0), Vec2(0, 0)}, {Vec2(0, 1.5), Vec2(0.5, 3)},
                                         {Vec2(5, 5), Vec2(6, 6)}};
  EXPECT_EQ(overlappingPairs(edge), overlappingPairsBruteForce(edge));
  EXPECT_EQ(overlappingPairsBruteForce(edge).size(), 4u);  // 0-1, 0-4, 1-2, 3-5
}

// Two strands drawn crossing in an X (hair as drawn), one clamped at each end, with rod-rod
// contact on: they never generate a contact with each other, and they swing under gravity
// to the end with finite motion.
TEST(DrawnLayers, CrossingStrandsNeverTouchAndFinish) {
  for (const Integrator integrator : {Integrator::SemiImplicit, Integrator::Midpoint}) {
    Scene s(1e-3, integrator);
    s.world.options().adaptive = true;
    s.world.addRod(Rod("a", RodModel::SuperClothoid,
                       test::straightShape(RodModel::SuperClothoid, 4, 0.22, -0.6, Vec2(0.0, 0.1)),
                       strandMaterial(), LeftEnd{}));
    s.world.addRod(Rod("b", RodModel::SuperClothoid,
                       test::straightShape(RodModel::SuperClothoid, 4, 0.22, -2.5, Vec2(0.18, 0.1)),
                       strandMaterial(), LeftEnd{}));
    s.hook->options().rodContact = true;
    s.hook->options().radius = 5e-4;
    s.hook->options().rodFriction = 0.3;
    s.install();
    s.world.advanceTo(1.0);
    EXPECT_TRUE(finiteState(s.world));
    ASSERT_EQ(s.hook->drawnOverlaps().size(), 1u);
    EXPECT_FALSE(s.hook->mayTouch(0, 1));
    EXPECT_EQ(s.hook->stats().maxContacts, 0);  // no obstacle: every contact would be a-b
    // They moved (gravity bent them), so the test is not vacuous.
    EXPECT_LT(s.world.rod(0).position(0.22).y(), 0.1 - 0.22 * std::sin(0.6) - 0.01);
  }
}

// A strand dropped onto a parallel one below it rests on it when both are in the same
// collision group, and falls through it when they are in different groups.
TEST(DrawnLayers, GroupsDecideWhoTouches) {
  for (const bool sameGroup : {true, false}) {
    Scene s;
    Material stiff = strandMaterial();
    stiff.bendingStiffness = 1.0;
    s.world.addRod(Rod("beam", RodModel::SuperClothoid,
                       test::straightShape(RodModel::SuperClothoid, 3, 0.5, 0.0, Vec2(0.0, 0.0)),
                       stiff, LeftEnd{}));
    s.world.addRod(Rod("stick", RodModel::SuperClothoid,
                       test::straightShape(RodModel::SuperClothoid, 2, 0.1, 0.0, Vec2(0.2, 0.03)),
                       strandMaterial(), test::freeEnd()));
    s.hook->options().rodContact = true;
    s.hook->options().radius = 1e-3;
    s.hook->options().rodFriction = 0.5;
    s.hook->setCollisionGroups(sameGroup ? std::vector<int>{0, 0} : std::vector<int>{0, 1});
    s.install();
    s.world.advanceTo(0.3);
    const double y = s.world.rod(1).position(0.05).y();
    if (sameGroup) {
      // Resting 2 radius above the (nearly rigid) beam, within 1e-3 L of the stick.
      EXPECT_NEAR(y - s.world.rod(0).position(0.25).y(), 2e-3, kPenetrationTol * 0.1);
      EXPECT_GT(s.hook->stats().maxContacts, 0);
    } else {
      EXPECT_LT(y, -0.2);  // free fall: 0.03 - g t^2 / 2 = -0.41 m
      EXPECT_EQ(s.hook->stats().maxContacts, 0);
    }
  }
}

// A strand clamped above a head (circle r = 0.1 m) pushed onto it by a force at its tip
// wraps on it: no point sinks deeper than 1e-3 L below the surface (minus the radius).
TEST(DrawnLayers, StrandPushedOntoHeadDoesNotSink) {
  const double L = 0.22, radius = 5e-4;
  for (const Integrator integrator : {Integrator::SemiImplicit, Integrator::Midpoint}) {
    Scene s(1e-3, integrator);
    s.world.options().adaptive = true;
    const Obstacle head = Obstacle::circle(Vec2(0.0, 0.0), 0.1, 0.3);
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
    // It was pushed onto the head and wraps on it (the tip far below the root).
    EXPECT_GT(s.hook->stats().maxContacts, 2);
    EXPECT_LT(s.world.rod(0).position(L).y(), 0.05);
    std::printf("strand on head: deepest %.2e L, unconverged %lld of %lld\n", -worst / L,
                s.hook->stats().unconverged, s.hook->stats().contactSolves);
  }
}

// A strand drawn with its root inside the head: the part inside ignores the head (it is not
// pushed out, the clamp holds), the rest drapes on it without sinking.
TEST(DrawnLayers, PartDrawnInsideAnObstacleIgnoresIt) {
  const double L = 0.22, radius = 5e-4;
  Scene s;
  const Obstacle head = Obstacle::circle(Vec2(0.0, 0.0), 0.1, 0.3);
  // From 5 mm inside the top of the head, out to the right and over.
  s.world.addRod(Rod("strand", RodModel::SuperClothoid,
                     test::straightShape(RodModel::SuperClothoid, 4, L, 0.3, Vec2(0.0, 0.095)),
                     strandMaterial(), LeftEnd{}));
  s.hook->addObstacle(head);
  s.hook->options().radius = radius;
  s.install();
  double worstOutside = 1e300;
  for (int k = 1; k <= 50; ++k) {
    s.world.advanceTo(k * 0.01);
    const Rod& r = s.world.rod(0);
    for (int j = 0; j <= 200; ++j) {
      const double sj = L * (0.2 + 0.8 * j / 200.0);  // beyond the part drawn inside
      worstOutside = std::min(worstOutside, obstacleGap(head, r.position(sj), nullptr) - radius);
    }
  }
  EXPECT_TRUE(finiteState(s.world));
  EXPECT_GE(worstOutside, -kPenetrationTol * L);
  // The clamped root stays where it was drawn, inside.
  EXPECT_LT(obstacleGap(head, s.world.rod(0).position(0.0), nullptr), -4e-3);
}

// Newton's impact law: a flat, stiff rod dropped from h rebounds to e^2 h (2%): the contact
// stops it within one step's travel (h v = 0.6 mm of 0.5 m) and semi-implicit Euler's fall
// is within g h t / 2 (1e-4 relative) of the closed form.
TEST(Restitution, DroppedRodReboundsToESquaredH) {
  const double drop = 0.5;
  for (const double e : {0.0, 0.5, 0.8}) {
    Scene s(2e-4);
    Material m = strandMaterial();
    m.bendingStiffness = 10.0;
    m.internalDamping = 0.0;
    s.world.addRod(Rod("bar", RodModel::SuperClothoid,
                       test::straightShape(RodModel::SuperClothoid, 2, 0.1, 0.0, Vec2(0.0, drop)),
                       m, test::freeEnd()));
    s.hook->addObstacle(Obstacle::ground(0.0, 0.0));
    s.hook->options().restitution = e;
    s.install();
    // Fall (t = sqrt(2 h / g) = 0.32 s), then the highest point until t = 0.32 + 2 e v / g.
    const double tFall = std::sqrt(2.0 * drop / kG);
    double top = 0.0;
    const double tEnd = tFall + 2.0 * e * std::sqrt(2.0 * kG * drop) / kG * 0.9 + 0.05;
    bool bounced = false;
    while (s.world.time() < tEnd) {
      s.world.advanceTo(s.world.time() + 2e-4);
      const double y = s.world.rod(0).position(0.05).y();
      if (s.world.time() > tFall + 0.01) bounced = true;
      if (bounced) top = std::max(top, y);
    }
    if (e == 0.0) {
      EXPECT_LT(top, 1e-3 * drop);  // inelastic: it stays down
    } else {
      EXPECT_NEAR(top / (e * e * drop), 1.0, 0.02) << "e = " << e;
    }
    std::printf("restitution %.1f: rebound %.5f m, e^2 h = %.5f m\n", e, top, e * e * drop);
  }
}

// Many contacts in one island (a long rod lying on the ground, 16 elements, ~70 redundant
// contacts) keep exact Coulomb friction: the rod launched along the ground at v0 = 2 m/s with
// mu = 0.3 stops after v0^2 / (2 mu g) (2%), every solve converged.
TEST(BoundedContact, ManyContactsKeepCoulombFriction) {
  const double v0 = 2.0, mu = 0.3;
  Scene s;
  Material m = strandMaterial();
  m.bendingStiffness = 0.05;
  Rod rod("rod", RodModel::SuperClothoid,
          test::straightShape(RodModel::SuperClothoid, 16, 1.0, 0.0, Vec2(0, 0)), m,
          test::freeEnd());
  test::setRigidVelocity(rod, Vec2(v0, 0.0), 0.0, Vec2(0, 0));
  s.world.addRod(std::move(rod));
  s.hook->addObstacle(Obstacle::ground(0.0, mu));
  s.install();
  s.world.advanceTo(1.0);
  const double expected = v0 * v0 / (2.0 * mu * kG);
  EXPECT_GT(s.hook->stats().maxContacts, 48);
  EXPECT_NEAR(s.world.rod(0).position(0.0).x() / expected, 1.0, 0.02);
  EXPECT_LT(test::pointVelocity(s.world.rod(0), 0.5).norm(), 1e-3);
  EXPECT_EQ(s.hook->stats().unconverged, 0);
  std::printf("many contacts: %d contacts, stopped at %.4f m (closed form %.4f)\n",
              s.hook->stats().maxContacts, s.world.rod(0).position(0.0).x(), expected);
}

// With a residual bound set, a contact solve that cannot converge within its caps fails the
// step with a reason naming the rods and what did not converge.
TEST(BoundedContact, UnconvergedSolveFailsWithAClearReason) {
  Scene s;
  s.world.addRod(Rod("bar", RodModel::SuperClothoid,
                     test::straightShape(RodModel::SuperClothoid, 2, 0.1, 0.0, Vec2(0.0, 0.0005)),
                     strandMaterial(), test::freeEnd()));
  Rod& bar = s.world.rod(0);
  test::setRigidVelocity(bar, Vec2(0.3, -1.0), 0.0, Vec2(0, 0));
  s.hook->addObstacle(Obstacle::ground(0.0, 0.5));
  s.hook->options().solver.maxNewtonIterations = 0;
  s.hook->options().solver.maxGaussSeidelSweeps = 0;
  s.hook->options().solver.maxGaussSeidelWork = 1.0;  // the floor of 20 sweeps
  s.hook->options().maxAcceptedResidual = 1e-30;
  s.install();
  std::string why;
  EXPECT_FALSE(s.world.tryStep(1e-3, &why));
  EXPECT_NE(why.find("rod 'bar'"), std::string::npos) << why;
  EXPECT_NE(why.find("did not converge"), std::string::npos) << why;
  EXPECT_EQ(s.hook->stats().rejected, 1);
  EXPECT_TRUE(finiteState(s.world));
}

}  // namespace
}  // namespace sc
