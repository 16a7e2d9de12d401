#pragma once
// The tangent sweep: integrals of the unit tangent t(u) = (cos theta(u), sin theta(u)) of a
// clothoid element and its moments int t u^k du (k = 0, 1, 2), by the Gauss rules of
// tangent_quadrature.h on short intervals. Positions are r(u) = r(0) + int_0^u t; the
// moments are what the curve Jacobian needs (curve_jacobian.h). The fitted points are in order
// along the curve, so the positions and moments at every foot are accumulated in one sweep of
// short intervals, with no libm call inside an element.

#include <algorithm>
#include <cmath>
#include <vector>

#include "superclothoid/geometry/curve.h"
#include "tangent_quadrature.h"

namespace sc::fitting::detail {
using namespace sc::geometry;

constexpr double kMaxTauPerInterval = Gauss<5>::maxTau;

struct Moments {
  Vec2 t0{0, 0}, t1{0, 0}, t2{0, 0};  // int_0^u t(u') u'^k du'
  Moments& operator+=(const Moments& o) {
    t0 += o.t0;
    t1 += o.t1;
    t2 += o.t2;
    return *this;
  }
};

// One interval [x0, x0 + h] of element `el` (h of either sign) by the Nodes-point rule:
// m += int t u^k du (k = 0 only unless `moments`); `t` is the unit tangent at x0 on entry and
// at x0 + h on exit, carried by a small rotation (~1e-16 of drift per interval). The angle
// offsets are taken from x0 (d (kappa(x0) + kappa' d / 2), no cancellation against the
// absolute angle). Scalar arithmetic: 2-vector temporaries here cost store-forwarding stalls.
template <int Nodes, bool moments>
inline void gaussInterval(const ClothoidElement& el, double x0, double h, Vec2& t, Moments& m) {
  const double k0 = el.curvatureAt(x0);
  const double halfSlope = 0.5 * el.curvatureSlope;
  const double tx = t.x(), ty = t.y();
  double s0x = 0.0, s0y = 0.0, s1x = 0.0, s1y = 0.0, s2x = 0.0, s2y = 0.0;
  for (int g = 0; g < Nodes; ++g) {
    const double d = Gauss<Nodes>::nodes[g] * h;
    const double w = Gauss<Nodes>::weights[g] * h;
    double c, sn;
    smallAngleUnit<Nodes>(d * (k0 + halfSlope * d), c, sn);
    const double gx = tx * c - ty * sn, gy = ty * c + tx * sn;
    s0x += w * gx;
    s0y += w * gy;
    if constexpr (moments) {
      const double wx = w * (x0 + d);
      s1x += wx * gx;
      s1y += wx * gy;
      const double wxx = wx * (x0 + d);
      s2x += wxx * gx;
      s2y += wxx * gy;
    }
  }
  m.t0 += Vec2(s0x, s0y);
  if constexpr (moments) {
    m.t1 += Vec2(s1x, s1y);
    m.t2 += Vec2(s2x, s2y);
  }
  double c, sn;
  smallAngleUnit<Nodes>(h * (k0 + halfSlope * h), c, sn);
  t = Vec2(tx * c - ty * sn, ty * c + tx * sn);
}

// The size of the stretch between local abscissae a and b (either order) of `el`.
inline IntervalSize intervalSize(const ClothoidElement& el, double a, double b) {
  const double h = std::abs(b - a);
  return {std::max(std::abs(el.curvatureAt(a)), std::abs(el.curvatureAt(b))) * h,
          std::sqrt(std::abs(el.curvatureSlope)) * h};
}

// The same with the cheapest rule accurate on the interval (the 5-point rule when none of the
// others fits, which needs size.tau() <= 0.5).
template <bool moments>
inline void tangentInterval(const ClothoidElement& el, double x0, double h,
                            const IntervalSize& size, Vec2& t, Moments& m) {
  if (gaussFits<2>(size)) gaussInterval<2, moments>(el, x0, h, t, m);
  else if (gaussFits<3>(size)) gaussInterval<3, moments>(el, x0, h, t, m);
  else if (gaussFits<4>(size)) gaussInterval<4, moments>(el, x0, h, t, m);
  else gaussInterval<5, moments>(el, x0, h, t, m);
}

// m += int_a^b t(u) u^k du (k = 0, 1, 2; only k = 0 unless `moments`) on element `el`,
// a <= b in local abscissa; `t` is the unit tangent at a on entry and at b on exit.
constexpr int kMaxPieces = 4096;
// The largest tau of an element for integrateTangent to be accurate (an element that
// turns by ~2000 rad): a trial curve with a larger one (a wild step can make an element turn
// by 1e12 rad: found by the fuzzer) is not evaluated.
constexpr double kMaxElementTau = kMaxPieces * kMaxTauPerInterval;

template <bool moments>
void integrateTangent(const ClothoidElement& el, double a, double b, Vec2& t, Moments& m) {
  if (!(b > a)) return;
  const IntervalSize size = intervalSize(el, a, b);
  const double tau = size.tau();
  if (tau <= kMaxTauPerInterval) {  // one interval: the common case between consecutive feet
    tangentInterval<moments>(el, a, b - a, size, t, m);
    return;
  }
  // Clamped in floating point (tangentMoments of a foot of a wild curve).
  const double wanted = std::ceil(tau / kMaxTauPerInterval);
  const int pieces =
      wanted >= 1.0 ? (wanted < kMaxPieces ? static_cast<int>(wanted) : kMaxPieces) : 1;
  const double h = (b - a) / pieces;
  for (int p = 0; p < pieces; ++p) {
    const double x0 = a + p * h;
    tangentInterval<moments>(el, x0, p + 1 == pieces ? b - x0 : h, size.scaled(1.0 / pieces), t, m);
  }
}

// The moments of `el` from its start to local abscissa u.
Moments tangentMoments(const ClothoidElement& el, double u);

// The moments of every whole element of `curve` (all zero for a polyline, whose Jacobian does
// not use them).
std::vector<Moments> elementMoments(const AngleBasisCurve& curve);

}  // namespace sc::fitting::detail
