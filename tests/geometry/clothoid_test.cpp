#include "superclothoid/geometry/clothoid.h"

#include <cmath>
#include <complex>
#include <random>

#include <gtest/gtest.h>

#include "reference_quadrature.h"

namespace sc {
using namespace sc::geometry;
namespace {

// Positions are sums of O(length) terms computed to ~1e-15 relative.
constexpr double kPositionTol = 1e-12;

Vec2 referencePosition(const ClothoidElement& el, double u) {
  const long double th = el.startAngle, k = el.curvature, dk = el.curvatureSlope;
  const auto value = test::integrate(
      [&](long double s) { return std::polar(1.0L, th + k * s + dk * s * s / 2); }, 0, u, 64);
  return el.start + Vec2(double(value.real()), double(value.imag()));
}

TEST(ClothoidElement, PositionMatchesQuadrature) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    ClothoidElement el{Vec2(uni(rng), uni(rng)), 3 * uni(rng), 4 * uni(rng), 6 * uni(rng),
                       1.5 + uni(rng)};
    for (double f : {0.0, 0.25, 0.5, 1.0}) {
      const double u = f * el.length;
      const Vec2 p = el.position(u);
      const Vec2 ref = referencePosition(el, u);
      EXPECT_NEAR(p.x(), ref.x(), kPositionTol);
      EXPECT_NEAR(p.y(), ref.y(), kPositionTol);
    }
  }
}

TEST(ClothoidElement, ArcAndSegmentAreExact) {
  // Arc of radius 2 starting at the origin heading +x, turning left: centre (0, 2).
  const ClothoidElement arc{Vec2(0, 0), 0.0, 0.5, 0.0, 3.0};
  for (double u : {0.0, 0.7, 1.9, 3.0, 6.2}) {
    const Vec2 p = arc.position(u);
    EXPECT_NEAR(p.x(), 2 * std::sin(u / 2), 1e-15);
    EXPECT_NEAR(p.y(), 2 - 2 * std::cos(u / 2), 1e-15);
  }
  const ClothoidElement segment{Vec2(1, 2), 0.4, 0.0, 0.0, 5.0};
  const Vec2 end = segment.end();
  EXPECT_NEAR(end.x(), 1 + 5 * std::cos(0.4), 1e-15);
  EXPECT_NEAR(end.y(), 2 + 5 * std::sin(0.4), 1e-15);
  EXPECT_DOUBLE_EQ(arc.curvatureAt(2.0), 0.5);
  EXPECT_DOUBLE_EQ(segment.angle(3.0), 0.4);
}

TEST(ClothoidElement, TinyCurvatureSlopeIsAccurate) {
  // Nearly equal nodal curvatures: the case where differences of Fresnel integrals fail.
  const ClothoidElement el{Vec2(0, 0), 0.2, 0.3, 1e-11, 10.0};
  const Vec2 p = el.position(10.0);
  const Vec2 ref = referencePosition(el, 10.0);
  EXPECT_NEAR(p.x(), ref.x(), kPositionTol * 10);
  EXPECT_NEAR(p.y(), ref.y(), kPositionTol * 10);
}

}  // namespace
}  // namespace sc
