// The project's Gauss-Legendre table against an independent long-double computation (Newton
// on the Legendre polynomial, tests/support/reference_quadrature.h), and the properties that
// define the rules: exact for polynomials of degree < 2n, weights summing to 1, symmetry.
#include "superclothoid/geometry/gauss_legendre.h"

#include <cmath>

#include <gtest/gtest.h>

#include "reference_quadrature.h"

namespace sc {
using namespace sc::geometry;
namespace {

// The table is correctly rounded and the long-double reference is good to ~1e-19: they agree
// to half an ulp of the double plus the reference's error, under one ulp.
double ulp(double x) { return std::nextafter(x, 2.0 * x + 1.0) - x; }

TEST(GaussLegendre, MatchesTheLongDoubleReference) {
  for (int n = 1; n <= kMaxGaussLegendrePoints; ++n) {
    const GaussLegendreRule rule = gaussLegendre(n);
    ASSERT_EQ(rule.points(), n);
    const test::GaussRule reference = test::gaussLegendre(n);
    for (int g = 0; g < n; ++g) {
      const long double x = reference.nodes[static_cast<std::size_t>(g)];
      const long double w = reference.weights[static_cast<std::size_t>(g)];
      EXPECT_LE(std::abs(static_cast<long double>(rule.nodes[g]) - x), ulp(rule.nodes[g]))
          << n << " points, node " << g;
      EXPECT_LE(std::abs(static_cast<long double>(rule.weights[g]) - w), ulp(rule.weights[g]))
          << n << " points, weight " << g;
    }
  }
}

// sum_g w_g x_g^k = 1 / (k + 1) for k < 2n: rounding of n terms of size <= 1.
constexpr double kExactnessTol = 1e-15;

TEST(GaussLegendre, IntegratesPolynomialsOfDegreeBelow2nExactly) {
  for (int n = 1; n <= kMaxGaussLegendrePoints; ++n) {
    const GaussLegendreRule rule = gaussLegendre(n);
    for (int k = 0; k < 2 * n; ++k) {
      double sum = 0.0;
      for (int g = 0; g < n; ++g) sum += rule.weights[g] * std::pow(rule.nodes[g], k);
      EXPECT_NEAR(sum, 1.0 / (k + 1), kExactnessTol) << n << " points, x^" << k;
    }
    // Not for degree 2n: the error (n!)^4 / ((2n + 1) ((2n)!)^2) on x^(2n) stands above
    // rounding up to n = 8 (3.5e-10 there).
    if (n <= 8) {
      double sum = 0.0;
      for (int g = 0; g < n; ++g) sum += rule.weights[g] * std::pow(rule.nodes[g], 2 * n);
      EXPECT_GT(std::abs(sum - 1.0 / (2 * n + 1)), 1e3 * kExactnessTol) << n << " points";
    }
  }
}

TEST(GaussLegendre, NodesAreSymmetricAndAscending) {
  for (int n = 1; n <= kMaxGaussLegendrePoints; ++n) {
    const GaussLegendreRule rule = gaussLegendre(n);
    for (int g = 0; g < n; ++g) {
      EXPECT_GT(rule.nodes[g], 0.0);
      EXPECT_LT(rule.nodes[g], 1.0);
      if (g > 0) {
        EXPECT_GT(rule.nodes[g], rule.nodes[g - 1]);
      }
      // x and 1 - x are each correctly rounded, and so is their sum: 1 to about an ulp of 1.
      constexpr double kSymmetryTol = 2.3e-16;
      EXPECT_NEAR(rule.nodes[g] + rule.nodes[n - 1 - g], 1.0, kSymmetryTol);
      EXPECT_EQ(rule.weights[g], rule.weights[n - 1 - g]);
    }
  }
}

TEST(GaussLegendre, FixedSizeRulesAreTheTable) {
  const GaussLegendreRule five = gaussLegendre(5);
  for (int g = 0; g < 5; ++g) {
    EXPECT_EQ(GaussLegendre<5>::nodes[g], five.nodes[g]);
    EXPECT_EQ(GaussLegendre<5>::weights[g], five.weights[g]);
  }
  static_assert(GaussLegendre<1>::nodes[0] == 0.5 && GaussLegendre<1>::weights[0] == 1.0);
}

}  // namespace
}  // namespace sc
