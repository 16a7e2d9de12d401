#pragma once
// Gauss-Legendre rules for the tangent of a clothoid, t(u) = (cos theta(u), sin theta(u)) with
// theta quadratic in u, and the rotations between their nodes: integrals of t (positions) and
// of t u^k (the Jacobian moments) without a libm call inside an interval.

#include <cmath>

#include "superclothoid/geometry/gauss_legendre.h"

namespace sc::fitting::detail {
using namespace sc::geometry;

// Gauss-Legendre rules on [0, 1] (the project's table, gauss_legendre.h) for the tangent
// integrals int t(u) u^k du (k <= 2). On an interval of length h where |curvature| <= kappa
// and the curvature slope is kappa', the n-point rule's relative error on t = exp(i theta) is below c_n tau^(2n), with
// c_n = (n!)^4 / ((2n + 1) ((2n)!)^3) (c_2 = 2.3e-4, c_3 = 5.0e-7, c_4 = 5.6e-10,
// c_5 = 3.9e-13) and tau = (kappa + s_n sqrt|kappa'|) h: h^(2n) times the 2n-th derivative
// of exp(i theta) is at most tau^(2n), (kappa h)^(2n) from the linear part of the angle,
// (2n - 1)!! (kappa' h^2)^n from its quadratic part, which s_n = ((2n - 1)!!)^(1/(2n))
// covers (Gauss<n>::slopeFactor), and the mixed terms. Each rule is used up to the tau where
// that bound is 1e-12 (Gauss<n>::maxTau; the 5-point rule to 0.5, 4e-16): the cheapest rule
// accurate to 1e-12 integrates an interval (gaussFits; the fitter's positions then carry
// ~1e-12 of the stroke length, 1e-9 px); a longer interval is split.
template <int Nodes>
struct Gauss;
template <>
struct Gauss<2> : GaussLegendre<2> {
  static constexpr double maxTau = 8e-3;
  static constexpr double slopeFactor = 1.32;
};
template <>
struct Gauss<3> : GaussLegendre<3> {
  static constexpr double maxTau = 0.089;
  static constexpr double slopeFactor = 1.58;
};
template <>
struct Gauss<4> : GaussLegendre<4> {
  static constexpr double maxTau = 0.44;
  static constexpr double slopeFactor = 1.79;
};
template <>
struct Gauss<5> : GaussLegendre<5> {
  static constexpr double maxTau = 0.5;
  static constexpr double slopeFactor = 1.99;
};

// An interval as the rules see it: both parts of tau (above) without the factor s_n.
struct IntervalSize {
  double kappaH = 0.0;      // the largest |curvature| on the interval times its length
  double rootSlopeH = 0.0;  // sqrt|curvature slope| times its length
  // The 5-point rule's tau: an interval needs ceil(tau / 0.5) pieces.
  double tau() const { return kappaH + Gauss<5>::slopeFactor * rootSlopeH; }
  IntervalSize scaled(double f) const { return {kappaH * f, rootSlopeH * f}; }
};

// Whether the Nodes-point rule is accurate on the interval.
template <int Nodes>
inline bool gaussFits(const IntervalSize& size) {
  return size.kappaH + Gauss<Nodes>::slopeFactor * size.rootSlopeH <= Gauss<Nodes>::maxTau;
}

// (cos x, sin x) for |x| <= Gauss<Nodes>::maxTau (the angle offsets within an interval are
// below its tau) by their Taylor series, cut where the
// first omitted term is below 2e-13 (|x| <= 0.5: x^15 / 15!, x^16 / 16!; 0.44: x^13 / 13!,
// x^12 / 12!; 0.089: x^9 / 9!, x^10 / 10!; 8e-3: x^7 / 7!, x^6 / 6!): the angle offsets of
// Gauss nodes from the start of an interval, so that an interval costs no libm call.
template <int Nodes>
inline void smallAngleUnit(double x, double& cs, double& sn) {
  const double x2 = x * x;
  if constexpr (Nodes == 2) {
    cs = 1.0 + x2 * (-0.5 + x2 * (1.0 / 24.0));
    sn = x * (1.0 + x2 * (-1.0 / 6.0 + x2 * (1.0 / 120.0)));
  } else if constexpr (Nodes == 3) {
    cs = 1.0 + x2 * (-0.5 + x2 * (1.0 / 24.0 + x2 * (-1.0 / 720.0 + x2 * (1.0 / 40320.0))));
    sn = x * (1.0 + x2 * (-1.0 / 6.0 + x2 * (1.0 / 120.0 + x2 * (-1.0 / 5040.0))));
  } else if constexpr (Nodes == 4) {
    cs = 1.0 +
         x2 * (-0.5 + x2 * (1.0 / 24.0 +
                            x2 * (-1.0 / 720.0 + x2 * (1.0 / 40320.0 + x2 * (-1.0 / 3628800.0)))));
    sn = x * (1.0 +
              x2 * (-1.0 / 6.0 +
                    x2 * (1.0 / 120.0 + x2 * (-1.0 / 5040.0 +
                                              x2 * (1.0 / 362880.0 + x2 * (-1.0 / 39916800.0))))));
  } else {
    sn = x * (1.0 + x2 * (-1.0 / 6.0 +
                          x2 * (1.0 / 120.0 +
                                x2 * (-1.0 / 5040.0 +
                                      x2 * (1.0 / 362880.0 + x2 * (-1.0 / 39916800.0 +
                                                                   x2 * (1.0 / 6227020800.0)))))));
    cs = 1.0 +
         x2 * (-0.5 +
               x2 * (1.0 / 24.0 +
                     x2 * (-1.0 / 720.0 +
                           x2 * (1.0 / 40320.0 +
                                 x2 * (-1.0 / 3628800.0 +
                                       x2 * (1.0 / 479001600.0 + x2 * (-1.0 / 87178291200.0)))))));
  }
}

}  // namespace sc::fitting::detail
