// Angle helpers against closed forms: turns between directions, differences the short way
// round, unwrapping a sequence of atan2 angles (a polygon winding three times round a circle),
// principal values.
#include "superclothoid/geometry/angles.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

namespace sc {
using namespace sc::geometry;
namespace {

constexpr double kPi = std::numbers::pi;
// A few roundings of angles of O(10) rad.
constexpr double kAngleTol = 1e-14;
// A number of turns recovered from a difference of angles of O(100) rad: 1e-14 of a turn.
constexpr double kTurnsTol = 1e-14;
// Unwrapping 120 chord angles: each step rounds once, the errors do not accumulate beyond a
// few ulps of 2 pi * 3.
constexpr double kUnwrapTol = 1e-13;

TEST(Angles, TurnAngleIsSignedAndScaleFree) {
  EXPECT_NEAR(turnAngle(Vec2(1, 0), Vec2(0, 1)), 0.5 * kPi, kAngleTol);
  EXPECT_NEAR(turnAngle(Vec2(0, 1), Vec2(1, 0)), -0.5 * kPi, kAngleTol);
  EXPECT_NEAR(turnAngle(Vec2(1, 0), Vec2(-1, 0)), kPi, kAngleTol);
  EXPECT_EQ(turnAngle(Vec2(2, 3), Vec2(4, 6)), 0.0);
  for (double a : {-3.0, -1.0, 0.2, 2.5})
    for (double b : {-2.9, 0.0, 1.7}) {
      const double expected = std::remainder(b - a, 2.0 * kPi);
      EXPECT_NEAR(turnAngle(3.0 * unitVector(a), 0.5 * unitVector(b)), expected, kAngleTol)
          << a << " -> " << b;
    }
}

TEST(Angles, DifferenceIsTheShortWayRound) {
  EXPECT_NEAR(angleDifference(0.1, 2.0 * kPi - 0.1), 0.2, kAngleTol);
  EXPECT_NEAR(angleDifference(-3.0, 3.0), 2.0 * kPi - 6.0, kAngleTol);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(-50.0, 50.0);
  for (int i = 0; i < 1000; ++i) {
    const double a = uni(rng), b = uni(rng);
    const double d = angleDifference(a, b);
    EXPECT_LE(std::abs(d), kPi);
    // a - b - d is a whole number of turns.
    const double turns = (a - b - d) / (2.0 * kPi);
    EXPECT_NEAR(turns, std::round(turns), kTurnsTol);
  }
}

TEST(Angles, UnwrapNearStaysWithinHalfATurn) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uni(-50.0, 50.0);
  for (int i = 0; i < 1000; ++i) {
    const double angle = uni(rng), reference = uni(rng);
    const double u = unwrapNear(angle, reference);
    EXPECT_LE(std::abs(u - reference), kPi + kAngleTol);
    const double turns = (angle - u) / (2.0 * kPi);
    EXPECT_NEAR(turns, std::round(turns), kTurnsTol);
  }
  // One turn is subtracted exactly as angle - 2 pi, as a loop that subtracts turns does.
  EXPECT_EQ(unwrapNear(3.0, -3.0), 3.0 - 2.0 * kPi);
  EXPECT_EQ(unwrapNear(-3.0, 3.0), -3.0 + 2.0 * kPi);
  EXPECT_EQ(unwrapNear(1.0, 1.5), 1.0);
}

TEST(Angles, UnwrappingAPolygonRecoversItsWinding) {
  // Chords of a regular 40-gon traversed three times: their directions, unwrapped, rise by
  // 2 pi / 40 per chord.
  const int n = 40, chords = 3 * n;
  const double step = 2.0 * kPi / n;
  double previous = 0.0;
  for (int i = 0; i < chords; ++i) {
    const Vec2 a = unitVector(i * step), b = unitVector((i + 1) * step);
    const Vec2 d = b - a;
    double theta = std::atan2(d.y(), d.x());
    if (i > 0) theta = unwrapNear(theta, previous);
    EXPECT_NEAR(theta, 0.5 * kPi + (i + 0.5) * step, kUnwrapTol) << "chord " << i;
    previous = theta;
  }
}

TEST(Angles, WrapAngleIsThePrincipalValue) {
  EXPECT_EQ(wrapAngle(kPi), kPi);
  EXPECT_EQ(wrapAngle(-kPi), kPi);
  EXPECT_NEAR(wrapAngle(3.0 * kPi), kPi, kAngleTol);
  EXPECT_NEAR(wrapAngle(0.5 + 10.0 * kPi), 0.5, kAngleTol);
  EXPECT_NEAR(wrapAngle(-0.5 - 4.0 * kPi), -0.5, kAngleTol);
  for (double a = -20.0; a < 20.0; a += 0.37) {
    const double w = wrapAngle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
  }
}

}  // namespace
}  // namespace sc
