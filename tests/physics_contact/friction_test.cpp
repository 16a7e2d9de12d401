// Ground contact with exact Coulomb friction against closed forms (docs/DESIGN.md, How claims
// are checked): sliding stop distance, incline stick / slide, penetration of dropped bodies,
// and the ball rolling (large mu) or sliding (mu = 0) down an incline.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "fixtures.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::physics;
namespace {

constexpr double kG = 9.81;
// Closed-form distances and accelerations within 2%.
constexpr double kClosedFormTol = 0.02;

// Every test runs with both integrators (the implicit midpoint redoes a step in contact with
// the semi-implicit scheme: docs/DESIGN.md, Time stepping); the fixture sets this one.
Integrator gIntegrator = Integrator::SemiImplicit;

class Friction : public ::testing::TestWithParam<Integrator> {
 protected:
  void SetUp() override { gIntegrator = GetParam(); }
};

struct ContactWorld {
  World world{Vec2(0.0, -kG)};
  std::shared_ptr<ConstraintContactHook> hook = std::make_shared<ConstraintContactHook>();
  explicit ContactWorld(double h = 1e-3) {
    world.options().adaptive = false;  // contact impulses are velocity jumps by design
    world.options().maxStep = h;
    world.options().integrator = gIntegrator;
  }
  void install() {
    hook->validate(world);
    world.addHook(hook);
  }
};

Material rodMaterial() {
  Material m;
  m.bendingStiffness = 0.05;
  m.massPerLength = 0.1;
  m.internalDamping = 0.01;
  return m;
}

// A straight rod lying on the ground, launched along it at v0 = 2 m/s with mu = 0.3, stops
// after v0^2 / (2 mu g).
TEST_P(Friction, SlidingRodStopsAtClosedFormDistance) {
  const double v0 = 2.0, mu = 0.3, L = 1.0;
  ContactWorld s;
  Rod rod("rod", RodModel::SuperClothoid,
          test::straightShape(RodModel::SuperClothoid, 2, L, 0.0, Vec2(0, 0)), rodMaterial(),
          test::freeEnd());
  test::setRigidVelocity(rod, Vec2(v0, 0.0), 0.0, Vec2(0, 0));
  s.world.addRod(std::move(rod));
  s.hook->addObstacle(Obstacle::ground(0.0, mu));
  s.install();
  const double expected = v0 * v0 / (2.0 * mu * kG);
  const double x0 = s.world.rod(0).position(0.0).x();
  // Run past the stopping time v0 / (mu g) = 0.68 s; then it must stay put.
  s.world.advanceTo(1.0);
  const double d = s.world.rod(0).position(0.0).x() - x0;
  EXPECT_NEAR(d, expected, kClosedFormTol * expected);
  EXPECT_NEAR(test::pointVelocity(s.world.rod(0), 0.5 * L).norm(), 0.0, 1e-6);
  EXPECT_EQ(s.hook->stats().unconverged, 0);
  std::printf("sliding: stop distance %.5f m, closed form %.5f m (%.2f%%), max contacts %d\n", d,
              expected, 100.0 * (d - expected) / expected, s.hook->stats().maxContacts);
}

struct InclineRun {
  double displacement;  // m along the incline (down is positive)
  double acceleration;  // m/s^2 along the incline
  double maxResidual;
  long long unconverged;
};

InclineRun slideOnIncline(double alphaDeg, double mu, double duration) {
  const double alpha = alphaDeg * std::numbers::pi / 180.0, L = 0.5;
  const Vec2 down(-std::cos(alpha), -std::sin(alpha));  // the incline descends to the left
  const Vec2 normal(-std::sin(alpha), std::cos(alpha));
  ContactWorld s;
  s.world.addRod(Rod("rod", RodModel::SuperClothoid,
                     test::straightShape(RodModel::SuperClothoid, 2, L, alpha, Vec2(0, 0)),
                     rodMaterial(), test::freeEnd()));
  s.hook->addObstacle(Obstacle::ground(0.0, mu, normal));
  s.install();
  const Vec2 start = s.world.rod(0).position(0.0);
  s.world.advanceTo(duration);
  InclineRun run;
  run.displacement = (s.world.rod(0).position(0.0) - start).dot(down);
  run.acceleration = test::pointVelocity(s.world.rod(0), 0.5 * L).dot(down) / duration;
  run.maxResidual = s.hook->stats().maxResidual;
  run.unconverged = s.hook->stats().unconverged;
  return run;
}

TEST_P(Friction, RodSticksOnInclineBelowFrictionAngle) {
  // tan 20 deg = 0.364 < mu = 0.5: static friction holds; it moves <= 1e-4 L in 2 s.
  const double L = 0.5;
  const InclineRun run = slideOnIncline(20.0, 0.5, 2.0);
  EXPECT_LE(std::abs(run.displacement), 1e-4 * L);
  EXPECT_EQ(run.unconverged, 0);
  std::printf("incline stick: moved %.2e m over 2 s\n", run.displacement);
}

TEST_P(Friction, RodSlidesOnInclineWithCoulombAcceleration) {
  // tan 30 deg = 0.577 > mu = 0.3: slides with a = g (sin a - mu cos a).
  const double alpha = 30.0 * std::numbers::pi / 180.0, mu = 0.3;
  const double expected = kG * (std::sin(alpha) - mu * std::cos(alpha));
  const InclineRun run = slideOnIncline(30.0, mu, 0.5);
  EXPECT_NEAR(run.acceleration, expected, kClosedFormTol * expected);
  EXPECT_EQ(run.unconverged, 0);
  std::printf("incline slide: a = %.5f, closed form %.5f (%.3f%%)\n", run.acceleration, expected,
              100.0 * (run.acceleration - expected) / expected);
}

// No penetration deeper than 1e-3 L anywhere along a dropped rod or ball.
TEST_P(Friction, DroppedRodAndBallDoNotPenetrate) {
  const double kPenetrationTol = 1e-3;  // x L
  {
    ContactWorld s;
    const double L = 0.6;
    s.world.addRod(Rod("rod", RodModel::SuperClothoid,
                       test::straightShape(RodModel::SuperClothoid, 4, L, 0.35, Vec2(0.0, 0.15)),
                       rodMaterial(), test::freeEnd()));
    const Obstacle ground = Obstacle::ground(0.0, 0.4);
    s.hook->addObstacle(ground);
    s.install();
    double worst = 0.0;
    for (int k = 1; k <= 600; ++k) {
      s.world.advanceTo(k * 1e-3 * 2);
      worst = std::min(worst, test::minimumGap(s.world.rod(0), ground));
    }
    EXPECT_GE(worst, -kPenetrationTol * L);
    std::printf("dropped rod: deepest penetration %.2e L\n", -worst / L);
  }
  {
    ContactWorld s;
    const double R = 0.1;
    Rod ball("ball", RodModel::SuperClothoid, test::ring(4, R, Vec2(0.0, 0.2)), rodMaterial(),
             test::freeEnd());
    const double L = ball.length();
    test::setRigidVelocity(ball, Vec2(0.5, 0.0), -3.0, Vec2(0.0, 0.2 + R));
    s.world.addRod(std::move(ball));
    for (const BilateralConstraint& c : loopConstraints(0, s.world.rod(0).curve(), 2))
      s.hook->addConstraint(c);
    const Obstacle ground = Obstacle::ground(0.0, 0.4);
    s.hook->addObstacle(ground);
    s.install();
    double worst = 0.0;
    for (int k = 1; k <= 600; ++k) {
      s.world.advanceTo(k * 2e-3);
      worst = std::min(worst, test::minimumGap(s.world.rod(0), ground));
    }
    EXPECT_GE(worst, -kPenetrationTol * L);
    EXPECT_EQ(s.hook->stats().unconverged, 0);
    std::printf("dropped ball: deepest penetration %.2e L, max contacts %d\n", -worst / L,
                s.hook->stats().maxContacts);
  }
}

struct BallRun {
  double travel;        // m, centre of mass along the incline (down positive)
  double rolled;        // m, R * rotation (positive when turning as rolling down would)
  double acceleration;  // m/s^2 of the centre of mass along the incline
  double slip;          // m/s, tangential velocity of the lowest point at the end
  double speed;         // m/s, centre of mass speed at the end
};

BallRun ballOnIncline(double mu, double duration) {
  const double alpha = 20.0 * std::numbers::pi / 180.0, R = 0.1;
  const Vec2 normal(-std::sin(alpha), std::cos(alpha));
  const Vec2 down(-std::cos(alpha), -std::sin(alpha));
  ContactWorld s;
  Material mat = rodMaterial();
  mat.bendingStiffness = 0.5;  // a stiff ball: the closed forms are for a rigid ring
  mat.internalDamping = 0.02;
  s.world.addRod(Rod("ball", RodModel::SuperClothoid, test::ring(4, R, Vec2(0, 0), normal), mat,
                     test::freeEnd()));
  for (const BilateralConstraint& c : loopConstraints(0, s.world.rod(0).curve(), 2))
    s.hook->addConstraint(c);
  const Obstacle incline = Obstacle::ground(0.0, mu, normal);
  s.hook->addObstacle(incline);
  s.install();
  const Vec2 c0 = s.world.rod(0).centerOfMass();
  const double a0 = s.world.rod(0).angle(0.0);
  s.world.advanceTo(duration);
  const Rod& ball = s.world.rod(0);
  BallRun run;
  run.travel = (ball.centerOfMass() - c0).dot(down);
  // Rolling down to the left turns the ball counter-clockwise.
  run.rolled = R * (ball.angle(0.0) - a0);
  run.acceleration = 2.0 * run.travel / (duration * duration);
  double best = 1e300, sBest = 0.0;
  for (int k = 0; k <= 2000; ++k) {
    const double sk = ball.length() * k / 2000.0;
    const double g = obstacleGap(incline, ball.position(sk), nullptr);
    if (g < best) best = g, sBest = sk;
  }
  run.slip = std::abs(test::pointVelocity(ball, sBest).dot(down));
  Vec2 vc(0, 0);
  for (int k = 0; k < 64; ++k)
    vc += test::pointVelocity(ball, ball.length() * (k + 0.5) / 64) / 64.0;
  run.speed = vc.norm();
  return run;
}

TEST_P(Friction, BallRollsWithLargeFriction) {
  // A thin ring rolling without slipping: a = g sin(alpha) / 2 (I = m R^2), travel = R turn.
  const double alpha = 20.0 * std::numbers::pi / 180.0;
  const BallRun run = ballOnIncline(1.0, 0.6);
  const double expected = 0.5 * kG * std::sin(alpha);
  EXPECT_NEAR(run.acceleration, expected, kClosedFormTol * expected);
  EXPECT_NEAR(run.rolled, run.travel, kClosedFormTol * run.travel);
  // Contact point velocity ~ 0: the lowest sample (spacing L/2000) moves at most at
  // omega * spacing relative to the true contact point, ~1% of the centre speed.
  EXPECT_LE(run.slip, 0.02 * run.speed);
  std::printf(
      "ball mu=1: a = %.4f (closed form %.4f), travel %.4f m, R*turn %.4f m, slip %.2e of %.3f "
      "m/s\n",
      run.acceleration, expected, run.travel, run.rolled, run.slip, run.speed);
}

TEST_P(Friction, BallSlidesWithoutTurningWithoutFriction) {
  const double alpha = 20.0 * std::numbers::pi / 180.0;
  const BallRun run = ballOnIncline(0.0, 0.6);
  const double expected = kG * std::sin(alpha);
  EXPECT_NEAR(run.acceleration, expected, kClosedFormTol * expected);
  // Without friction no torque acts about the centre: the ring does not turn.
  EXPECT_LE(std::abs(run.rolled), 1e-3 * run.travel);
  std::printf("ball mu=0: a = %.4f (closed form %.4f), travel %.4f m, R*turn %.2e m\n",
              run.acceleration, expected, run.travel, run.rolled);
}

// Rod-rod contact: a short rod dropped across a stiff cantilever comes to rest on it (their
// distance stays >= 2 radius up to 1e-3 L) and friction holds it there.
TEST_P(Friction, RodRestsOnAnotherRod) {
  const double radius = 0.005, L = 0.3;
  ContactWorld s;
  Material stiff = rodMaterial();
  stiff.bendingStiffness = 50.0;
  s.world.addRod(Rod("beam", RodModel::SuperClothoid,
                     test::straightShape(RodModel::SuperClothoid, 3, 1.0, 0.0, Vec2(0.0, 0.5)),
                     stiff, LeftEnd{}));
  s.world.addRod(Rod(
      "stick", RodModel::SuperClothoid,
      test::straightShape(RodModel::SuperClothoid, 2, L, 0.0, Vec2(0.4, 0.5 + 2 * radius + 0.05)),
      rodMaterial(), test::freeEnd()));
  s.hook->options().rodContact = true;
  s.hook->options().radius = radius;
  s.hook->options().rodFriction = 0.8;
  s.install();
  double closest = 1e300;
  for (int k = 1; k <= 500; ++k) {
    s.world.advanceTo(k * 2e-3);
    for (const Vec2& p : s.world.rod(1).sample(60))
      for (const Vec2& q : s.world.rod(0).sample(400)) closest = std::min(closest, (p - q).norm());
  }
  // Both rods' sample sets resolve the beam to 1e-6 m (400 points on 1 m, straight).
  EXPECT_GE(closest, 2 * radius - 1e-3 * L);
  // It landed and stays: resting 2 radius above the (slightly sagging) beam.
  const double height = s.world.rod(1).position(0.5 * L).y() - s.world.rod(0).position(0.55).y();
  EXPECT_NEAR(height, 2 * radius, 1e-3 * L);
  EXPECT_LE(test::pointVelocity(s.world.rod(1), 0.5 * L).norm(), 1e-3);
  EXPECT_EQ(s.hook->stats().unconverged, 0);
  std::printf("rod on rod: closest %.5f m (2 radius %.3f), height %.5f, max contacts %d\n", closest,
              2 * radius, height, s.hook->stats().maxContacts);
}

INSTANTIATE_TEST_SUITE_P(BothIntegrators, Friction,
                         ::testing::Values(Integrator::SemiImplicit, Integrator::Midpoint),
                         [](const ::testing::TestParamInfo<Integrator>& info) {
                           return info.param == Integrator::Midpoint ? "Midpoint" : "SemiImplicit";
                         });

}  // namespace
}  // namespace sc
