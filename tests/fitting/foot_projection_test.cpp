// Foot projection against independent truths: radial feet on an arc and orthogonal ones on a
// line (closed forms), feet of points set off along the exact normals of a clothoid spline
// (AngleBasisCurve's own evaluation), and the Gauss moves of a foot (stepWithin, crossNode)
// against the exact position, tangent and moments where they land.
#include "foot_projection.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace sc {
using namespace sc::geometry;
using namespace sc::fitting;
namespace {

using fitting::detail::CurvePoint;
using fitting::detail::kConvergedStep;
using fitting::detail::Moments;

// Newton stops once its remaining step is below kConvergedStep of the length (the promise of
// foot_projection.h): the foot abscissa is that close, and the distance, stationary at the
// foot, is off by at most kappa (kConvergedStep L)^2 / 2 -- far below rounding here.
double footTol(double length) { return kConvergedStep * length; }
// Distances of O(1) computed from Gauss-carried positions (1e-12 relative per interval,
// tangent_quadrature.h) and a few operations.
constexpr double kDistanceTol = 1e-11;
// A foot carried by Gauss moves stays on the exact curve to the rules' accuracy.
constexpr double kOnCurveTol = 1e-11;
// An abscissa is a node's plus a local u: one rounding of O(1) numbers.
constexpr double kAbscissaTol = 1e-15;

// The unit normal of the curve at s (left of the tangent).
Vec2 normalAt(const AngleBasisCurve& c, double s) { return perp(c.tangent(s)); }

TEST(FootProjection, ArcFeetAreRadial) {
  const double radius = 2.0, turn = 1.5;
  const AngleBasisCurve arc(CurveModel::Arcs, Vec2(0, 0), 0.0, {radius * turn}, {1.0 / radius});
  const Vec2 centre(0.0, radius);
  for (double phi : {0.2, 0.75, 1.3})
    for (double rho : {0.5 * radius, 0.9 * radius, 1.4 * radius}) {
      const Vec2 p = centre + rho * Vec2(std::sin(phi), -std::cos(phi));
      for (double start : {phi - 0.3, phi + 0.2}) {
        const CurvePoint q = fitting::detail::projectFoot(arc, p, radius * start, 12);
        EXPECT_NEAR(q.s(arc), radius * phi, footTol(arc.length()))
            << "phi " << phi << " rho " << rho;
        EXPECT_NEAR((q.r - p).norm(), std::abs(rho - radius), kDistanceTol);
        EXPECT_FALSE(q.clamped);
      }
    }
}

TEST(FootProjection, LineFeetAreOrthogonalAndClampedAtTheEnds) {
  const Vec2 origin(1.0, -1.0), dir(std::cos(0.6), std::sin(0.6));
  // A straight clothoid of two elements, and the same line as a polyline.
  const AngleBasisCurve clothoid(CurveModel::Clothoid, origin, 0.6, {1.5, 2.5}, {0.0, 0.0, 0.0});
  const AngleBasisCurve polyline(CurveModel::Polyline, origin, 0.6, {1.5, 2.5}, {0.0});
  for (const AngleBasisCurve* curve : {&clothoid, &polyline}) {
    for (double along : {0.3, 1.5, 2.9}) {
      const Vec2 p = origin + along * dir + 0.7 * perp(dir);
      // Newton steps are clamped to a quarter of the length: start within it.
      const CurvePoint q = fitting::detail::projectFoot(*curve, p, along + 0.5, 12);
      EXPECT_NEAR(q.s(*curve), along, footTol(curve->length())) << curveModelName(curve->model());
      EXPECT_NEAR((q.r - p).norm(), 0.7, kDistanceTol);
    }
    // Beyond the end: the foot is the end, marked clamped.
    const CurvePoint end =
        fitting::detail::projectFoot(*curve, origin + 5.0 * dir + 0.2 * perp(dir), 3.0, 12);
    EXPECT_TRUE(end.clamped);
    EXPECT_NEAR(end.s(*curve), curve->length(), kAbscissaTol);
  }
}

// A clothoid spline with curvatures of both signs, and points set off along its normals by
// less than its smallest radius of curvature: each point's foot is where it was set off.
AngleBasisCurve testSpline() {
  return AngleBasisCurve(CurveModel::Clothoid, Vec2(0.3, -0.2), 0.7, {0.4, 0.35, 0.5, 0.3},
                         {1.5, -0.8, 0.4, 1.2, -1.0});
}

TEST(FootProjection, ClothoidFeetAreWhereThePointsWereSetOff) {
  const AngleBasisCurve c = testSpline();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int i = 0; i < 40; ++i) {
    const double s = c.length() * (0.05 + 0.9 * (0.5 + 0.5 * uni(rng)));
    const double offset = 0.2 * uni(rng);  // radius of curvature >= 1 / 1.5
    const Vec2 p = c.position(s) + offset * normalAt(c, s);
    // Started from up to 0.1 away: the Newton moves cross nodes.
    const CurvePoint q = fitting::detail::projectFoot(c, p, s + 0.1 * uni(rng), 12);
    EXPECT_NEAR(q.s(c), s, footTol(c.length())) << "point " << i;
    EXPECT_NEAR(normalAt(c, q.s(c)).dot(q.r - p), -offset, kDistanceTol) << "point " << i;
    EXPECT_NEAR((q.r - c.position(q.s(c))).norm(), 0.0, kOnCurveTol);
    EXPECT_NEAR((q.t - c.tangent(q.s(c))).norm(), 0.0, kOnCurveTol);
  }
}

