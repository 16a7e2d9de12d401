// Polygon obstacles (geometry/obstacle.h): the signed gap against a brute-force distance to
// densely sampled edges on a grid of points, inside/outside against a crossing count along
// another ray, the normal leading to the outline, orientation invariance, and the outline
// simplification against a brute-force deviation.
#include "superclothoid/geometry/obstacle.h"

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace sc {
using namespace sc::geometry;
namespace {

// Brute-force distance from p to the outline: every edge sampled at kEdgeSamples + 1 points.
// The nearest sample is within half a sample spacing of the nearest point, so the distance is
// over-estimated by at most spacing / 2 (and never under-estimated).
constexpr int kEdgeSamples = 4000;
// m: the rounding of a point on an edge computed two ways (coordinates of ~0.5 m).
constexpr double kRounding = 1e-15;
double sampledDistance(const std::vector<Vec2>& poly, const Vec2& p, double* spacing) {
  double best = 1e300;
  *spacing = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[(i + 1) % poly.size()];
    *spacing = std::max(*spacing, (b - a).norm() / kEdgeSamples);
    for (int k = 0; k <= kEdgeSamples; ++k)
      best = std::min(best, (p - (a + (b - a) * (static_cast<double>(k) / kEdgeSamples))).norm());
  }
  return best;
}

// Crossings of the ray p + t d (t > 0) with the edges, by solving each 2x2 intersection.
int rayCrossings(const std::vector<Vec2>& poly, const Vec2& p, const Vec2& d) {
  int count = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2& a = poly[i];
    const Vec2 e = poly[(i + 1) % poly.size()] - a;
    // p + t d = a + u e
    const double det = -d.x() * e.y() + d.y() * e.x();
    if (det == 0.0) continue;
    const Vec2 r = a - p;
    const double t = (-r.x() * e.y() + r.y() * e.x()) / det;
    const double u = (d.x() * r.y() - d.y() * r.x()) / det;
    if (t > 0.0 && u >= 0.0 && u < 1.0) ++count;
  }
  return count;
}

std::vector<Vec2> star(int tips, double outer, double inner, const Vec2& c) {
  std::vector<Vec2> p;
  for (int k = 0; k < 2 * tips; ++k) {
    const double a = std::numbers::pi * k / tips;
    p.push_back(c + (k % 2 ? inner : outer) * Vec2(std::cos(a), std::sin(a)));
  }
  return p;
}

// A convex quadrilateral, a concave star (clockwise: reversed), a self-intersecting
// pentagram (its centre is outside by the even-odd rule) and a bow tie.
std::vector<std::vector<Vec2>> testPolygons() {
  std::vector<Vec2> clockwiseStar = star(6, 0.4, 0.15, Vec2(0.05, -0.02));
  std::reverse(clockwiseStar.begin(), clockwiseStar.end());
  std::vector<Vec2> pentagram;
  for (int k = 0; k < 5; ++k) {
    const double a = 0.5 * std::numbers::pi + 4.0 * std::numbers::pi * k / 5.0;
    pentagram.push_back(0.45 * Vec2(std::cos(a), std::sin(a)));
  }
  return {{{-0.3, -0.2}, {0.35, -0.25}, {0.3, 0.3}, {-0.25, 0.2}},
          clockwiseStar,
          pentagram,
          {{-0.4, -0.3}, {0.4, 0.3}, {0.4, -0.3}, {-0.4, 0.3}}};
}

TEST(PolygonObstacle, GapIsTheSignedDistanceToTheNearestEdge) {
  // Inside by the even-odd rule: an odd count of crossings of a ray in a direction no edge
  // and no grid line is parallel to.
  const Vec2 ray = Vec2(0.3141, 0.9495).normalized();
  int inside = 0, outside = 0;
  for (const std::vector<Vec2>& poly : testPolygons()) {
    const Obstacle o = Obstacle::polygon(poly, 0.5);
    for (int i = 0; i <= 40; ++i)
      for (int j = 0; j <= 40; ++j) {
        const Vec2 p(-0.6 + 1.2 * i / 40.0 + 1e-4, -0.6 + 1.2 * j / 40.0 + 2e-4);
        Vec2 n;
        const double g = obstacleGap(o, p, &n);
        double spacing = 0.0;
        const double brute = sampledDistance(poly, p, &spacing);
        // The exact distance lies in [brute - spacing / 2, brute]; 1e-15 for rounding.
        EXPECT_LE(std::abs(g), brute + 1e-15) << p.transpose();
        EXPECT_GE(std::abs(g), brute - 0.5 * spacing - 1e-15) << p.transpose();
        if (std::abs(g) < 1e-9) continue;  // on the outline either side will do
        const bool odd = rayCrossings(poly, p, ray) % 2 == 1;
        EXPECT_EQ(g < 0.0, odd) << p.transpose();
        (odd ? inside : outside) += 1;
        // The normal is unit and leads from p to the nearest point of the outline: p - g n
        // is on it (to rounding of the coordinates, ~1e-16 m).
        EXPECT_NEAR(n.norm(), 1.0, 1e-12);
        EXPECT_NEAR(obstacleGap(o, p - g * n, nullptr), 0.0, 1e-12) << p.transpose();
        // Either orientation of the outline is the same obstacle.
        std::vector<Vec2> reversed(poly.rbegin(), poly.rend());
        Vec2 nr;
        EXPECT_NEAR(obstacleGap(Obstacle::polygon(reversed, 0.5), p, &nr), g, 1e-15);
        // The direction (p - c) / |g| carries the rounding of c (~1e-16 m) over |g|.
        EXPECT_NEAR((nr - n).norm(), 0.0, kRounding / std::abs(g));
      }
  }
  EXPECT_GT(inside, 400);  // the grid samples both sides of every polygon
  EXPECT_GT(outside, 2000);
}

