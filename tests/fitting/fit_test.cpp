// Fits with a known truth: synthetic clothoid splines (noise-free and noisy), circles, lines,
// Euler spirals, closed curves, corners and degenerate inputs.
#include "superclothoid/fitting/fit.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "angle_segmentation.h"
#include "foot_projection.h"
#include "spline_fit.h"
#include "synthetic.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::fitting;
namespace {

constexpr double kPi = std::numbers::pi;

// RMS distance from the fitted curve (dense samples) to the true curve.
double rmsToTruth(const std::vector<CurveRecord>& pieces, const AngleBasisCurve& truth) {
  double sum = 0.0;
  std::size_t n = 0;
  for (const CurveRecord& piece : pieces) {
    const std::vector<Vec2> samples = piece.curve.sample(800);
    for (double d : fitting::detail::pointDistances(truth, samples)) {
      sum += d * d;
      ++n;
    }
  }
  return std::sqrt(sum / static_cast<double>(n));
}

FitOptions clothoidOptions(double tolerance) {
  FitOptions o;
  o.tolerance = tolerance;
  return o;
}

// ---- synthetic G2 splines, noise-free -----------------------------------------------------

// The truth is in the model: the fit must find it. 1e-3 px is the bar; the selection
// target is half of it so that a fit that just meets it is not pushed to an extra segment.
constexpr double kNoiseFreeRms = 1e-3;

class NoiseFree : public ::testing::TestWithParam<int> {};

TEST_P(NoiseFree, RecoversTheSplineWithNoMoreSegments) {
  const int segments = GetParam();
  for (unsigned seed = 1; seed <= 3; ++seed) {
    std::mt19937 rng(100 * segments + seed);
    const AngleBasisCurve truth = test::randomClothoidSpline(rng, segments, 300.0);
    const std::vector<Vec2> points = truth.sample(400);
    FitOptions options = clothoidOptions(0.5 * kNoiseFreeRms);
    const StrokeFit fit = fitStroke(points, options);
    ASSERT_EQ(fit.pieces.size(), 1u) << "seed " << seed;
    EXPECT_LE(fit.rmsError, kNoiseFreeRms) << "segments " << segments << " seed " << seed;
    EXPECT_LE(fit.segments, segments) << "seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(Segments, NoiseFree, ::testing::Range(1, 7));

// ---- synthetic G2 splines with noise -------------------------------------------------------

class Noisy : public ::testing::TestWithParam<std::tuple<int, double>> {};

TEST_P(Noisy, RemovesNoiseWithoutExtraSegments) {
  const auto [segments, relativeSigma] = GetParam();
  const double length = 300.0;
  const double sigma = relativeSigma * length;
  for (unsigned seed = 1; seed <= 3; ++seed) {
    std::mt19937 rng(1000 * segments + seed + static_cast<unsigned>(relativeSigma * 1e4));
    const AngleBasisCurve truth = test::randomClothoidSpline(rng, segments, length);
    const std::vector<Vec2> points = test::addNoise(truth.sample(400), sigma, rng);
    // A tolerance far below the noise: the noise floor alone must stop the selection.
    const StrokeFit fit = fitStroke(points, clothoidOptions(0.05));
    ASSERT_FALSE(fit.pieces.empty());
    EXPECT_LE(fit.segments, segments + 1) << "seed " << seed << " noise " << fit.noiseLevel;
    // The bar: the fit is closer to the truth than the noise is.
    EXPECT_LE(rmsToTruth(fit.pieces, truth), sigma) << "seed " << seed;
    // The noise estimate is within a factor 1.5 of the truth (it sets the selection floor).
    EXPECT_NEAR(fit.noiseLevel, sigma, 0.5 * sigma) << "seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(SegmentsAndNoise, Noisy,
                         ::testing::Combine(::testing::Range(1, 7),
                                            ::testing::Values(0.002, 0.005)));

// ---- analytic shapes ----------------------------------------------------------------------

std::vector<Vec2> arcPoints(double radius, double sweep, int count) {
  std::vector<Vec2> points;
  for (int i = 0; i < count; ++i) {
    const double t = sweep * i / (count - 1);
    points.emplace_back(100.0 + radius * std::cos(t), 100.0 + radius * std::sin(t));
  }
  return points;
}

// Points on the exact curve: a converged fit reproduces it to the solver's precision.
constexpr double kExactShapeRms = 1e-4;
// Curvature recovered from exact points (1/px); circle radius 80 gives kappa = 0.0125.
constexpr double kCurvatureTol = 1e-6;

TEST(Shapes, OpenCircularArcIsOneArcAndConstantCurvature) {
  const std::vector<Vec2> points = arcPoints(80.0, 1.5 * kPi, 200);
  FitOptions arcs = clothoidOptions(0.01);
  arcs.model = CurveModel::Arcs;
  const StrokeFit a = fitStroke(points, arcs);
  ASSERT_EQ(a.pieces.size(), 1u);
  EXPECT_EQ(a.segments, 1);
  EXPECT_NEAR(a.pieces[0].curve.coordinates()[0], 1.0 / 80.0, kCurvatureTol);
  EXPECT_LE(a.rmsError, kExactShapeRms);

  const StrokeFit c = fitStroke(points, clothoidOptions(0.01));
  ASSERT_EQ(c.pieces.size(), 1u);
  EXPECT_EQ(c.segments, 1);
  for (double k : c.pieces[0].curve.coordinates()) EXPECT_NEAR(k, 1.0 / 80.0, kCurvatureTol);
}

TEST(Shapes, StraightLineHasZeroCurvature) {
  std::vector<Vec2> points;
  for (int i = 0; i < 100; ++i) points.emplace_back(10.0 + 3.0 * i, 20.0 + 1.5 * i);
  for (CurveModel model : {CurveModel::Clothoid, CurveModel::Arcs, CurveModel::Polyline}) {
    FitOptions options;
    options.model = model;
    const StrokeFit fit = fitStroke(points, options);
    ASSERT_EQ(fit.pieces.size(), 1u);
    EXPECT_EQ(fit.segments, 1);
    // The bar for a line: |kappa| < 1e-9 (1/px).
    for (double k : fit.pieces[0].curve.coordinates()) EXPECT_LT(std::abs(k), 1e-9);
    EXPECT_LE(fit.rmsError, 1e-9);
  }
}

TEST(Shapes, EulerSpiralIsOneClothoid) {
  // kappa(s) = s / 20000 over 250 px: turns by 1.56 rad.
  const AngleBasisCurve spiral(CurveModel::Clothoid, Vec2(50, 50), 0.3, {250.0},
                               {0.0, 250.0 / 20000.0});
  const StrokeFit fit = fitStroke(spiral.sample(300), clothoidOptions(0.01));
  ASSERT_EQ(fit.pieces.size(), 1u);
  EXPECT_EQ(fit.segments, 1);
  EXPECT_LE(fit.rmsError, kExactShapeRms);
  EXPECT_NEAR(fit.pieces[0].curve.coordinates()[1], 250.0 / 20000.0, kCurvatureTol);
}

// ---- closed curves ------------------------------------------------------------------------

// The seam is closed by a Newton projection that converges quadratically: 1e-9 (the issue's
// bar) in px and radians for a curve of a few hundred px.
constexpr double kSeamTol = 1e-9;

void expectSeamContinuous(const CurveRecord& piece, bool curvatureToo) {
  const AngleBasisCurve& c = piece.curve;
  EXPECT_LT((c.nodePositions().back() - c.origin()).norm(), kSeamTol);
  const double turn = c.nodeAngle(c.elementCount()) - c.startAngle();
  EXPECT_LT(std::abs(std::remainder(turn, 2.0 * kPi)), kSeamTol);
  if (curvatureToo) {
    EXPECT_LT(std::abs(c.curvature(c.length()) - c.curvature(0.0)), kSeamTol);
  }
}

TEST(Closed, CircleAndBlobCloseExactly) {
  std::vector<Vec2> circle = arcPoints(60.0, 2.0 * kPi, 300);
  circle.pop_back();  // the stroke ends next to its start: detected as closed
  std::vector<Vec2> blob;
  for (int i = 0; i < 240; ++i) {
    const double t = 2.0 * kPi * i / 240;
    const double r = 90.0 + 25.0 * std::cos(3.0 * t) + 10.0 * std::sin(2.0 * t);
    blob.emplace_back(300.0 + r * std::cos(t), 200.0 + 0.7 * r * std::sin(t));
  }
  for (CurveModel model : {CurveModel::Clothoid, CurveModel::Arcs}) {
    FitOptions options;
    options.model = model;
    for (const auto* points : {&circle, &blob}) {
      const StrokeFit fit = fitStroke(*points, options, points == &blob);
      ASSERT_EQ(fit.pieces.size(), 1u) << curveModelName(model);
      EXPECT_TRUE(fit.pieces[0].closed);
      expectSeamContinuous(fit.pieces[0], model == CurveModel::Clothoid);
      EXPECT_LE(fit.rmsError, options.tolerance);
    }
  }
}

// ---- corners ------------------------------------------------------------------------------

// Straight legs meeting at a vertex: both pieces are straight and the corner angle is the
// polyline's (the issue asks for 1 degree).
constexpr double kCornerAngleTol = kPi / 180.0;

std::vector<Vec2> twoLegs(const Vec2& a, const Vec2& corner, const Vec2& b, int perLeg) {
  std::vector<Vec2> points;
  for (int i = 0; i < perLeg; ++i) points.push_back(a + (corner - a) * (double(i) / perLeg));
  for (int i = 0; i <= perLeg; ++i) points.push_back(corner + (b - corner) * (double(i) / perLeg));
  return points;
}

TEST(Corners, LAndVSplitInTwoWithTheirAngle) {
  struct Case {
    std::vector<Vec2> points;
    double angle;  // turn at the corner, counter-clockwise positive (y down as drawn)
  };
  const Vec2 c(200, 200);
  const double half = 15.0 * kPi / 180.0;  // a V with a 30 degree apex turns by 150 degrees
  const std::vector<Case> cases = {
      {twoLegs({200, 50}, c, {350, 200}, 60), -kPi / 2.0},  // down then right: an L
      {twoLegs(c + 150.0 * Vec2(-std::sin(half), -std::cos(half)), c,
               c + 150.0 * Vec2(std::sin(half), -std::cos(half)), 60),
       -150.0 * kPi / 180.0},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const auto& points = cases[k].points;
    const Vec2 d0 = points[1] - points[0];
    const Vec2 d1 = points.back() - points[points.size() - 2];
    const double expected = std::atan2(d0.x() * d1.y() - d0.y() * d1.x(), d0.dot(d1));
    ASSERT_NEAR(expected, cases[k].angle, 1e-12);  // the construction is what it says
    for (CurveModel model : {CurveModel::Clothoid, CurveModel::Arcs, CurveModel::Polyline}) {
      FitOptions options;
      options.model = model;
      const StrokeFit fit = fitStroke(points, options);
      ASSERT_EQ(fit.pieces.size(), 2u) << "case " << k;
      ASSERT_TRUE(fit.pieces[1].joinedTo.has_value());
      EXPECT_EQ(*fit.pieces[1].joinedTo, 0);
      EXPECT_NEAR(*fit.pieces[1].cornerAngle, expected, kCornerAngleTol) << "case " << k;
      EXPECT_LE(fit.rmsError, 1e-6);
    }
  }
}

// ---- degenerate inputs --------------------------------------------------------------------

bool allFinite(const StrokeFit& fit) {
  for (const CurveRecord& piece : fit.pieces) {
    const AngleBasisCurve& c = piece.curve;
    if (!c.origin().allFinite() || !std::isfinite(c.startAngle())) return false;
    for (double v : c.coordinates())
      if (!std::isfinite(v)) return false;
    for (double v : c.lengths())
      if (!std::isfinite(v)) return false;
    if (!std::isfinite(piece.rmsError)) return false;
  }
  return std::isfinite(fit.rmsError);
}

TEST(Degenerate, TwoPointsIsASegment) {
  const StrokeFit fit = fitStroke({{1, 2}, {4, 6}}, FitOptions{});
  ASSERT_EQ(fit.pieces.size(), 1u);
  EXPECT_NEAR(fit.pieces[0].curve.length(), 5.0, 1e-9);
  EXPECT_TRUE(allFinite(fit));
}

TEST(Degenerate, EqualPointsAreSkipped) {
  const StrokeFit fit = fitStroke(std::vector<Vec2>(50, Vec2(3, 3)), FitOptions{});
  EXPECT_EQ(fit.status, FitStatus::Skipped);
  EXPECT_TRUE(fit.pieces.empty());
  EXPECT_EQ(fitStroke({}, FitOptions{}).status, FitStatus::Skipped);
  EXPECT_EQ(fitStroke({{1, 1}}, FitOptions{}).status, FitStatus::Skipped);
}

TEST(Degenerate, NonFiniteIsSkippedWithTheIndex) {
  const StrokeFit fit = fitStroke({{0, 0}, {1, NAN}, {2, 0}}, FitOptions{});
  EXPECT_EQ(fit.status, FitStatus::Skipped);
  EXPECT_NE(fit.message.find("point 1"), std::string::npos);
}

TEST(Degenerate, CollinearWithRepeatsAndScribble) {
  std::vector<Vec2> collinear;
  for (int i = 0; i < 50; ++i) collinear.emplace_back(i / 2, 0.0);  // every point twice
  const StrokeFit line = fitStroke(collinear, FitOptions{});
  EXPECT_TRUE(allFinite(line));
  EXPECT_LE(line.rmsError, 1e-9);

  std::vector<Vec2> scribble;  // back and forth on a line, slightly offset each pass
  for (int pass = 0; pass < 6; ++pass)
    for (int i = 0; i <= 30; ++i)
      scribble.emplace_back(pass % 2 == 0 ? 4.0 * i : 120.0 - 4.0 * i, 0.5 * pass);
  const StrokeFit back = fitStroke(scribble, FitOptions{});
  EXPECT_TRUE(allFinite(back));
  EXPECT_GE(back.pieces.size(), 6u);  // split at the reversals
  EXPECT_LE(back.rmsError, 1.0);
}

TEST(Degenerate, HundredThousandPointsAndHugeCoordinates) {
  std::mt19937 rng(5);
  const AngleBasisCurve truth = test::randomClothoidSpline(rng, 3, 500.0);
  const StrokeFit many = fitStroke(test::addNoise(truth.sample(100000), 0.3, rng), FitOptions{});
  EXPECT_TRUE(allFinite(many));
  EXPECT_LE(many.segments, 4);
  // The fewest segments that meet the tolerance (1 px): with 0.3 px of noise the selection may
  // stop at a count whose RMS is above the noise, never above the tolerance.
  EXPECT_LE(many.rmsError, FitOptions{}.tolerance);

  std::vector<Vec2> far = truth.sample(300);
  for (Vec2& p : far) p += Vec2(1e7, -1e7);
  const StrokeFit shifted = fitStroke(far, clothoidOptions(0.01));
  EXPECT_TRUE(allFinite(shifted));
  // Coordinates of 1e7 carry ~2e-9 px of rounding; the fit is as good as near the origin.
  EXPECT_LE(shifted.rmsError, 0.01);
}

// ---- convergence ---------------------------------------------------------------------------

// A noise-free 4-segment spline asked for 3e-5 px, beyond what its fit reaches (its RMS stays
// near 6e-3 px with 4 segments): with the default cap the solves converge and the stroke
// misses its tolerance; with one Levenberg-Marquardt step per solve they are cut off, and the
// status says so.
TEST(Convergence, AnIterationCapOfOneShowsAsNotConverged) {
  std::mt19937 rng(404);
  const AngleBasisCurve truth = test::randomClothoidSpline(rng, 4, 300.0);
  const std::vector<Vec2> points = truth.sample(400);
  FitOptions options = clothoidOptions(3e-5);
  options.maxSegments = 4;
  EXPECT_EQ(fitStroke(points, options).status, FitStatus::ToleranceNotMet);
  options.maxIterations = 1;
  const StrokeFit fit = fitStroke(points, options);
  EXPECT_EQ(fit.status, FitStatus::NotConverged);
  EXPECT_STREQ(fitStatusName(fit.status), "not-converged");
  EXPECT_NE(fit.message.find(
                "the least-squares solve stopped after 1 iteration without converging (rms "),
            std::string::npos)
      << fit.message;
  EXPECT_GT(fit.rmsError, options.tolerance);
  // fitSketch reports it per stroke.
  Sketch sketch;
  SketchStroke stroke;
  stroke.name = "s";
  stroke.points = points;
  sketch.strokes.push_back(stroke);
  EXPECT_EQ(fitSketch(sketch, options).reports[0].status, FitStatus::NotConverged);
}

TEST(Convergence, FitSplineSaysHowItsSolveEnded) {
  const AngleBasisCurve truth(CurveModel::Clothoid, Vec2(0, 0), 0.3, {0.5, 0.5}, {2.0, -1.5, 1.0});
  const std::vector<Vec2> points = truth.sample(40);
  fitting::detail::AngleSegmentation segmentation(points, CurveModel::Clothoid);
  const AngleBasisCurve initial = segmentation.initialCurve(2);
  fitting::detail::SplineFitSettings settings;
  const fitting::detail::SplineFitResult converged =
      fitting::detail::fitSpline(points, initial, settings);
  EXPECT_EQ(converged.end, fitting::detail::SplineFitEnd::Converged);
  EXPECT_TRUE(converged.converged());
  settings.maxIterations = 1;
  const fitting::detail::SplineFitResult cut =
      fitting::detail::fitSpline(points, initial, settings);
  EXPECT_EQ(cut.end, fitting::detail::SplineFitEnd::IterationLimit);
  EXPECT_FALSE(cut.converged());
  EXPECT_GT(cut.rms, converged.rms);
}

// ---- thin closed shapes and the reported errors ------------------------------------------

// Brute force, the independent truth of the reported errors: curves sampled every
// kBruteSpacing px of arc length, distances to the samples (or, for a polyline, to its
// segments in closed form). A point's distance to the samples exceeds its distance to the
// curve by at most kBruteSpacing / 2 (the nearest curve point is within half a spacing of a
// sample); the largest distance of the samples to a set falls short of the curve's by at most
// as much (the distance to a set is 1-Lipschitz).
constexpr double kBruteSpacing = 0.01;

std::vector<Vec2> samplesEvery(const AngleBasisCurve& c, double spacing) {
  return c.sample(static_cast<std::size_t>(std::ceil(c.length() / spacing)) + 1);
}

double segmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (a + t * d - p).norm();
}

double polylineDistance(const Vec2& p, const std::vector<Vec2>& polyline) {
  double best = 1e300;
  for (std::size_t k = 0; k + 1 < polyline.size(); ++k)
    best = std::min(best, segmentDistance(p, polyline[k], polyline[k + 1]));
  return best;
}

double nearestSample(const Vec2& p, const std::vector<Vec2>& samples) {
  double best = 1e300;
  for (const Vec2& q : samples) best = std::min(best, (q - p).squaredNorm());
  return std::sqrt(best);
}

// A w x h rectangle turned by `angle` about its first corner `at`, as its 4 corners and the
// first again (closed), optionally with points every `spacing` px along its sides.
std::vector<Vec2> rectangle(double w, double h, const Vec2& at, double angle,
                            double spacing = 0.0) {
  const Vec2 u(std::cos(angle), std::sin(angle)), v(-std::sin(angle), std::cos(angle));
  const std::vector<Vec2> corners = {at, at + w * u, at + w * u + h * v, at + h * v, at};
  if (!(spacing > 0.0)) return corners;
  std::vector<Vec2> out;
  for (std::size_t k = 0; k + 1 < corners.size(); ++k) {
    const int parts = static_cast<int>(std::ceil((corners[k + 1] - corners[k]).norm() / spacing));
    for (int i = 0; i < parts; ++i)
      out.push_back(corners[k] + (corners[k + 1] - corners[k]) * (double(i) / parts));
  }
  out.push_back(corners.front());
  return out;
}

// The Hausdorff distance between fitted pieces and a closed polygon `outline`, by samples: the
// fit every 0.1 px against the outline's segments (short of the true one-sided distance by
// <= 0.05 px), the outline every 0.5 px against the fit's samples (short by <= 0.25 px, long by
// <= 0.05 px); returned with those bounds added, so it is not below the true distance.
double hausdorffToOutline(const std::vector<CurveRecord>& pieces,
                          const std::vector<Vec2>& outline) {
  constexpr double kFitSpacing = 0.1, kOutlineSpacing = 0.5;
  std::vector<Vec2> fitted;
  double fitToOutline = 0.0;
  for (const CurveRecord& piece : pieces)
    for (const Vec2& q : samplesEvery(piece.curve, kFitSpacing)) {
      fitToOutline = std::max(fitToOutline, polylineDistance(q, outline));
      fitted.push_back(q);
    }
  double outlineToFit = 0.0;
  for (std::size_t k = 0; k + 1 < outline.size(); ++k) {
    const double side = (outline[k + 1] - outline[k]).norm();
    const int parts = static_cast<int>(std::ceil(side / kOutlineSpacing));
    for (int i = 0; i < parts; ++i)
      outlineToFit = std::max(
          outlineToFit,
          nearestSample(outline[k] + (outline[k + 1] - outline[k]) * (double(i) / parts), fitted));
  }
  return std::max(fitToOutline + 0.5 * kFitSpacing, outlineToFit + 0.5 * kOutlineSpacing);
}

// The thin shapes: a 300 x 5 rectangle, a 300 x 2 one and the first turned by 30
// degrees, as 4 vertices (an SVG <rect> or <polygon>) and with a point every px. Each is fitted
// along its outline: 4 pieces joined at 4 right-angle corners, within the tolerance of the
// exact outline in both directions (the Hausdorff distance), and so reported.
TEST(ThinShapes, FittedAlongTheOutlineWithFourCorners) {
  struct Shape {
    double w, h, angle;
  };
  const std::vector<Shape> shapes = {{300, 5, 0.0}, {300, 2, 0.0}, {300, 5, kPi / 6.0}};
  for (const Shape& shape : shapes)
    for (const double density : {0.0, 1.0})
      for (CurveModel model : {CurveModel::Clothoid, CurveModel::Arcs, CurveModel::Polyline}) {
        const std::vector<Vec2> outline = rectangle(shape.w, shape.h, {100, 200}, shape.angle);
        const std::vector<Vec2> points =
            rectangle(shape.w, shape.h, {100, 200}, shape.angle, density);
        FitOptions options;
        options.model = model;
        const StrokeFit fit = fitStroke(points, options, true);
        const std::string what = std::to_string(shape.w) + " x " + std::to_string(shape.h) +
                                 (density > 0.0 ? " dense " : " ") +
                                 std::string(curveModelName(model));
        ASSERT_EQ(fit.pieces.size(), 4u) << what;
        EXPECT_EQ(fit.status, FitStatus::Ok) << what;
        for (const CurveRecord& piece : fit.pieces) {
          ASSERT_TRUE(piece.joinedTo.has_value()) << what;  // the first joins the last
          EXPECT_NEAR(std::abs(*piece.cornerAngle), kPi / 2.0, kCornerAngleTol) << what;
        }
        const double hausdorff = hausdorffToOutline(fit.pieces, outline);
        EXPECT_LE(hausdorff, options.tolerance) << what;
        EXPECT_LE(fit.maxError, options.tolerance) << what;
        EXPECT_LE(fit.rmsError, options.tolerance) << what;
      }
}

// The same 300 x 5 rectangle drawn with a point every px and 0.2 px of noise (sigma): the
// finest corner window is then 15 sigma = 3 px, under the short side; 4 pieces joined at 4
// corners, and the fit within the tolerance of the exact outline. (The corner angles are not
// checked: a short side of 5 noisy points does not fix the tangents at its ends, which come
// out tens of degrees off while the curve stays within the tolerance.)
TEST(ThinShapes, ANoisyThinRectangleKeepsItsFourCorners) {
  std::mt19937 rng(27);
  for (int draw = 0; draw < 3; ++draw) {
    const std::vector<Vec2> outline = rectangle(300, 5, {100, 300}, 0.0);
    std::vector<Vec2> points = test::addNoise(rectangle(300, 5, {100, 300}, 0.0, 1.0), 0.2, rng);
    points.pop_back();  // the stroke ends next to its start: closed
    const StrokeFit fit = fitStroke(points, FitOptions{}, true);
    ASSERT_EQ(fit.pieces.size(), 4u) << draw;
    for (const CurveRecord& piece : fit.pieces) EXPECT_TRUE(piece.joinedTo.has_value());
    EXPECT_LE(hausdorffToOutline(fit.pieces, outline), FitOptions{}.tolerance) << draw;
    EXPECT_LE(fit.rmsError, FitOptions{}.tolerance) << draw;
  }
}

// The reported RMS and max against brute force, on single-piece fits: a noisy spline, a
// 12-point circle (sparse: the fitted circle leaves the chords by their sagitta, 2.04 px), a
// thin rectangle fitted with corners off (the bulge of issue 14: every corner is near the curve
// but the curve leaves the outline) and a closed blob.
TEST(ReportedErrors, MatchBruteForceOnEveryPointAndAlongTheCurve) {
  std::mt19937 rng(14);
  std::vector<std::pair<std::string, std::vector<Vec2>>> cases;
  cases.emplace_back(
      "noisy spline",
      test::addNoise(test::randomClothoidSpline(rng, 3, 400.0).sample(200), 0.5, rng));
  std::vector<Vec2> circle = arcPoints(60.0, 2.0 * kPi, 13);
  cases.emplace_back("12-point circle", circle);
  cases.emplace_back("thin rectangle, corners off", rectangle(300, 5, {100, 200}, 0.0));
  std::vector<Vec2> blob;
  for (int i = 0; i <= 240; ++i) {
    const double t = 2.0 * kPi * i / 240;
    const double r = 90.0 + 25.0 * std::cos(3.0 * t) + 10.0 * std::sin(2.0 * t);
    blob.emplace_back(300.0 + r * std::cos(t), 200.0 + 0.7 * r * std::sin(t));
  }
  cases.emplace_back("blob", blob);
  for (const auto& [name, points] : cases) {
    FitOptions options;
    options.detectCorners = false;
    const StrokeFit fit = fitStroke(points, options);
    ASSERT_EQ(fit.pieces.size(), 1u) << name;
    const AngleBasisCurve& curve = fit.pieces[0].curve;
    const std::vector<Vec2> samples = samplesEvery(curve, kBruteSpacing);
    double sum = 0.0, pointMax = 0.0;
    for (const Vec2& p : points) {
      const double d = nearestSample(p, samples);
      sum += d * d;
      pointMax = std::max(pointMax, d);
    }
    const double rms = std::sqrt(sum / static_cast<double>(points.size()));
    double curveMax = 0.0;
    for (const Vec2& q : samples) curveMax = std::max(curveMax, polylineDistance(q, points));
    SCOPED_TRACE(name);
    // Every input point's distance to its nearest point of the curve: brute force is at most
    // half a sample spacing above.
    EXPECT_NEAR(fit.rmsError, rms, 0.5 * kBruteSpacing);
    EXPECT_NEAR(fit.maxPointError, pointMax, 0.5 * kBruteSpacing);
    // The curve's distance to the polyline: the fit samples every 0.1 tolerance (0.05 of
    // tolerance short at most), brute force every kBruteSpacing (half of it short at most).
    EXPECT_LE(fit.maxCurveError, curveMax + 0.5 * kBruteSpacing);
    EXPECT_GE(fit.maxCurveError, curveMax - 0.05 * options.tolerance);
    EXPECT_DOUBLE_EQ(fit.maxError, std::max(fit.maxPointError, fit.maxCurveError));
    EXPECT_DOUBLE_EQ(fit.pieces[0].maxError, fit.maxError);
    if (name == "12-point circle") {
      // The sagitta of a 30 degree chord: r (1 - cos 15 deg).
      EXPECT_NEAR(fit.maxCurveError, 60.0 * (1.0 - std::cos(kPi / 12.0)), 0.05);
    }
  }
}

// A curve through every input point that bulges between two of them is caught by its
// distance to the polyline; a point on the far side of a thin hairpin is measured to its own
// side, not from a foot search started on the other one.
TEST(ReportedErrors, ABulgeAndTheFarSideOfAHairpin) {
  // A half circle of radius 60 from (0, 0) to (0, 120); the input is its chord.
  const AngleBasisCurve half(CurveModel::Clothoid, Vec2(0, 0), 0.0, {60.0 * kPi},
                             {1.0 / 60.0, 1.0 / 60.0});
  const std::vector<Vec2> chord = {{0, 0}, {0, 120}};
  for (double d : fitting::detail::pointDistances(half, chord)) EXPECT_NEAR(d, 0.0, 1e-9);
  const auto bulge = fitting::detail::curveToPolylineDistance(half, chord, 0.1);
  EXPECT_LE(bulge.distance, 60.0);
  EXPECT_GE(bulge.distance, 60.0 - 0.5 * bulge.spacing);
  // A hairpin: 300 px right along y = 0, a half turn of radius 2.5, 300 px back along y = 5.
  const AngleBasisCurve hairpin(CurveModel::Arcs, Vec2(0, 0), 0.0, {300.0, 2.5 * kPi, 300.0},
                                {0.0, 0.4, 0.0});
  // Points 1 px outside the lower side, in reverse order: the first foot search starts at the
  // curve's start, 300 px away (the distances before the global search: 148 px for the first).
  std::vector<Vec2> below;
  for (int i = 0; i <= 30; ++i) below.emplace_back(i == 30 ? -1.0 : 10.0 * (30 - i), -1.0);
  const std::vector<double> d = fitting::detail::pointDistances(hairpin, below);
  // The distance to the line y = 0 (x within [0, 300]) or, for x = -1, to the start point.
  for (std::size_t i = 0; i < below.size(); ++i)
    EXPECT_NEAR(d[i], below[i].x() < 0.0 ? std::sqrt(2.0) : 1.0, 1e-9) << i;
}

TEST(Options, ValidateNamesTheField) {
  FitOptions o;
  EXPECT_EQ(o.validate(), "");
  o.tolerance = -1;
  EXPECT_NE(o.validate().find("tolerance"), std::string::npos);
  EXPECT_THROW(fitStroke({{0, 0}, {1, 1}}, o), std::invalid_argument);
  o = FitOptions{};
  o.cornerAngleDegrees = 0;
  EXPECT_NE(o.validate().find("cornerAngleDegrees"), std::string::npos);
}

}  // namespace
}  // namespace sc