TEST(FootProjection, ProjectFeetMatchesTheFeetOneByOne) {
  const AngleBasisCurve c = testSpline();
  std::vector<Vec2> points;
  std::vector<double> truth, starts;
  const int n = 30;
  for (int i = 0; i < n; ++i) {
    const double s = c.length() * i / (n - 1);
    truth.push_back(s);
    starts.push_back(std::clamp(s + 0.02 * std::sin(3.0 * i), 0.0, c.length()));
    points.push_back(c.position(s) + 0.1 * std::cos(2.0 * i) * normalAt(c, s));
  }
  const std::vector<CurvePoint> feet = fitting::detail::projectFeet(c, points, starts, 8);
  for (int i = 1; i + 1 < n; ++i) {
    EXPECT_NEAR(feet[i].s(c), truth[i], footTol(c.length())) << "point " << i;
    EXPECT_NEAR((feet[i].r - c.position(feet[i].s(c))).norm(), 0.0, kOnCurveTol);
  }
}

TEST(FootProjection, GaussMovesLandOnTheExactCurve) {
  const AngleBasisCurve c = testSpline();
  const std::vector<Moments> full = fitting::detail::elementMoments(c);
  // Within element 1.
  CurvePoint q = fitting::detail::pointAt(c, c.nodeAbscissae()[1] + 0.05);
  Moments part = fitting::detail::tangentMoments(c.element(1), 0.05);
  // A short move (its tau, 0.35, within the 5-point rule's 0.5).
  ASSERT_TRUE(fitting::detail::stepWithin<true>(c.element(1), 0.08, q, part));
  EXPECT_EQ(q.element, 1u);
  EXPECT_NEAR((q.r - c.position(c.nodeAbscissae()[1] + 0.13)).norm(), 0.0, kOnCurveTol);
  EXPECT_NEAR((q.t - c.tangent(c.nodeAbscissae()[1] + 0.13)).norm(), 0.0, kOnCurveTol);
  const Moments exact = fitting::detail::tangentMoments(c.element(1), q.u);
  EXPECT_NEAR((part.t1 - exact.t1).norm() + (part.t2 - exact.t2).norm(), 0.0, kOnCurveTol);
  // Out of the element, or too long for one rule: refused, q unchanged.
  const CurvePoint before = q;
  EXPECT_FALSE(fitting::detail::stepWithin<true>(c.element(1), 0.25, q, part));
  EXPECT_FALSE(fitting::detail::stepWithin<true>(c.element(1), -0.12, q, part));
  EXPECT_EQ(q.u, before.u);

  // Across node 2 forwards, then back across it with the whole moments of element 1.
  const double s0 = c.nodeAbscissae()[2] - 0.03;
  q = fitting::detail::pointAt(c, s0);
  part = fitting::detail::tangentMoments(c.element(q.element), q.u);
  ASSERT_TRUE(fitting::detail::crossNode(c, 0.08, q, &part, &full));
  EXPECT_EQ(q.element, 2u);
  EXPECT_NEAR(q.s(c), s0 + 0.08, kAbscissaTol);
  EXPECT_NEAR((q.r - c.position(s0 + 0.08)).norm(), 0.0, kOnCurveTol);
  EXPECT_NEAR((part.t2 - fitting::detail::tangentMoments(c.element(2), q.u).t2).norm(), 0.0,
              kOnCurveTol);
  ASSERT_TRUE(fitting::detail::crossNode(c, -0.1, q, &part, &full));
  EXPECT_EQ(q.element, 1u);
  EXPECT_NEAR((q.r - c.position(s0 - 0.02)).norm(), 0.0, kOnCurveTol);
  EXPECT_NEAR((part.t2 - fitting::detail::tangentMoments(c.element(1), q.u).t2).norm(), 0.0,
              kOnCurveTol);
  // Moving back needs the whole moments of the element before.
  EXPECT_FALSE(fitting::detail::crossNode(c, -0.4, q, &part, nullptr));
}

TEST(FootProjection, PointDistancesAreTheOffsets) {
  const double radius = 50.0;
  const AngleBasisCurve arc(CurveModel::Clothoid, Vec2(10, 20), 0.4, {radius * 2.0},
                            {1.0 / radius, 1.0 / radius});
  std::vector<Vec2> points;
  std::vector<double> offsets;
  for (int i = 0; i < 40; ++i) {
    const double s = arc.length() * i / 39.0;
    offsets.push_back(0.5 * std::sin(1.3 * i));
    points.push_back(arc.position(s) + offsets.back() * normalAt(arc, s));
  }
  const std::vector<double> d = fitting::detail::pointDistances(arc, points);
  ASSERT_EQ(d.size(), points.size());
  // Distances of a 100-unit curve: the positions carry 1e-12 of its length.
  const double distanceTol = 1e-12 * arc.length();
  for (std::size_t i = 0; i < d.size(); ++i) EXPECT_NEAR(d[i], std::abs(offsets[i]), distanceTol);
}

}  // namespace
}  // namespace sc