TEST(PolygonObstacle, PentagramCentreIsOutsideByTheEvenOddRule) {
  std::vector<Vec2> pentagram;
  for (int k = 0; k < 5; ++k) {
    const double a = 0.5 * std::numbers::pi + 4.0 * std::numbers::pi * k / 5.0;
    pentagram.push_back(Vec2(std::cos(a), std::sin(a)));
  }
  const Obstacle o = Obstacle::polygon(pentagram, 0.0);
  EXPECT_GT(obstacleGap(o, Vec2(0.0, 0.0), nullptr), 0.0);  // the pentagon in the middle
  EXPECT_LT(obstacleGap(o, Vec2(0.0, 0.7), nullptr), 0.0);  // a tip
  EXPECT_FALSE(insidePolygon(pentagram, Vec2(0.0, 0.0)));
  EXPECT_TRUE(insidePolygon(pentagram, Vec2(0.0, 0.7)));
}

TEST(PolygonObstacle, OnTheOutlineTheNormalIsTheEdgesOutwardNormal) {
  // A unit square, both orientations: at an edge's midpoint the gap is 0 and the normal
  // points out of the square.
  std::vector<Vec2> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int orientation = 0; orientation < 2; ++orientation) {
    const Obstacle o = Obstacle::polygon(square, 0.0);
    Vec2 n;
    EXPECT_EQ(obstacleGap(o, Vec2(0.5, 0.0), &n), 0.0);
    EXPECT_NEAR((n - Vec2(0.0, -1.0)).norm(), 0.0, 1e-15);
    EXPECT_EQ(obstacleGap(o, Vec2(1.0, 0.25), &n), 0.0);
    EXPECT_NEAR((n - Vec2(1.0, 0.0)).norm(), 0.0, 1e-15);
    std::reverse(square.begin(), square.end());
  }
  // The closing repeat of the first point is dropped.
  square.push_back(square.front());
  EXPECT_EQ(Obstacle::polygon(square, 0.0).points.size(), 4u);
}

TEST(PolygonObstacle, ProblemsAreNamed) {
  EXPECT_EQ(polygonProblem({{0, 0}, {1, 0}, {0, 1}}), "");
  EXPECT_NE(polygonProblem({{0, 0}, {1, 0}}), "");
  EXPECT_NE(polygonProblem({{0, 0}, {1, 1}, {2, 2}, {3, 3}}).find("no area"), std::string::npos);
  EXPECT_NE(polygonProblem({{0, 0}, {1, 0}, {0, NAN}}).find("finite"), std::string::npos);
  // A bow tie has zero signed area and is still a polygon (two triangles).
  EXPECT_EQ(polygonProblem({{-1, -1}, {1, 1}, {1, -1}, {-1, 1}}), "");
}

TEST(PolygonObstacle, SimplifiedOutlineStaysWithinTheTolerance) {
  // A wobbly closed outline, densely sampled (as the SVG reader gives it), simplified at a
  // sweep of tolerances: every input point within the tolerance of the result's edges (brute
  // force over all edges), the result's vertices are input points, and fewer of them.
  std::vector<Vec2> outline;
  constexpr int kPoints = 2000;
  for (int k = 0; k < kPoints; ++k) {
    const double a = 2.0 * std::numbers::pi * k / kPoints;
    const double r = 0.12 * (1.0 + 0.2 * std::sin(3.0 * a) + 0.05 * std::cos(11.0 * a));
    outline.push_back(r * Vec2(std::cos(a), std::sin(a)));
  }
  std::size_t previous = outline.size() + 1;
  for (const double tol : {1e-6, 1e-5, 1e-4, 1e-3}) {
    const std::vector<Vec2> s = simplifyClosedOutline(outline, tol);
    ASSERT_GE(s.size(), 3u);
    EXPECT_LT(s.size(), previous);
    previous = s.size();
    double worst = 0.0;
    for (const Vec2& p : outline) {
      double d = 1e300;
      for (std::size_t i = 0; i < s.size(); ++i) {
        const Vec2& a = s[i];
        const Vec2 ab = s[(i + 1) % s.size()] - a;
        const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
        d = std::min(d, (p - (a + t * ab)).norm());
      }
      worst = std::max(worst, d);
    }
    EXPECT_LE(worst, tol) << tol;
    for (const Vec2& v : s) EXPECT_NE(std::find(outline.begin(), outline.end(), v), outline.end());
  }
  // A circle of 0.12 m at 1e-4 m: chords of at most sqrt(8 x 1e-4 x 0.12) ~ 9.8 mm, so at
  // least 77 of them; the greedy chords end at input points (0.38 mm apart), ~80.
  std::vector<Vec2> circle;
  for (int k = 0; k < kPoints; ++k) {
    const double a = 2.0 * std::numbers::pi * k / kPoints;
    circle.push_back(0.12 * Vec2(std::cos(a), std::sin(a)));
  }
  const std::size_t n = simplifyClosedOutline(circle, 1e-4).size();
  EXPECT_GE(n, 77u);
  EXPECT_LE(n, 85u);
}

}  // namespace
}  // namespace sc
