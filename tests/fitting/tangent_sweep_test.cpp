// The tangent sweep against independent truths: lines and arcs against closed forms, clothoid
// positions against the element's own exact (Fresnel) evaluation, moments against a
// long-double reference quadrature, and each Gauss rule's accuracy promise across a sweep of
// interval sizes up to the largest it is used for.
#include "tangent_sweep.h"

#include <cmath>
#include <complex>
#include <random>

#include <gtest/gtest.h>

#include "reference_quadrature.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::fitting;
namespace {

using fitting::detail::Gauss;
using fitting::detail::Moments;
using Complex = std::complex<long double>;

// The rules are exact for polynomial integrands (a line's t u^k, k <= 2): rounding only, a few
// ulps of the O(1) sums.
constexpr double kPolynomialTol = 1e-14;
// tangent_quadrature.h promises a relative error below 1e-12 per interval for each rule up to
// its maxTau (the error bound c_n tau^(2n) is 1e-12 there); the integrals below are of unit
// size and span at most a few intervals.
constexpr double kRuleTol = 1e-12;
// That promise is about int t, the positions. The moments' integrands t u^k have larger
// higher derivatives (the 2n-th derivative of u^2 t gains 2n (2n - 1) / u^2 times the
// (2n - 2)-th of t): measured 2e-11 on moments of unit size. They feed the Jacobian, which
// needs far less (the solver's steps, not its optimum, depend on it).
constexpr double kMomentTol = 1e-10;
// The long-double references (closed forms, reference quadrature) and the Fresnel evaluation
// of ClothoidElement::position (~1e-15 relative, tests/geometry) are far more accurate than
// kRuleTol: the comparisons measure the sweep alone.

Vec2 toVec(const Complex& z) {
  return Vec2(static_cast<double>(z.real()), static_cast<double>(z.imag()));
}

// int_0^u t(s) s^k ds of an element by the long-double reference quadrature (64 panels of a
// 20-point rule: ~1e-19 for the integrands here).
Vec2 referenceMoment(const ClothoidElement& el, double u, int k) {
  const long double th = el.startAngle, c = el.curvature, dc = el.curvatureSlope;
  return toVec(test::integrate(
      [&](long double s) { return std::polar(1.0L, th + c * s + dc * s * s / 2) * std::pow(s, k); },
      0, u, 64));
}

TEST(TangentSweep, LineMomentsAreTheClosedForms) {
  const ClothoidElement line{Vec2(1.0, 2.0), 0.3, 0.0, 0.0, 2.0};
  const Vec2 t = line.tangent(0.0);
  for (double u : {0.01, 0.5, 1.3, 2.0}) {
    const Moments m = fitting::detail::tangentMoments(line, u);
    EXPECT_NEAR((m.t0 - u * t).norm(), 0.0, kPolynomialTol);
    EXPECT_NEAR((m.t1 - (u * u / 2.0) * t).norm(), 0.0, kPolynomialTol);
    EXPECT_NEAR((m.t2 - (u * u * u / 3.0) * t).norm(), 0.0, kPolynomialTol);
  }
}

TEST(TangentSweep, ArcMomentsAreTheClosedForms) {
  // kappa u up to 2.2 rad: the integration splits into intervals of tau <= 0.5.
  const double kappa = 1.3;
  const ClothoidElement arc{Vec2(0.0, 0.0), 0.4, kappa, 0.0, 1.7};
  for (double u : {0.05, 0.37, 1.0, 1.7}) {
    // int_0^u e^(i(theta0 + kappa s)) s^k ds, by parts.
    const Complex ik(0.0L, kappa), e0 = std::polar(1.0L, static_cast<long double>(arc.startAngle));
    const Complex eu = std::polar(1.0L, static_cast<long double>(kappa * u));
    const long double lu = u;
    const Complex i0 = (eu - 1.0L) / ik;
    const Complex i1 = lu * eu / ik - i0 / ik;
    const Complex i2 = lu * lu * eu / ik - 2.0L * i1 / ik;
    const Moments m = fitting::detail::tangentMoments(arc, u);
    EXPECT_NEAR((m.t0 - toVec(e0 * i0)).norm(), 0.0, kRuleTol) << "u = " << u;
    EXPECT_NEAR((m.t1 - toVec(e0 * i1)).norm(), 0.0, kMomentTol) << "u = " << u;
    EXPECT_NEAR((m.t2 - toVec(e0 * i2)).norm(), 0.0, kMomentTol) << "u = " << u;
  }
}

TEST(TangentSweep, ClothoidMomentsMatchTheReferenceQuadrature) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    const ClothoidElement el{Vec2(uni(rng), uni(rng)), 3.0 * uni(rng), 4.0 * uni(rng),
                             6.0 * uni(rng), 1.0 + 0.5 * uni(rng)};
    const double u = el.length * (0.5 + 0.5 * std::abs(uni(rng)));
    const Moments m = fitting::detail::tangentMoments(el, u);
    EXPECT_NEAR((m.t0 - referenceMoment(el, u, 0)).norm(), 0.0, kRuleTol) << "element " << i;
    EXPECT_NEAR((m.t1 - referenceMoment(el, u, 1)).norm(), 0.0, kMomentTol) << "element " << i;
    EXPECT_NEAR((m.t2 - referenceMoment(el, u, 2)).norm(), 0.0, kMomentTol) << "element " << i;
  }
}

