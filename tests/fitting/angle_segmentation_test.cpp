// The angle segmentation against closed forms. The chords of points spaced by a chord length
// ell on an arc of curvature kappa turn by phi = 2 asin(kappa ell / 2) each, so their angles,
// taken at their midpoints, lie exactly on a line of slope phi / ell: the tangent-angle profile
// of an arc of curvature phi / ell. Arc splines drawn that way are recovered exactly (breaks,
// curvatures, start angle), up to the ridge of the linear least squares.
#include "angle_segmentation.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace sc {
using namespace sc::geometry;
using namespace sc::fitting;
namespace {

using fitting::detail::AngleSegmentation;

// The initial curve's linear least squares adds a ridge of 1e-6 of its mean diagonal to the
// coordinates (angle_segmentation.cpp): on exact data a coordinate is biased by about 1e-6
// times the mean diagonal over its own, more for a short piece (measured: 1.5e-6 for one arc,
// 1.7e-5 for the shortest piece of the arc spline below).
constexpr double kRidgeRelTol = 5e-5;
// Lengths and positions are sums of chord lengths: rounding only.
constexpr double kLengthTol = 1e-9;
// Where the exact solution is zero (or a constant angle), the normal equations of samples of
// O(100) abscissae solve it to rounding.
constexpr double kExactTol = 1e-12;

// Points at chord spacing `chord` along arcs of curvatures kappa[k], chords[k] chords each,
// from the origin heading along x.
std::vector<Vec2> arcPolygon(const std::vector<double>& kappa, const std::vector<int>& chords,
                             double chord) {
  std::vector<Vec2> points{Vec2(0, 0)};
  double heading = 0.0;
  for (std::size_t k = 0; k < kappa.size(); ++k) {
    const double phi = 2.0 * std::asin(0.5 * kappa[k] * chord);
    for (int i = 0; i < chords[k]; ++i) {
      // A chord of an arc points along the tangent at its midpoint.
      heading += 0.5 * phi;
      points.push_back(points.back() + chord * unitVector(heading));
      heading += 0.5 * phi;
    }
  }
  return points;
}

double profileSlope(double kappa, double chord) {
  return 2.0 * std::asin(0.5 * kappa * chord) / chord;
}

TEST(AngleSegmentation, ArcIsRecoveredWithItsChordCurvature) {
  // 1.5 turns: the profile is unwrapped across +-pi.
  const double kappa = 0.02, chord = 5.0;
  const int chords = static_cast<int>(std::round(3.0 * std::numbers::pi / (kappa * chord)));
  const std::vector<Vec2> points = arcPolygon({kappa}, {chords}, chord);
  const double slope = profileSlope(kappa, chord);
  for (CurveModel model : {CurveModel::Arcs, CurveModel::Clothoid}) {
    AngleSegmentation segmentation(points, model);
    const AngleBasisCurve curve = segmentation.initialCurve(1);
    ASSERT_EQ(curve.elementCount(), 1u);
    for (double c : curve.coordinates())
      EXPECT_NEAR(c, slope, kRidgeRelTol * slope) << curveModelName(model);
    EXPECT_NEAR(curve.length(), chords * chord, kLengthTol);
    EXPECT_NEAR(curve.startAngle(), 0.0, kRidgeRelTol * slope * curve.length());
    EXPECT_EQ(curve.origin(), points.front());
  }
}

TEST(AngleSegmentation, LineHasZeroCurvature) {
  std::vector<Vec2> points;
  for (int i = 0; i < 40; ++i) points.emplace_back(3.0 + 2.0 * i, -1.0 + 1.5 * i);
  for (CurveModel model : {CurveModel::Clothoid, CurveModel::Arcs, CurveModel::Polyline}) {
    AngleSegmentation segmentation(points, model);
    const AngleBasisCurve curve = segmentation.initialCurve(2);
    // Constant angle samples: the exact solution has zero coordinates, whatever the ridge.
    for (double c : curve.coordinates()) EXPECT_NEAR(c, 0.0, kExactTol) << curveModelName(model);
    EXPECT_NEAR(curve.startAngle(), std::atan2(1.5, 2.0), kExactTol);
  }
}

TEST(AngleSegmentation, ArcSplineBreaksAtItsJoints) {
  const double chord = 2.0;
  const std::vector<double> kappa = {0.01, -0.025, 0.015};
  const std::vector<int> chords = {40, 25, 35};
  const std::vector<Vec2> points = arcPolygon(kappa, chords, chord);
  AngleSegmentation segmentation(points, CurveModel::Arcs);
  const AngleBasisCurve curve = segmentation.initialCurve(3);
  ASSERT_EQ(curve.elementCount(), 3u);
  for (std::size_t e = 0; e < 3; ++e) {
    EXPECT_NEAR(curve.lengths()[e], chords[e] * chord, kLengthTol) << "element " << e;
    const double slope = profileSlope(kappa[e], chord);
    EXPECT_NEAR(curve.coordinates()[e], slope, kRidgeRelTol * std::abs(slope)) << "element " << e;
  }
}

TEST(AngleSegmentation, MaxSegmentsLeavesEnoughSamplesPerPiece) {
  std::vector<Vec2> points;
  for (int i = 0; i <= 30; ++i) points.emplace_back(i, 0.1 * i * i);
  // 30 angle samples; a piece needs degree + 1 of them.
  EXPECT_EQ(AngleSegmentation(points, CurveModel::Clothoid).maxSegments(), 10);
  EXPECT_EQ(AngleSegmentation(points, CurveModel::Arcs).maxSegments(), 15);
  EXPECT_EQ(AngleSegmentation(points, CurveModel::Polyline).maxSegments(), 30);
  // More segments than that are clamped.
  AngleSegmentation clothoids(points, CurveModel::Clothoid);
  EXPECT_EQ(clothoids.initialCurve(50).elementCount(), 10u);
}

TEST(AngleSegmentation, BackwardZigzagAddsNoTurn) {
  // A straight stroke with one point drawn back: its chord angle jumps by pi. The profile
  // steps by at most a quarter turn, so the initial curve does not turn around.
  std::vector<Vec2> points;
  for (int i = 0; i < 20; ++i) points.emplace_back(i, 0.0);
  points.emplace_back(18.7, 0.0);
  for (int i = 20; i < 40; ++i) points.emplace_back(i, 0.0);
  AngleSegmentation segmentation(points, CurveModel::Clothoid);
  const AngleBasisCurve curve = segmentation.initialCurve(1);
  EXPECT_LT(std::abs(curve.nodeAngle(1) - curve.startAngle()), 0.5 * std::numbers::pi);
}

}  // namespace
}  // namespace sc
