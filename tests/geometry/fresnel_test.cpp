#include "superclothoid/geometry/fresnel.h"

#include <cmath>
#include <complex>
#include <vector>

#include <gtest/gtest.h>

#include "reference_quadrature.h"

namespace sc {
using namespace sc::geometry;
namespace {

using test::integrate;
using LComplex = std::complex<long double>;
constexpr long double kPiL = 3.141592653589793238462643383279502884L;

// The promise of fresnel.h: absolute error <= 1e-14 for C and S.
constexpr double kFresnelAbsTol = 1e-14;
// fresnel.h: |dX| + |dY| <= 1e-13 max(|X| + |Y|, 1 / (1 + |b| + sqrt|a|)) (docs/DESIGN.md).
constexpr double kGeneralizedTol = 1e-13;

// Reference C + iS: long-double quadrature with panels over which the phase pi t^2/2 turns
// by at most ~1 rad (20-point rule: error far below 1e-18).
LComplex referenceFresnelQuadrature(long double x) {
  const long panels = 8 + static_cast<long>(kPiL * x * x / 2);
  return integrate([](long double t) { return std::polar(1.0L, kPiL * t * t / 2); }, 0, x, panels);
}

// Reference for large x: the asymptotic expansion (Abramowitz & Stegun 7.3.9-7.3.10, 7.3.27)
// C = 1/2 + f sin(pi x^2/2) - g cos(pi x^2/2), S = 1/2 - f cos - g sin, in long double.
LComplex referenceFresnelAsymptotic(long double x) {
  const long double z = kPiL * x * x;  // pi x^2
  const long double inv = 1 / (z * z);
  long double f = 0, g = 0, tf = 1, tg = 1;
  for (int n = 0; n < 12; ++n) {
    f += tf;
    g += tg;
    tf *= -(4 * n + 1) * (4 * n + 3) * inv;
    tg *= -(4 * n + 3) * (4 * n + 5) * inv;
  }
  f /= kPiL * x;
  g /= kPiL * z * x;
  // x^2 mod 4 from the error-free split x^2 = p + pe (long double alone keeps only ~24
  // fractional bits of x^2 at x ~ 1e6).
  const double xd = double(x), p = xd * xd, pe = std::fma(xd, xd, -p);
  const long double x2mod4 = std::fmod((long double)p, 4.0L) + (long double)pe;
  const long double phase = kPiL / 2 * x2mod4;
  const long double s = std::sin(phase), c = std::cos(phase);
  return {0.5L + f * s - g * c, 0.5L - f * c - g * s};
}

TEST(Fresnel, KnownValues) {
  // C(1), S(1) to 20 digits (Abramowitz & Stegun table 7.7 extended; mpmath fresnelc/s).
  const FresnelPair one = fresnel(1.0);
  EXPECT_NEAR(one.c, 0.77989340037682282947, kFresnelAbsTol);
  EXPECT_NEAR(one.s, 0.43825914739035476608, kFresnelAbsTol);
  EXPECT_EQ(fresnel(0.0).c, 0.0);
  EXPECT_EQ(fresnel(0.0).s, 0.0);
}

TEST(Fresnel, MatchesQuadratureOnFineGrid) {
  double worst = 0;
  for (double x = 0.0; x <= 12.0; x += 0.0137) {
    const FresnelPair f = fresnel(x);
    const LComplex ref = referenceFresnelQuadrature(x);
    worst =
        std::max({worst, std::abs(f.c - double(ref.real())), std::abs(f.s - double(ref.imag()))});
  }
  EXPECT_LE(worst, kFresnelAbsTol);
}

TEST(Fresnel, MatchesQuadratureAroundTheSeriesSwitch) {
  for (double x : {1.4999999, 1.5, 1.5000001, 1e-300, 1e-8, 0.5, 2.0, 3.0, 4.0}) {
    const FresnelPair f = fresnel(x);
    const LComplex ref = referenceFresnelQuadrature(x);
    EXPECT_NEAR(f.c, double(ref.real()), kFresnelAbsTol) << "x = " << x;
    EXPECT_NEAR(f.s, double(ref.imag()), kFresnelAbsTol) << "x = " << x;
  }
}

TEST(Fresnel, MatchesAsymptoticExpansionForLargeArguments) {
  // Includes arguments whose phase pi x^2 / 2 is far beyond 2^53: the exact x^2 mod 4
  // reduction is what keeps the absolute error at 1e-14 there.
  for (double x : {20.0, 33.3, 101.7, 1e3 + 0.1, 12345.678, 1e6 + 0.37, 3.3e7, 1e9 + 0.5}) {
    const FresnelPair f = fresnel(x);
    const LComplex ref = referenceFresnelAsymptotic(x);
    EXPECT_NEAR(f.c, double(ref.real()), kFresnelAbsTol) << "x = " << x;
    EXPECT_NEAR(f.s, double(ref.imag()), kFresnelAbsTol) << "x = " << x;
  }
  EXPECT_NEAR(fresnel(1e200).c, 0.5, kFresnelAbsTol);
  EXPECT_NEAR(fresnel(-1e200).s, -0.5, kFresnelAbsTol);
}

TEST(Fresnel, IsOdd) {
  for (double x : {0.3, 1.7, 9.1, 1e5}) {
    EXPECT_EQ(fresnel(-x).c, -fresnel(x).c);
    EXPECT_EQ(fresnel(-x).s, -fresnel(x).s);
  }
}

LComplex referenceGeneralized(double a, double b, double c) {
  // Panels over which the phase a t^2/2 + b t turns by at most ~2 rad.
  const long panels = 2 + static_cast<long>((std::abs(a) + std::abs(b)) / 2);
  const long double al = a, bl = b, cl = c;
  return integrate([&](long double t) { return std::polar(1.0L, al * t * t / 2 + bl * t + cl); }, 0,
                   1, panels);
}

TEST(GeneralizedFresnel, SweepOverSlopesAndCurvatures) {
  const std::vector<double> magnitudes = {0, 1e-12, 1e-8, 1e-4, 1e-2, 0.5, 1, 10, 100, 1e4};
  std::vector<double> values;
  for (double m : magnitudes) {
    values.push_back(m);
    if (m != 0) values.push_back(-m);
  }
  const double phases[] = {0.0, 0.3, 1.5707963267948966, -2.0};
  double worstRatio = 0;
  for (double a : values) {
    for (double b : values) {
      for (double c : phases) {
        const FresnelPair f = generalizedFresnel(a, b, c);
        const LComplex ref = referenceGeneralized(a, b, c);
        const double err = std::abs(f.c - double(ref.real())) + std::abs(f.s - double(ref.imag()));
        const double scale = std::max(double(std::abs(ref.real()) + std::abs(ref.imag())),
                                      1.0 / (1.0 + std::abs(b) + std::sqrt(std::abs(a))));
        worstRatio = std::max(worstRatio, err / scale);
        EXPECT_LE(err, kGeneralizedTol * scale)
            << "a = " << a << ", b = " << b << ", c = " << c << ": X = " << f.c << ", Y = " << f.s
            << ", reference " << double(ref.real()) << ", " << double(ref.imag());
      }
    }
  }
  RecordProperty("worst_relative_error", std::to_string(worstRatio));
}

TEST(GeneralizedFresnel, ContinuousAcrossTheSeriesSwitch) {
  // Both sides of |a| = 1e-2 against the reference, for several b.
  for (double a : {0.0099999999, 0.01, 0.0100000001, -0.01, 0.02, 0.005}) {
    for (double b : {-7.0, -0.3, 0.0, 0.2, 3.0, 4.7, 12.0, 30.0}) {
      const FresnelPair f = generalizedFresnel(a, b, 0.4);
      const LComplex ref = referenceGeneralized(a, b, 0.4);
      const double err = std::abs(f.c - double(ref.real())) + std::abs(f.s - double(ref.imag()));
      const double scale = std::max(double(std::abs(ref)), 1.0 / (1.0 + std::abs(b)));
      EXPECT_LE(err, kGeneralizedTol * scale) << "a = " << a << ", b = " << b;
    }
  }
}

TEST(GeneralizedFresnel, ReducesToStandardFresnel) {
  // X(pi, 0, 0) = C(1), Y(pi, 0, 0) = S(1).
  const FresnelPair g = generalizedFresnel(3.141592653589793, 0.0, 0.0);
  const FresnelPair f = fresnel(1.0);
  EXPECT_NEAR(g.c, f.c, 1e-15);
  EXPECT_NEAR(g.s, f.s, 1e-15);
  // Straight segment and arc limits in closed form.
  EXPECT_NEAR(generalizedFresnel(0, 0, 0.7).c, std::cos(0.7), 1e-16);
  EXPECT_NEAR(generalizedFresnel(0, 2.0, 0).s, (1 - std::cos(2.0)) / 2.0, 1e-16);
}

}  // namespace
}  // namespace sc