// A sweep: the tangent carried from interval to interval over many consecutive stretches (as
// the fitter does between feet) stays on the element's exact position and tangent.
TEST(TangentSweep, ConsecutiveIntervalsFollowTheExactEvaluation) {
  const ClothoidElement el{Vec2(0.3, -0.2), 0.7, -2.0, 5.0, 1.2};
  constexpr int kStretches = 200;
  Vec2 t = el.tangent(0.0);
  Moments m;
  double worstPosition = 0.0, worstTangent = 0.0;
  for (int k = 0; k < kStretches; ++k) {
    const double a = el.length * k / kStretches, b = el.length * (k + 1) / kStretches;
    fitting::detail::integrateTangent<false>(el, a, b, t, m);
    worstPosition = std::max(worstPosition, (el.start + m.t0 - el.position(b)).norm());
    worstTangent = std::max(worstTangent, (t - el.tangent(b)).norm());
  }
  EXPECT_LT(worstPosition, kRuleTol);
  // Each small rotation leaves the tangent off unit length and direction by ~1e-16.
  constexpr double kDriftPerInterval = 1e-15;
  EXPECT_LT(worstTangent, kStretches * kDriftPerInterval);
}

// Each n-point rule at the top of its range, over intervals of several lengths h and three
// shapes: an arc (tau from the curvature alone), a clothoid whose curvature changes sign at
// the interval's middle (mostly from the slope) and one whose curvature rises from zero. Each
// is scaled to tau just below Gauss<N>::maxTau: the relative error of int t over the interval
// is then below 1e-12, as tangent_quadrature.h derives.
template <int N>
void expectRuleMeetsItsBound() {
  const double maxTau = (1.0 - 1e-9) * Gauss<N>::maxTau;  // inside the range despite rounding
  const double sn = Gauss<N>::slopeFactor;
  for (double h : {1e-3, 0.1, 1.0}) {
    // b = slope h^2: the centred shape has kappa h = b / 2, the rising one kappa h = b.
    const double rootCentred = -sn + std::sqrt(sn * sn + 2.0 * maxTau);
    const double rootRising = 0.5 * (-sn + std::sqrt(sn * sn + 4.0 * maxTau));
    const double centred = rootCentred * rootCentred / (h * h),
                 rising = rootRising * rootRising / (h * h);
    const ClothoidElement shapes[] = {{Vec2(0, 0), 0.2, maxTau / h, 0.0, h},
                                      {Vec2(0, 0), 0.2, -0.5 * centred * h, centred, h},
                                      {Vec2(0, 0), 0.2, 0.0, rising, h}};
    for (const ClothoidElement& el : shapes) {
      ASSERT_TRUE(fitting::detail::gaussFits<N>(fitting::detail::intervalSize(el, 0.0, h)))
          << "h = " << h;
      Vec2 t = el.tangent(0.0);
      Moments m;
      fitting::detail::gaussInterval<N, false>(el, 0.0, h, t, m);
      EXPECT_LT((m.t0 - referenceMoment(el, h, 0)).norm() / h, kRuleTol)
          << N << " points, h = " << h << ", slope " << el.curvatureSlope;
    }
  }
}

TEST(TangentSweep, EachRuleMeetsItsBoundUpToItsMaxTau) {
  expectRuleMeetsItsBound<2>();
  expectRuleMeetsItsBound<3>();
  expectRuleMeetsItsBound<4>();
  expectRuleMeetsItsBound<5>();
}

TEST(TangentSweep, ElementMomentsAreTheWholeElements) {
  const AngleBasisCurve clothoid(CurveModel::Clothoid, Vec2(0, 0), 0.3, {0.4, 0.7, 0.5},
                                 {1.0, -2.0, 0.5, 3.0});
  const std::vector<Moments> full = fitting::detail::elementMoments(clothoid);
  ASSERT_EQ(full.size(), 3u);
  for (std::size_t e = 0; e < full.size(); ++e) {
    const ClothoidElement& el = clothoid.element(e);
    EXPECT_NEAR((el.start + full[e].t0 - clothoid.nodePositions()[e + 1]).norm(), 0.0, kRuleTol);
    EXPECT_NEAR((full[e].t2 - referenceMoment(el, el.length, 2)).norm(), 0.0, kMomentTol);
  }
  // A polyline's Jacobian uses no moments: they are left zero.
  const AngleBasisCurve polyline(CurveModel::Polyline, Vec2(0, 0), 0.3, {0.4, 0.7}, {0.5});
  for (const Moments& m : fitting::detail::elementMoments(polyline))
    EXPECT_EQ(m.t0.norm() + m.t1.norm() + m.t2.norm(), 0.0);
}

}  // namespace
}  // namespace sc
