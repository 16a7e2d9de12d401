// Time stepping: landing on output times, adaptive retries, clear errors, driven ends.
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <gtest/gtest.h>

#include "superclothoid/physics/world.h"
#include "test_rods.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::physics;
namespace {

Rod softCantilever(std::size_t N = 4) {
  return Rod("soft", RodModel::SuperClothoid, test::straightShape(RodModel::SuperClothoid, N, 1.0),
             Material{0.01, 0.1, 0.0, 0.0, 0.0});
}

TEST(Stepper, LandsExactlyOnRequestedTimes) {
  World world;
  world.addRod(softCantilever());
  world.options().maxStep = 0.007;  // does not divide 1/30
  for (int k = 1; k <= 5; ++k) {
    const double t = k / 30.0;
    world.advanceTo(t);
    EXPECT_EQ(world.time(), t);
  }
  EXPECT_GT(world.stats().steps, 0);
}

TEST(Stepper, HalvesTheStepOnALargeVelocityChangeAndStillAgrees) {
  // A sudden strong push with a coarse nominal step: the driver must retry with smaller
  // steps, and the result must agree with a run at a small fixed step.
  auto run = [](bool adaptive, double dt) {
    World world(Vec2(0, 0));
    world.addRod(softCantilever());
    world.addPointForce({0, 1.0, Vec2(0, 0.5), 0.0, 0.0, 1e300});
    world.options().adaptive = adaptive;
    world.options().maxStep = dt;
    world.advanceTo(0.2);
    return std::pair{world.rod(0).position(1.0), world.stats()};
  };
  const auto [adaptiveTip, stats] = run(true, 0.1);
  const auto [fineTip, fineStats] = run(false, 2.5e-4);
  EXPECT_GT(stats.retries, 0);
  EXPECT_LT(stats.minStep, 0.1);
  // First-order scheme: the adaptive steps (down to ~1e-2) are within a few 1e-2 m.
  constexpr double kAgreeTol = 0.05;
  EXPECT_LT((adaptiveTip - fineTip).norm(), kAgreeTol)
      << adaptiveTip.transpose() << " vs " << fineTip.transpose();
}

TEST(Stepper, ARunThatCannotContinueNamesTimeAndRod) {
  World world;
  world.addRod(softCantilever());
  world.addPointForce({0, 0.5, Vec2(std::nan(""), 0.0), 0.0, 0.05, 1e300});
  world.options().maxStep = 0.01;
  try {
    world.advanceTo(0.2);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("rod 'soft'"), std::string::npos) << what;
    EXPECT_NE(what.find("t = 0.05"), std::string::npos) << what;
  }
  // The state stays the last good one: finite.
  EXPECT_TRUE(world.rod(0).coordinates().allFinite());
}

TEST(Stepper, DrivenPivotFeedsInertiaIntoTheRod) {
  // A rigid rod on a pivot driven x_p = A sin(w t), free angle, no gravity: the Lagrangian
  // gives theta'' = -(3 / (2 L)) n . x_p''; hanging vertically (n = (-1, 0)) and linearized,
  // theta(t) = pi/2 + (3 / (2L)) A sin(w t) when started with the matching angular velocity.
  const double L = 1.0, A = 1e-3, w = 2.0 * std::numbers::pi;
  LeftEnd end;
  end.x.mode = EndMode::Driven;
  end.x.motion = Motion::sine(0.0, A, 1.0);
  end.angle.mode = EndMode::Free;
  Rod rod("driven", RodModel::RigidChain,
          test::straightShape(RodModel::RigidChain, 1, L, 0.5 * std::numbers::pi),
          Material{1.0, 0.1, 0, 0, 0}, end);
  Eigen::VectorXd v = rod.velocities();
  EXPECT_NEAR(v[rod.xIndex()], A * w, 1e-15);  // driven velocity at t = 0
  v[rod.angleIndex()] = 1.5 / L * A * w;
  rod.setState(rod.coordinates(), v);
  World world(Vec2(0, 0));
  world.addRod(rod);
  world.options().adaptive = false;
  world.options().maxStep = 1e-4;
  double worst = 0.0;
  for (int k = 1; k <= 20; ++k) {
    world.advanceTo(0.05 * k);
    const double t = world.time();
    const double expected = 0.5 * std::numbers::pi + 1.5 / L * A * std::sin(w * t);
    worst = std::max(worst, std::abs(world.rod(0).coordinates()[0] - expected));
    EXPECT_NEAR(world.rod(0).coordinates()[1], A * std::sin(w * t), 1e-15);  // x0 follows exactly
  }
  // 1% of the 1.5e-3 rad response: O(h) = 1e-4 phase error and O(A^2) nonlinearity.
  constexpr double kResponseTol = 1.5e-5;
  EXPECT_LT(worst, kResponseTol);
}

TEST(Stepper, ClampedRigidChainBendsAtItsRootSpring) {
  // Without the root spring a clamped chain could not bend at the clamp; with it the first
  // segment turns under gravity and the angle coordinate is an unknown of the stepper.
  Rod chain("chain", RodModel::RigidChain, test::straightShape(RodModel::RigidChain, 3, 1.0),
            Material{0.05, 0.1, 0.05, 0, 0});
  EXPECT_TRUE(chain.hasRootSpring());
  EXPECT_DOUBLE_EQ(chain.rootStiffness(), 0.05 / (0.5 / 3.0));
  EXPECT_FALSE(chain.isPrescribed(chain.angleIndex()));
  World world;
  world.addRod(chain);
  world.options().maxStep = 1e-3;
  world.advanceTo(0.5);
  EXPECT_LT(world.rod(0).coordinates()[chain.angleIndex()], -1e-3);
  EXPECT_DOUBLE_EQ(world.rod(0).coordinates()[chain.xIndex()], 0.0);
}

TEST(Stepper, MotionProfiles) {
  const Motion key = Motion::fromKeyframes({{0.0, 0.0}, {1.0, 2.0}, {2.0, 2.0}});
  EXPECT_DOUBLE_EQ(key.value(0.5), 1.0);
  EXPECT_DOUBLE_EQ(key.velocity(0.5), 2.0);
  EXPECT_DOUBLE_EQ(key.value(3.0), 2.0);
  const Motion smooth = Motion::fromKeyframes({{0.0, 0.0}, {1.0, 2.0}}, true);
  EXPECT_DOUBLE_EQ(smooth.value(0.5), 1.0);
  EXPECT_DOUBLE_EQ(smooth.velocity(0.0), 0.0);
  EXPECT_DOUBLE_EQ(smooth.velocity(0.5), 3.0);
  const double h = 1e-6;
  EXPECT_NEAR(smooth.acceleration(0.3),
              (smooth.velocity(0.3 + h) - smooth.velocity(0.3 - h)) / (2 * h), 1e-6);
  const Motion s = Motion::sine(1.0, 0.5, 2.0, 0.3);
  EXPECT_NEAR(s.velocity(0.1), (s.value(0.1 + h) - s.value(0.1 - h)) / (2 * h), 1e-6);
  EXPECT_NEAR(s.acceleration(0.1), (s.velocity(0.1 + h) - s.velocity(0.1 - h)) / (2 * h), 1e-5);
}

}  // namespace
}  // namespace sc
