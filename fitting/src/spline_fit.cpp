// The least-squares spline fit: segmentation of the tangent-angle profile (initial guess) and
// the least-squares problem over (r0, theta0, c, log l) with point-to-curve residuals, solved
// by Levenberg-Marquardt (Ceres' TinySolver, see SolverAdapter).
//
// Residuals. For a fitted point P with foot s (the nearest curve point, re-projected by Newton
// at every evaluation, warm-started from the previous one) the residual is the signed normal
// distance n(s) . (r(s) - P). Because s minimizes |r(s) - P|, its derivative with respect to
// any curve parameter p is n . dr/dp at fixed s (the envelope theorem; the tangential part of
// a moving foot drops out), which is the "tangent distance" Gauss-Newton model of curve
// fitting. The two ends of the stroke are tied to the curve's ends with 2D residuals
// r(0) - P_0 and r(L) - P_last; an interior point whose foot is clamped at an end has the
// distance |r - P| as residual. One row per interior point, two per end.
//
// Cost of an evaluation. The curve points at the warm feet (and their tangent moments) come
// from one sweep along the curve; a warm foot then converges in one Newton move, taken by the
// same Gauss rules (no Fresnel evaluation, no libm call inside an element). The Jacobian call
// at the parameters of the accepted candidate reuses the candidate's curve and feet.
//
// Jacobians are analytic. dr/d(c, theta0, r0) is the column formula of DESIGN.md section 4,
// int_0^s n G_j ds', evaluated from three tangent moments int t u^k du (k = 0, 1, 2) per
// element and per point, the same quantity as AngleBasisCurve::positionJacobian (the tests
// compare them). The moments at all feet come from the same sweep: Gauss rules of 2-5 nodes on
// the short intervals between consecutive feet (tangent_quadrature.h).
// Lengths are parameterized as l_e = exp(v_e), so they stay positive; dr/dl_e is taken at a
// fixed local abscissa of the point's element (any parametrization gives the same normal
// component): for a later element it is the end tangent of element e, the change of its shape,
// and the rotation of everything after it by d theta_end / d l_e; within element e it is the
// change of the curvature slope (k_e+1 - k_e) / l_e.
//
// Closed strokes: the clothoid's last nodal curvature is the first one (one parameter), and
// the position and angle closure are penalty residuals during the solve, then made exact
// (to ~1e-13) by a minimum-norm Newton projection onto r(L) = r0, theta(L) = theta0 + 2 pi k.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>

#include <Eigen/Dense>
#include <ceres/tiny_solver.h>

#include "fit_internal.h"
#include "tangent_quadrature.h"

namespace sc::fit_detail {
namespace {

constexpr double kMaxTauPerInterval = Gauss<5>::maxTau;
// Weight of the closure penalty residuals relative to a point residual (normalized units).
constexpr double kClosureWeight = 10.0;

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
inline void tangentInterval(const ClothoidElement& el, double x0, double h, const IntervalSize& size,
                            Vec2& t, Moments& m) {
  if (gaussFits<2>(size)) gaussInterval<2, moments>(el, x0, h, t, m);
  else if (gaussFits<3>(size)) gaussInterval<3, moments>(el, x0, h, t, m);
  else if (gaussFits<4>(size)) gaussInterval<4, moments>(el, x0, h, t, m);
  else gaussInterval<5, moments>(el, x0, h, t, m);
}

// m += int_a^b t(u) u^k du (k = 0, 1, 2; only k = 0 unless `moments`) on element `el`,
// a <= b in local abscissa; `t` is the unit tangent at a on entry and at b on exit. The
// fitted points are in order along the curve, so the moments (and positions) at every foot
// are accumulated in one sweep of short intervals (no libm call inside an element).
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
  const int pieces = wanted >= 1.0 ? (wanted < kMaxPieces ? static_cast<int>(wanted) : kMaxPieces) : 1;
  const double h = (b - a) / pieces;
  for (int p = 0; p < pieces; ++p) {
    const double x0 = a + p * h;
    tangentInterval<moments>(el, x0, p + 1 == pieces ? b - x0 : h, size.scaled(1.0 / pieces), t, m);
  }
}

Moments tangentMoments(const ClothoidElement& el, double u) {
  Moments m;
  Vec2 t = el.tangent(0.0);
  integrateTangent<true>(el, 0.0, u, t, m);
  return m;
}

// Sorts `order` by `less` by insertion: the feet are nearly in order from one evaluation to
// the next (re-projection keeps the previous order), so this is linear in practice.
template <class Less>
void sortNearlySorted(std::vector<std::size_t>& order, Less less) {
  for (std::size_t k = 1; k < order.size(); ++k) {
    const std::size_t v = order[k];
    std::size_t j = k;
    while (j > 0 && less(v, order[j - 1])) {
      order[j] = order[j - 1];
      --j;
    }
    order[j] = v;
  }
}

// A point of the curve: element, local abscissa, position and unit tangent.
struct CurvePoint {
  std::size_t element = 0;
  double u = 0.0;
  Vec2 r{0, 0};
  Vec2 t{1, 0};
  bool clamped = false;  // at an end of the curve because the projection was clamped there
  double s(const AngleBasisCurve& c) const { return c.nodeAbscissae()[element] + u; }
};

CurvePoint pointAt(const AngleBasisCurve& curve, double s) {
  CurvePoint q;
  const double total = curve.length();
  if (s >= total) {
    q.element = curve.elementCount() - 1;
    q.u = curve.lengths()[q.element];
    q.r = curve.nodePositions().back();
  } else {
    q.element = curve.elementAt(std::max(s, 0.0));
    q.u = std::max(s, 0.0) - curve.nodeAbscissae()[q.element];
    q.r = q.u > 0.0 ? curve.element(q.element).position(q.u) : curve.element(q.element).start;
  }
  q.t = curve.element(q.element).tangent(q.u);
  return q;
}

// Per-curve data shared by all point Jacobians.
class CurveJacobian {
 public:
  // full[e]: the tangent moments of the whole element e (unused for polylines).
  CurveJacobian(const AngleBasisCurve& curve, bool closed, const std::vector<Moments>& full)
      : curve_(curve), closed_(closed), full_(full) {
    // The element end tangents (start tangents for polylines) that every later point uses:
    // one sincos per element instead of one per element and point.
    const std::size_t n = curve.elementCount();
    tangents_.reserve(n);
    for (std::size_t e = 0; e < n; ++e) {
      const ClothoidElement& el = curve.element(e);
      tangents_.push_back(el.tangent(curve.model() == CurveModel::Polyline ? 0.0 : el.length));
    }
    // The columns of an element e before the point's own are affine in the point's position
    // r: a + b perp(r), for the element's first coordinate (the rising side of the previous
    // element, the falling side of this one, the rotation about the node of everything after
    // it) and for its log length (its end tangent, its change of shape, the rotation). The
    // constants a, b are the same for all points.
    if (curve.model() == CurveModel::Polyline) return;
    const auto& lengths = curve.lengths();
    const auto& k = curve.coordinates();
    const auto& nodes = curve.nodePositions();
    coordAffine_.resize(n);
    lengthAffine_.resize(n);
    for (std::size_t e = 0; e < n; ++e) {
      const double l = lengths[e];
      const Moments& f = full[e];
      if (curve.model() == CurveModel::Clothoid) {
        const double g = 0.5 * ((e > 0 ? lengths[e - 1] : 0.0) + l);
        Vec2 a = perp(base(e) * f.t0 + f.t1 - f.t2 / (2.0 * l)) - g * perp(nodes[e + 1]);
        if (e > 0) a += riseFull(e - 1);
        coordAffine_[e] = {a, g};
        const double mean = 0.5 * (k[e] + k[e + 1]);
        const Vec2 d = tangents_[e] - ((k[e + 1] - k[e]) / (2.0 * l * l)) * perp(f.t2) - mean * perp(nodes[e + 1]);
        lengthAffine_[e] = {l * d, l * mean};
      } else {
        coordAffine_[e] = {perp(f.t1) - l * perp(nodes[e + 1]), l};
        lengthAffine_[e] = {l * (tangents_[e] - k[e] * perp(nodes[e + 1])), l * k[e]};
      }
    }
  }

  std::size_t coordinateParams() const {
    const std::size_t m = curve_.coordinateCount();
    return (closed_ && curve_.model() == CurveModel::Clothoid) ? m - 1 : m;
  }
  std::size_t parameterCount() const { return 3 + coordinateParams() + curve_.elementCount(); }

  // dr/dp at (element e, local u) into jac (2 x P). r is the position there and `part` the
  // tangent moments of element e up to u.
  void position(std::size_t ep, double u, bool atEnd, const Vec2& r, const Moments& part,
                Eigen::Ref<Eigen::Matrix<double, 2, Eigen::Dynamic>> jac) const {
    const AngleBasisCurve& c = curve_;
    const std::size_t m = c.coordinateCount();
    const auto& lengths = c.lengths();
    const auto& k = c.coordinates();
    const auto& nodes = c.nodePositions();
    jac.setZero();
    jac(0, 0) = 1.0;
    jac(1, 1) = 1.0;
    jac.col(2) = perp(r - c.origin());
    const std::size_t coord0 = 3;
    const std::size_t len0 = 3 + coordinateParams();
    auto coordCol = [&](std::size_t j) -> Eigen::Index {
      if (closed_ && c.model() == CurveModel::Clothoid && j == m - 1) return coord0;  // c_N = c_0
      return static_cast<Eigen::Index>(coord0 + j);
    };
    const ClothoidElement& own = c.element(ep);

    switch (c.model()) {
      case CurveModel::Clothoid: {
        const Vec2 pr = perp(r);
        for (std::size_t j = 0; j < ep; ++j) jac.col(coordCol(j)) = coordAffine_[j].at(pr);
        // The point's own element: the falling side of its first node, the rising side of its
        // second (and the rising side of the previous element into the first).
        Vec2 first = perp(base(ep) * part.t0 + part.t1 - part.t2 / (2.0 * lengths[ep]));
        if (ep > 0) first += riseFull(ep - 1);
        jac.col(coordCol(ep)) = first;
        jac.col(coordCol(ep + 1)) += perp(part.t2 / (2.0 * lengths[ep]));  // c_N may be c_0
        for (std::size_t e = 0; e < ep; ++e)
          jac.col(static_cast<Eigen::Index>(len0 + e)) = lengthAffine_[e].at(pr);
        const double l = lengths[ep];
        Vec2 d = -((k[ep + 1] - k[ep]) / (2.0 * l * l)) * perp(part.t2);
        if (atEnd) d += own.tangent(u);
        jac.col(static_cast<Eigen::Index>(len0 + ep)) = l * d;
        break;
      }
      case CurveModel::Arcs: {
        const Vec2 pr = perp(r);
        for (std::size_t j = 0; j < ep; ++j) jac.col(coordCol(j)) = coordAffine_[j].at(pr);
        jac.col(coordCol(ep)) = perp(part.t1);
        for (std::size_t e = 0; e < ep; ++e)
          jac.col(static_cast<Eigen::Index>(len0 + e)) = lengthAffine_[e].at(pr);
        if (atEnd) jac.col(static_cast<Eigen::Index>(len0 + ep)) = lengths[ep] * own.tangent(u);
        break;
      }
      case CurveModel::Polyline: {
        for (std::size_t j = 0; j < m; ++j)
          if (ep >= j + 1) jac.col(coordCol(j)) = perp(r - nodes[j + 1]);
        for (std::size_t e = 0; e <= ep; ++e) {
          Vec2 d(0, 0);
          if (e < ep) d = tangents_[e];
          else if (atEnd) d = own.tangent(u);
          jac.col(static_cast<Eigen::Index>(len0 + e)) = lengths[e] * d;
        }
        break;
      }
    }
  }

  // d theta(L) / dp.
  void endAngle(Eigen::Ref<Eigen::RowVectorXd> row) const {
    const AngleBasisCurve& c = curve_;
    const std::size_t n = c.elementCount();
    const std::size_t m = c.coordinateCount();
    const auto& lengths = c.lengths();
    const auto& k = c.coordinates();
    row.setZero();
    row[2] = 1.0;
    const std::size_t len0 = 3 + coordinateParams();
    for (std::size_t j = 0; j < m; ++j) {
      double g = 0.0;
      switch (c.model()) {
        case CurveModel::Clothoid:
          g = 0.5 * ((j > 0 ? lengths[j - 1] : 0.0) + (j < n ? lengths[j] : 0.0));
          break;
        case CurveModel::Arcs: g = lengths[j]; break;
        case CurveModel::Polyline: g = 1.0; break;
      }
      const std::size_t col = (closed_ && c.model() == CurveModel::Clothoid && j == m - 1) ? 0 : j;
      row[static_cast<Eigen::Index>(3 + col)] += g;
    }
    for (std::size_t e = 0; e < n; ++e) {
      double dtheta = 0.0;
      if (c.model() == CurveModel::Clothoid) dtheta = 0.5 * (k[e] + k[e + 1]);
      if (c.model() == CurveModel::Arcs) dtheta = k[e];
      row[static_cast<Eigen::Index>(len0 + e)] = lengths[e] * dtheta;
    }
  }

 private:
  // R int over element e of t G_j for the coordinate at its end (the rising side).
  Vec2 riseFull(std::size_t e) const { return perp(full_[e].t2 / (2.0 * curve_.lengths()[e])); }
  // Half the length of the element before node j (the offset of G_j's falling side).
  double base(std::size_t j) const { return j > 0 ? 0.5 * curve_.lengths()[j - 1] : 0.0; }

  struct Affine {
    Vec2 a{0, 0};
    double b = 0.0;
    Vec2 at(const Vec2& perpR) const { return a + b * perpR; }
  };
  const AngleBasisCurve& curve_;
  bool closed_;
  const std::vector<Moments>& full_;
  std::vector<Vec2> tangents_;  // element e's end tangent (polyline: its direction)
  std::vector<Affine> coordAffine_, lengthAffine_;
};

std::vector<Moments> elementMoments(const AngleBasisCurve& curve) {
  std::vector<Moments> full(curve.elementCount());
  if (curve.model() != CurveModel::Polyline)
    for (std::size_t e = 0; e < full.size(); ++e) full[e] = tangentMoments(curve.element(e), curve.lengths()[e]);
  return full;
}

// Foot of P on the curve by Newton on f(s) = t(s) . (r(s) - P) = 0 from s, clamped to
// [0, L]. The iteration ends once the foot's remaining error, bounded by Newton's quadratic
// term step^2 |f'' / 2 f'| <= step^2 (|kappa| + |kappa'| (|d| + |step|)) (d = r - P; the
// bound holds near the curve, |kappa d| < 1/2, the rest is clamped), is below kConvergedStep
// of the length: the signed distance is stationary at the foot (its error is
// error^2 |kappa| / 2, ~1e-10 here), and so one step usually suffices inside a solve.
constexpr double kConvergedStep = 1e-5;

CurvePoint refineFoot(const AngleBasisCurve& curve, const Vec2& p, CurvePoint q, int iterations,
                      Moments* part = nullptr, const std::vector<Moments>* full = nullptr,
                      bool* partStale = nullptr);

CurvePoint projectFoot(const AngleBasisCurve& curve, const Vec2& p, double s, int iterations) {
  const double total = curve.length();
  s = std::clamp(s, 0.0, total);
  if (curve.model() == CurveModel::Polyline) {
    // Exact nearest point on the segment of s and its neighbours, repeated.
    for (int it = 0; it < 3; ++it) {
      const std::size_t e = curve.elementAt(s);
      double best = s, bestD = 1e300;
      for (std::size_t q = e > 0 ? e - 1 : 0; q <= std::min(e + 1, curve.elementCount() - 1); ++q) {
        const ClothoidElement& el = curve.element(q);
        const Vec2 t = el.tangent(0.0);
        const double u = std::clamp(t.dot(p - el.start), 0.0, el.length);
        const double d = (el.start + u * t - p).squaredNorm();
        if (d < bestD) {
          bestD = d;
          best = curve.nodeAbscissae()[q] + u;
        }
      }
      if (best == s) break;
      s = best;
    }
    CurvePoint q = pointAt(curve, s);
    q.clamped = s <= 0.0 || s >= total;
    return q;
  }
  return refineFoot(curve, p, pointAt(curve, s), iterations);
}

// Moves q by delta along its own element by one Gauss rule from q (the tangent rotated by the
// angle increments, no libm call), when the move stays inside the element and is short (its
// tau at most kMaxTauPerInterval, the rules' bound); false otherwise, q unchanged. `part` (the
// moments of q's element up to q) moves with it when `moments`. The Newton steps of a
// projection are mostly such short moves.
template <bool moments>
bool stepWithin(const ClothoidElement& el, double delta, CurvePoint& q, Moments& part) {
  const double u = q.u + delta;
  if (!(u >= 0.0 && u <= el.length)) return false;
  const IntervalSize size = intervalSize(el, q.u, u);
  if (!gaussFits<5>(size)) return false;
  Moments m;
  tangentInterval<moments>(el, q.u, delta, size, q.t, m);
  q.r += m.t0;
  q.u = u;
  if constexpr (moments) part += m;
  return true;
}

// Moves q by delta into the element after or before its own, through the node between them
// (its position and tangent are the elements' own), when the rest of the move is a short one
// (stepWithin); false otherwise, q unchanged. With `part`, the moments of the new element up
// to the new q replace it; moving back needs the previous element's whole moments `full`.
bool crossNode(const AngleBasisCurve& curve, double delta, CurvePoint& q, Moments* part,
               const std::vector<Moments>* full) {
  const ClothoidElement& own = curve.element(q.element);
  const double u = q.u + delta;
  CurvePoint at;
  Moments m;
  double rest = 0.0;
  if (u > own.length && q.element + 1 < curve.elementCount()) {
    at.element = q.element + 1;
    at.u = 0.0;
    at.r = curve.element(at.element).start;
    at.t = curve.element(at.element).tangent(0.0);
    rest = u - own.length;
  } else if (u < 0.0 && q.element > 0 && (part == nullptr || full != nullptr)) {
    at.element = q.element - 1;
    const ClothoidElement& previous = curve.element(at.element);
    at.u = previous.length;
    at.r = own.start;
    at.t = previous.tangent(previous.length);
    if (part != nullptr) m = (*full)[at.element];
    rest = u;
  } else {
    return false;
  }
  const ClothoidElement& el = curve.element(at.element);
  if (!(part != nullptr ? stepWithin<true>(el, rest, at, m) : stepWithin<false>(el, rest, at, m))) return false;
  q = at;
  if (part != nullptr) *part = m;
  return true;
}

// The Newton iteration of projectFoot from the curve point q (element, u, r and t known).
// With `part` (the tangent moments of q's element up to q), they are kept up to date; `full`
// (the moments of every element) lets a foot move back across a node without recomputing.
// A foot that had to be evaluated afresh elsewhere leaves `part` to be recomputed: then
// *partStale is set (the moments are needed only if the step is accepted, and the feet of a
// wild trial curve jump around elements that turn by thousands of radians).
CurvePoint refineFoot(const AngleBasisCurve& curve, const Vec2& p, CurvePoint q, int iterations,
                      Moments* part, const std::vector<Moments>* full, bool* partStale) {
  const double total = curve.length();
  double s = q.s(curve);
  Moments unused;
  bool jumped = false;  // q was re-evaluated elsewhere on the curve: `part` must be recomputed
  for (int it = 0; it < iterations; ++it) {
    const ClothoidElement& el = curve.element(q.element);
    const Vec2 d = q.r - p;
    const double kappa = el.curvatureAt(q.u);
    const double f = q.t.dot(d);
    double fp = 1.0 + kappa * perp(q.t).dot(d);
    if (fp < 0.2) fp = 1.0;  // near the centre of curvature: a plain gradient step
    const double step = std::clamp(-f / fp, -0.25 * total, 0.25 * total);
    const double next = std::clamp(s + step, 0.0, total);
    const double delta = next - s;
    if (std::abs(delta) <= 1e-13 * (1.0 + total)) break;
    s = next;
    Moments* moments = jumped ? nullptr : part;
    const bool moved = (moments != nullptr ? stepWithin<true>(el, delta, q, *moments)
                                           : stepWithin<false>(el, delta, q, unused)) ||
                       crossNode(curve, delta, q, moments, full);
    if (!moved) {
      q = pointAt(curve, s);
      jumped = true;
    }
    const ClothoidElement& now = curve.element(q.element);
    const double remaining = delta * delta * (std::abs(now.curvatureAt(q.u)) +
                                              std::abs(now.curvatureSlope) * (d.norm() + std::abs(delta)));
    if (remaining <= kConvergedStep * total) break;
  }
  if (part != nullptr && jumped) {
    if (partStale != nullptr) *partStale = true;
    else *part = curve.model() == CurveModel::Polyline ? Moments{} : tangentMoments(curve.element(q.element), q.u);
  }
  q.clamped = s <= 0.0 || s >= total;
  return q;
}

// The feet of points[i] (i = 1 .. n - 2; the ends are left default) projected from the
// abscissae s[i]: the starting curve points by one sweep along the curve where s increases
// (one Gauss interval per point instead of a Fresnel evaluation), then Newton.
std::vector<CurvePoint> projectFeet(const AngleBasisCurve& curve, const std::vector<Vec2>& points,
                                    const std::vector<double>& s, int iterations) {
  std::vector<CurvePoint> out(points.size());
  const double total = curve.length();
  if (curve.model() == CurveModel::Polyline) {
    for (std::size_t i = 1; i + 1 < points.size(); ++i) out[i] = projectFoot(curve, points[i], s[i], iterations);
    return out;
  }
  const auto& nodes = curve.nodeAbscissae();
  const std::size_t n = curve.elementCount();
  CurvePoint at = pointAt(curve, 0.0);
  for (std::size_t i = 1; i + 1 < points.size(); ++i) {
    const double si = std::clamp(s[i], 0.0, total);
    CurvePoint start;
    if (si < at.s(curve)) {
      start = pointAt(curve, si);  // out of order: on its own
    } else {
      while (at.element + 1 < n && si >= nodes[at.element + 1]) {
        const ClothoidElement& next = curve.element(at.element + 1);
        at = CurvePoint{at.element + 1, 0.0, next.start, next.tangent(0.0)};
      }
      const ClothoidElement& el = curve.element(at.element);
      const double u = std::min(si - nodes[at.element], el.length);
      Moments m;
      integrateTangent<false>(el, at.u, u, at.t, m);
      at.r += m.t0;
      at.u = std::max(at.u, u);
      start = at;
    }
    out[i] = refineFoot(curve, points[i], start, iterations);
  }
  return out;
}

class SplineCost {
 public:
  // fixedFeet: the feet are fractions phi_i of the curve length, fixed during the solve, and
  // the residuals are the 2D differences r(phi_i L) - P_i (a smooth, well-posed problem used
  // to get near the optimum robustly). Otherwise feet are re-projected at every evaluation
  // (feet_ in curve units) and the residuals are normal distances.
  SplineCost(const std::vector<Vec2>& points, CurveModel model, bool closed, std::size_t elements,
             std::size_t parameters, double turns, std::vector<double> feet, bool fixedFeet = false)
      : fixedFeet_(fixedFeet),
        points_(points),
        model_(model),
        closed_(closed),
        elements_(elements),
        parameters_(parameters),
        turns_(turns),
        feet_(std::move(feet)),
        foot_(points.size()),
        warm_(points.size(), 0.0),
        part_(points.size()),
        stale_(new bool[points.size()]()),
        order_(points.size()),
        curve_(model, Vec2(0, 0), 0.0, std::vector<double>(elements, 1.0),
               std::vector<double>(coordinateCount(model, elements), 0.0)) {
    // Fixed feet: two rows per point. Projected feet: two rows for each end, one (the
    // distance) for every interior point.
    const std::size_t rows = fixedFeet ? 2 * points.size() : points.size() + 2;
    pointRows_ = rows;
    rows_ = static_cast<int>(rows + (closed ? 3 : 0));
    for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = i;
  }

  int NumResiduals() const { return rows_; }
  int NumParameters() const { return static_cast<int>(parameters_); }

  // Residuals at the parameters `parameters` and, unless `jacobian` is null, their Jacobian
  // (NumResiduals x NumParameters, column-major). False: not a curve that can be evaluated.
  bool evaluate(const double* parameters, double* residuals, double* jacobian) const {
    const Eigen::Map<const Eigen::VectorXd> p(parameters, static_cast<Eigen::Index>(parameters_));
    for (Eigen::Index i = 0; i < p.size(); ++i)
      if (!std::isfinite(p[i])) return false;
    // Lengths beyond e^30 or below e^-30 of the normalized stroke are not a curve.
    for (std::size_t e = 0; e < elements_; ++e)
      if (std::abs(p[static_cast<Eigen::Index>(parameters_ - elements_ + e)]) > 30.0) return false;
    // The solver evaluates the residuals of a candidate, then, if it is accepted, the Jacobian
    // at the same parameters: the curve and the feet of the first call serve the second.
    const bool same = haveFeet_ && std::equal(p.begin(), p.end(), lastParameters_.begin());
    if (!same) {
      haveFeet_ = false;  // until this evaluation succeeds
      // The curve object is reused from evaluation to evaluation (no allocation).
      unpackShape(p, model_, closed_, elements_, lengthScratch_, coordinateScratch_);
      try {
        curve_.assign(Vec2(p[0], p[1]), p[2], lengthScratch_, coordinateScratch_);
      } catch (const std::exception&) {
        return false;
      }
      for (std::size_t e = 0; e < elements_; ++e) {
        const ClothoidElement& el = curve_.element(e);
        if (!(intervalSize(el, 0.0, el.length).tau() <= kMaxElementTau)) return false;
      }
    }
    const AngleBasisCurve& curve = curve_;
    const double total = curve.length();
    const std::size_t np = points_.size();
    const double scale = total / std::max(feet_.back(), 1e-300);
    const bool wantJac = jacobian != nullptr;

    // Feet: the ends, then every interior point (fixed fractions of the length, or projected).
    if (!same) {
      // Curve points at the (fixed or warm) feet by one sweep, then Newton for the projection.
      for (std::size_t i = 0; i < np; ++i) {
        const double w = fixedFeet_ ? std::clamp(feet_[i], 0.0, 1.0) * total : feet_[i] * scale;
        warm_[i] = i == 0 ? 0.0 : (i + 1 == np ? total : std::clamp(w, 0.0, total));
      }
      sweepPoints(curve);
      for (std::size_t i = 1; i + 1 < np && !fixedFeet_; ++i) {
        foot_[i] = model_ == CurveModel::Polyline ? projectFoot(curve, points_[i], warm_[i], 4)
                                                  : refineFoot(curve, points_[i], foot_[i], 4, &part_[i], &full_, &stale_[i]);
        feet_[i] = foot_[i].s(curve);
      }
      if (!fixedFeet_) feet_[np - 1] = total;
    }
    for (std::size_t i = 0; i < np; ++i) {
      if (fixedFeet_) {
        const Vec2 d = foot_[i].r - points_[i];
        residuals[2 * i] = d.x();
        residuals[2 * i + 1] = d.y();
      } else if (i == 0 || i + 1 == np) {
        const Vec2 d = foot_[i].r - points_[i];
        const std::size_t row = i == 0 ? 0 : np;
        residuals[row] = d.x();
        residuals[row + 1] = d.y();
      } else {
        residuals[i + 1] = signedDistance(foot_[i], points_[i]);
      }
    }
    if (wantJac) {
      for (std::size_t i = 0; i < np; ++i)
        if (stale_[i]) {
          part_[i] = tangentMoments(curve.element(foot_[i].element), foot_[i].u);
          stale_[i] = false;
        }
      const std::vector<Moments>& full = full_;
      const CurveJacobian cj(curve, closed_, full);
      Eigen::Map<Eigen::MatrixXd> jac(jacobian, rows_, static_cast<Eigen::Index>(parameters_));
      Eigen::Matrix<double, 2, Eigen::Dynamic>& pj = pointJacobian_;
      pj.resize(2, static_cast<Eigen::Index>(parameters_));
      const std::size_t len0 = parameters_ - elements_;
      for (std::size_t i = 0; i < np; ++i) {
        const CurvePoint& q = foot_[i];
        const bool atEnd = i + 1 == np;
        if (fixedFeet_) {
          cj.position(q.element, q.u, false, q.r, part_[i], pj);
          // At fixed phi the point slides along the curve as lengths change:
          // ds_local / dl_q = phi - [q before its element].
          const double phi = atEnd ? 1.0 : std::clamp(feet_[i], 0.0, 1.0);
          for (std::size_t e = 0; e < elements_; ++e)
            pj.col(static_cast<Eigen::Index>(len0 + e)) +=
                curve.lengths()[e] * (phi - (e < q.element ? 1.0 : 0.0)) * q.t;
          jac.row(static_cast<Eigen::Index>(2 * i)) = pj.row(0);
          jac.row(static_cast<Eigen::Index>(2 * i + 1)) = pj.row(1);
          continue;
        }
        cj.position(q.element, q.u, atEnd, q.r, part_[i], pj);
        if (i == 0 || atEnd) {
          const Eigen::Index row = static_cast<Eigen::Index>(i == 0 ? 0 : np);
          jac.row(row) = pj.row(0);
          jac.row(row + 1) = pj.row(1);
        } else {
          const Vec2 n = distanceDirection(q, points_[i]);
          jac.row(static_cast<Eigen::Index>(i + 1)) = n.x() * pj.row(0) + n.y() * pj.row(1);
        }
      }
      if (closed_) closureJacobian(curve, cj, full, pj, jac);
    }
    if (closed_) {
      const Eigen::Index row = static_cast<Eigen::Index>(pointRows_);
      const Vec2 gap = curve.nodePositions().back() - curve.origin();
      const double turn = curve.nodeAngle(curve.elementCount()) - curve.startAngle() -
                          2.0 * std::numbers::pi * turns_;
      residuals[row] = kClosureWeight * gap.x();
      residuals[row + 1] = kClosureWeight * gap.y();
      // A polyline's seam is a joint: only its position closes.
      residuals[row + 2] = model_ != CurveModel::Polyline ? kClosureWeight * turn : 0.0;
    }
    // A wild trial curve (lengths of e^30, curvatures of 1e12) can overflow: it is invalid
    // (the solver shrinks the step). The Jacobian is computed only at accepted points, whose
    // residuals were finite, so an overflowing entry there (the point's moments of a wild
    // curve) is zeroed instead: the step from it is poor, and the damping rejects it.
    for (int r = 0; r < rows_; ++r)
      if (!std::isfinite(residuals[r])) return false;
    if (wantJac)
      for (Eigen::Index k = 0; k < static_cast<Eigen::Index>(rows_ * parameters_); ++k)
        if (!std::isfinite(jacobian[k])) jacobian[k] = 0.0;
    if (!same) {
      lastParameters_.assign(p.begin(), p.end());
      haveFeet_ = true;
    }
    return true;
  }

  const std::vector<double>& feet() const { return feet_; }

 private:
  // The residual of an interior point is its distance to the curve, signed by the normal: at
  // a foot inside the curve d = r - P is normal (n . d = +-|d|); at a foot clamped to an end
  // it is not, and the distance is |d|. Its gradient is the direction times dr/dp at the fixed
  // foot (the envelope theorem).
  static Vec2 distanceDirection(const CurvePoint& q, const Vec2& point) {
    const Vec2 n = perp(q.t);
    if (!q.clamped) return n;
    const Vec2 d = q.r - point;
    const double len = d.norm();
    return len > 0.0 ? Vec2(d / len) : n;
  }
  static double signedDistance(const CurvePoint& q, const Vec2& point) {
    return distanceDirection(q, point).dot(q.r - point);
  }

  // foot_[i] = the curve point at abscissa warm_[i] and part_[i] its element's tangent
  // moments up to it, for all i, and full_[e] the moments of every element, by one sweep
  // along the curve: the tangent integrated over the intervals between consecutive abscissae
  // from each element's start node (one Gauss pass per interval instead of a Fresnel
  // evaluation). Projection then moves each foot and its moments a little (refineFoot).
  void sweepPoints(const AngleBasisCurve& curve) const {
    sortNearlySorted(order_, [this](std::size_t a, std::size_t b) { return warm_[a] < warm_[b]; });
    const std::size_t n = curve.elementCount();
    const auto& nodes = curve.nodeAbscissae();
    // A polyline element is straight: no integration, the point is on its chord (and the
    // Jacobian does not use moments).
    const bool straight = model_ == CurveModel::Polyline;
    full_.assign(n, Moments{});
    std::size_t e = 0;
    Moments acc;
    double at = 0.0;
    Vec2 t = curve.element(0).tangent(0.0);
    auto nextElement = [&] {
      if (!straight) integrateTangent<true>(curve.element(e), at, curve.lengths()[e], t, acc);
      full_[e] = acc;
      ++e;
      acc = Moments{};
      at = 0.0;
      t = curve.element(e).tangent(0.0);
    };
    for (const std::size_t i : order_) {
      while (e + 1 < n && warm_[i] >= nodes[e + 1]) nextElement();
      const ClothoidElement& el = curve.element(e);
      const double u = std::clamp(warm_[i] - nodes[e], 0.0, el.length);
      if (!straight && u > at) {
        integrateTangent<true>(el, at, u, t, acc);
        at = u;
      }
      CurvePoint& q = foot_[i];
      q.element = e;
      q.u = straight ? u : at;
      q.t = t;
      q.r = straight ? Vec2(el.start + u * t) : Vec2(el.start + acc.t0);
      q.clamped = false;
      part_[i] = acc;
      stale_[i] = false;
    }
    while (e + 1 < n) nextElement();
    if (!straight) integrateTangent<true>(curve.element(e), at, curve.lengths()[e], t, acc);
    full_[e] = acc;
    // The ends exactly (the curve's own nodes).
    foot_.front() = pointAt(curve, 0.0);
    foot_.back() = pointAt(curve, curve.length());
    part_.front() = Moments{};
    part_.back() = full_.back();
  }

  void closureJacobian(const AngleBasisCurve& curve, const CurveJacobian& cj,
                       const std::vector<Moments>& full,
                       Eigen::Matrix<double, 2, Eigen::Dynamic>& pj,
                       Eigen::Map<Eigen::MatrixXd>& jac) const {
    const Eigen::Index row = static_cast<Eigen::Index>(pointRows_);
    const Vec2 gap = curve.nodePositions().back() - curve.origin();
    const bool closeAngle = model_ != CurveModel::Polyline;
    const std::size_t last = curve.elementCount() - 1;
    cj.position(last, curve.lengths()[last], true, curve.nodePositions().back(), full[last], pj);
    pj.col(0).setZero();  // r(L) - r0 does not move with r0
    pj.col(1).setZero();
    pj.col(2) = perp(gap);
    jac.row(row) = kClosureWeight * pj.row(0);
    jac.row(row + 1) = kClosureWeight * pj.row(1);
    Eigen::RowVectorXd a(static_cast<Eigen::Index>(parameters_));
    cj.endAngle(a);
    a[2] = 0.0;
    jac.row(row + 2) = closeAngle ? Eigen::RowVectorXd(kClosureWeight * a)
                                  : Eigen::RowVectorXd::Zero(a.size());
  }

 bool fixedFeet_;
  const std::vector<Vec2>& points_;
  CurveModel model_;
  bool closed_;
  std::size_t elements_;
  std::size_t parameters_;
  double turns_;
  std::size_t pointRows_ = 0;
  int rows_ = 0;
  // Scratch of one evaluation (the solver evaluates from one thread).
  mutable std::vector<double> feet_;
  mutable std::vector<CurvePoint> foot_;
  mutable std::vector<double> warm_;
  mutable std::vector<Moments> part_;
  std::unique_ptr<bool[]> stale_;  // part_[i] must be recomputed (refineFoot)
  mutable std::vector<std::size_t> order_;
  mutable std::vector<Moments> full_;
  mutable std::vector<double> lastParameters_;
  mutable Eigen::Matrix<double, 2, Eigen::Dynamic> pointJacobian_;
  mutable AngleBasisCurve curve_;  // the curve of the last evaluation
  mutable std::vector<double> lengthScratch_, coordinateScratch_;
  mutable bool haveFeet_ = false;
};

// Make the closure of a closed curve exact: minimum-norm Newton steps on
// g(p) = (r(L) - r0, theta(L) - theta0 - 2 pi k) = 0 over the shape parameters.
AngleBasisCurve projectClosure(const AngleBasisCurve& start, double turns) {
  AngleBasisCurve curve = start;
  Eigen::VectorXd p = packParameters(curve, true);
  const std::size_t elements = curve.elementCount();
  for (int it = 0; it < 8; ++it) {
    const Vec2 gap = curve.nodePositions().back() - curve.origin();
    const double turn = curve.nodeAngle(elements) - curve.startAngle() -
                        2.0 * std::numbers::pi * turns;
    const bool closeAngle = curve.model() != CurveModel::Polyline;
    const Eigen::Vector3d g(gap.x(), gap.y(), closeAngle ? turn : 0.0);
    if (g.norm() < 1e-14) break;
    const std::vector<Moments> full = elementMoments(curve);
    const CurveJacobian cj(curve, true, full);
    const Eigen::Index np = static_cast<Eigen::Index>(cj.parameterCount());
    Eigen::MatrixXd jg = Eigen::MatrixXd::Zero(3, np);
    Eigen::Matrix<double, 2, Eigen::Dynamic> pj(2, np);
    cj.position(elements - 1, curve.lengths().back(), true, curve.nodePositions().back(), full.back(), pj);
    jg.topRows(2) = pj;
    Eigen::RowVectorXd a(np);
    cj.endAngle(a);
    jg.row(2) = closeAngle ? a : Eigen::RowVectorXd::Zero(np);
    jg.leftCols(3).setZero();  // keep the pose; closure is a property of the shape
    Eigen::Matrix3d jjt = jg * jg.transpose() + 1e-14 * Eigen::Matrix3d::Identity();
    if (!closeAngle) jjt(2, 2) = 1.0;
    const Eigen::VectorXd step = -jg.transpose() * jjt.ldlt().solve(g);
    Eigen::VectorXd next = p + step;
    try {
      curve = unpackParameters(next, curve.model(), true, elements);
      p = next;
    } catch (const std::exception&) {
      break;
    }
  }
  return curve;
}

}  // namespace

Eigen::VectorXd packParameters(const AngleBasisCurve& curve, bool closed) {
  const std::size_t n = curve.elementCount();
  std::size_t m = curve.coordinateCount();
  if (closed && curve.model() == CurveModel::Clothoid) --m;
  Eigen::VectorXd p(static_cast<Eigen::Index>(3 + m + n));
  p[0] = curve.origin().x();
  p[1] = curve.origin().y();
  p[2] = curve.startAngle();
  for (std::size_t j = 0; j < m; ++j) p[static_cast<Eigen::Index>(3 + j)] = curve.coordinates()[j];
  for (std::size_t e = 0; e < n; ++e)
    p[static_cast<Eigen::Index>(3 + m + e)] = std::log(curve.lengths()[e]);
  return p;
}

void unpackShape(const Eigen::Ref<const Eigen::VectorXd>& p, CurveModel model, bool closed,
                 std::size_t elements, std::vector<double>& lengths, std::vector<double>& coords) {
  std::size_t m = coordinateCount(model, elements);
  const bool shared = closed && model == CurveModel::Clothoid;
  const std::size_t stored = shared ? m - 1 : m;
  coords.resize(m);
  for (std::size_t j = 0; j < stored; ++j) coords[j] = p[static_cast<Eigen::Index>(3 + j)];
  if (shared) coords[m - 1] = coords[0];
  lengths.resize(elements);
  for (std::size_t e = 0; e < elements; ++e)
    lengths[e] = std::exp(p[static_cast<Eigen::Index>(3 + stored + e)]);
}

AngleBasisCurve unpackParameters(const Eigen::Ref<const Eigen::VectorXd>& p, CurveModel model, bool closed,
                                 std::size_t elements) {
  std::vector<double> lengths, coords;
  unpackShape(p, model, closed, elements, lengths, coords);
  return AngleBasisCurve(model, Vec2(p[0], p[1]), p[2], std::move(lengths), std::move(coords));
}

Eigen::Matrix<double, 2, Eigen::Dynamic> footJacobian(const AngleBasisCurve& curve, bool closed,
                                                      std::size_t element, double u, bool atEnd) {
  const std::vector<Moments> full = elementMoments(curve);
  const CurveJacobian cj(curve, closed, full);
  Eigen::Matrix<double, 2, Eigen::Dynamic> jac(2, static_cast<Eigen::Index>(cj.parameterCount()));
  const Vec2 r = curve.element(element).position(u);
  const Moments part = curve.model() == CurveModel::Polyline ? Moments{} : tangentMoments(curve.element(element), u);
  cj.position(element, u, atEnd, r, part, jac);
  return jac;
}

// Whether `cost` can be evaluated at p (a solve starts only from such a point).
bool evaluates(const SplineCost& cost, const Eigen::VectorXd& p) {
  std::vector<double> r(static_cast<std::size_t>(cost.NumResiduals()));
  return cost.evaluate(p.data(), r.data(), nullptr);
}

// Levenberg-Marquardt by Ceres' TinySolver (ceres/tiny_solver.h): the same step, damping
// schedule and Jacobi scaling as ceres::Solve with DENSE_NORMAL_CHOLESKY, without the
// machinery of ceres::Problem, which costs as much as the evaluations themselves at this size
// (32-64 points, ~10 parameters, about seven solves per stroke). TinySolver has no iteration
// callbacks and an absolute function tolerance only; this adapter adds both. TinySolver
// evaluates the Jacobian exactly at the start and at every accepted point, so the adapter sees
// each accepted cost there, and ends the solve by returning a zero Jacobian: its zero gradient
// is TinySolver's GRADIENT_TOO_SMALL termination, at the accepted point. TinySolver ignores
// a failed evaluation of a trial point; the adapter gives it infinite residuals instead, so
// that its step is rejected and the damping grows.
class SolverAdapter {
 public:
  using Scalar = double;
  enum { NUM_RESIDUALS = Eigen::Dynamic, NUM_PARAMETERS = Eigen::Dynamic };
  enum class Stop { None, Converged, Hopeless };

  // Converged: an accepted step gains at most `functionTolerance` of the cost. Hopeless (a
  // solve that cannot meet its target; hopelessCost 0: never): from the third step on, an
  // accepted step leaves the cost above `hopelessCost` and gains less than 1% of it. Model
  // selection only needs to know that such a segment count is not enough; the slow tail of
  // its solve would cost more than the rest of the fit.
  SolverAdapter(const SplineCost& cost, double functionTolerance, double hopelessCost)
      : cost_(cost), functionTolerance_(functionTolerance), hopelessCost_(hopelessCost) {}

  int NumResiduals() const { return cost_.NumResiduals(); }
  int NumParameters() const { return cost_.NumParameters(); }
  Stop stop() const { return stop_; }

  bool operator()(const double* p, double* residuals, double* jacobian) const {
    const int rows = cost_.NumResiduals();
    if (jacobian == nullptr) {  // a trial point
      ++trials_;
      if (!cost_.evaluate(p, residuals, nullptr))
        std::fill_n(residuals, rows, std::numeric_limits<double>::infinity());
      return true;
    }
    // The start (checked by `evaluates` before a solve) or an accepted trial point, whose
    // residuals were finite: this evaluation reuses them and does not fail.
    if (!cost_.evaluate(p, residuals, jacobian)) return false;
    double cost = 0.0;
    for (int r = 0; r < rows; ++r) cost += 0.5 * residuals[r] * residuals[r];
    if (accepted_ > 0) {
      const double gain = last_ - cost;
      if (gain <= functionTolerance_ * last_) stop_ = Stop::Converged;
      else if (hopelessCost_ > 0.0 && trials_ >= 3 && cost > hopelessCost_ && gain < kHopelessGain * cost)
        stop_ = Stop::Hopeless;
      if (stop_ != Stop::None) std::fill_n(jacobian, static_cast<std::size_t>(rows) * NumParameters(), 0.0);
    }
    last_ = cost;
    ++accepted_;
    return true;
  }

 private:
  static constexpr double kHopelessGain = 1e-2;
  const SplineCost& cost_;
  double functionTolerance_, hopelessCost_;
  mutable int trials_ = 0, accepted_ = 0;
  mutable double last_ = 0.0;
  mutable Stop stop_ = Stop::None;
};

struct SolveOutcome {
  int iterations = 0;  // Levenberg-Marquardt steps tried
  bool converged = false;
  double initialCost = 0.0;  // 1/2 sum r^2 at the start
};

// Minimizes `cost` from p (which must evaluate) for at most maxIterations steps.
SolveOutcome solve(const SplineCost& cost, Eigen::VectorXd& p, int maxIterations,
                   double functionTolerance, double hopelessCost) {
  // Cholesky of the damped normal equations, as DENSE_NORMAL_CHOLESKY (TinySolver's default
  // is a pivoted LDLT): J^T J + lambda D is positive definite. A factor that fails in
  // floating point gives a poor trial step, which is only accepted if it lowers the cost.
  using Solver = ceres::TinySolver<SolverAdapter, Eigen::LLT<Eigen::MatrixXd>>;
  const SolverAdapter adapter(cost, functionTolerance, hopelessCost);
  Solver solver;
  solver.options.max_num_iterations = maxIterations + 1;  // its loop counts from 1
  solver.options.gradient_tolerance = 1e-12;
  solver.options.parameter_tolerance = 1e-9;
  solver.options.function_tolerance = 0.0;  // relative, in the adapter
  const Solver::Summary& summary = solver.Solve(adapter, &p);
  SolveOutcome out;
  out.iterations = summary.iterations;
  out.initialCost = summary.initial_cost;
  out.converged = summary.status != Solver::HIT_MAX_ITERATIONS && adapter.stop() != SolverAdapter::Stop::Hopeless;
  return out;
}

SplineFitResult fitSpline(const std::vector<Vec2>& points, const AngleBasisCurve& initial,
                          const SplineFitSettings& settings) {
  SplineFitResult result{initial, 0.0, 0.0, 0, true};
  const std::size_t elements = initial.elementCount();
  Eigen::VectorXd p = packParameters(initial, settings.closed);
  // Initial feet: polyline arc length (rescaled to the curve inside the cost).
  std::vector<double> feet = cumulativeLength(points);
  double turns = 0.0;
  if (settings.closed) {
    turns = std::round((initial.nodeAngle(elements) - initial.startAngle()) /
                       (2.0 * std::numbers::pi));
  }
  int iterations = 0;
  bool converged = false;
  // The hopeless rule's cost: 1/2 sum r^2 over the points' residuals at RMS stopAboveRms.
  const double hopelessCost = 0.5 * settings.stopAboveRms * settings.stopAboveRms * static_cast<double>(points.size());

  // Phase 1: fixed feet (fractions of the length), alternated with re-projection. Robust far
  // from the optimum: the curve must visit the points in order, so it cannot loop or stretch.
  std::vector<double> phi = feet;
  for (double& f : phi) f /= std::max(feet.back(), 1e-300);
  bool startEvaluates = false;
  for (int outer = 0; outer < settings.alternations; ++outer) {
    SplineCost fixed(points, settings.model, settings.closed, elements,
                     static_cast<std::size_t>(p.size()), turns, phi, true);
    if (!evaluates(fixed, p)) break;
    iterations += solve(fixed, p, settings.alternationIterations, settings.functionTolerance, hopelessCost).iterations;
    // Its result is a curve of finite points, which the projected cost evaluates too.
    startEvaluates = true;
    AngleBasisCurve curve;
    try {
      curve = unpackParameters(p, settings.model, settings.closed, elements);
    } catch (const std::exception&) {
      break;
    }
    const double total = curve.length();
    std::vector<double> s(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) s[i] = phi[i] * total;
    const std::vector<CurvePoint> projected = projectFeet(curve, points, s, 8);
    for (std::size_t i = 1; i + 1 < points.size(); ++i) phi[i] = projected[i].s(curve) / total;
    // Feet stay in order (a stroke is drawn in order).
    for (std::size_t i = 1; i < phi.size(); ++i) phi[i] = std::max(phi[i], phi[i - 1]);
  }
  for (std::size_t i = 0; i < feet.size(); ++i) feet[i] = phi[i];

  const Eigen::VectorXd afterPhase1 = p;

  // Phase 2: normal distances with feet re-projected at every evaluation (tangent distance
  // Gauss-Newton): fast final convergence to the point-to-curve optimum.
  SplineCost cost(points, settings.model, settings.closed, elements,
                  static_cast<std::size_t>(p.size()), turns, feet);
  // RMS of the projected-feet phase's start (the phase-1 curve), when it ran.
  double startRms = -1.0;
  if (startEvaluates || evaluates(cost, p)) {
    const SolveOutcome outcome = solve(cost, p, settings.maxIterations, settings.functionTolerance, hopelessCost);
    iterations += outcome.iterations;
    converged = outcome.converged;
    startRms = std::sqrt(2.0 * outcome.initialCost / static_cast<double>(points.size()));
  }
  result.iterations = iterations;
  result.converged = converged;

  // Errors on the fitted points, feet projected from fractions of the length.
  auto finish = [&](const Eigen::VectorXd& params, const std::vector<double>& fractions,
                    SplineFitResult& out) {
    try {
      out.curve = unpackParameters(params, settings.model, settings.closed, elements);
    } catch (const std::exception&) {
      return false;
    }
    if (settings.closed) out.curve = projectClosure(out.curve, turns);
    const double total = out.curve.length();
    std::vector<double> s(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) s[i] = fractions[i] * total;
    const std::vector<CurvePoint> projected = projectFeet(out.curve, points, s, 8);
    double sum = 0.0, worst = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const CurvePoint q = i > 0 && i + 1 < points.size() ? projected[i] : pointAt(out.curve, i == 0 ? 0.0 : total);
      const double d = (q.r - points[i]).norm();
      sum += d * d;
      worst = std::max(worst, d);
    }
    out.rms = std::sqrt(sum / static_cast<double>(points.size()));
    out.max = worst;
    return std::isfinite(out.rms);
  };
  std::vector<double> fractions = cost.feet();
  for (double& f : fractions) f /= std::max(fractions.back(), 1e-300);
  const bool secondOk = finish(p, fractions, result);
  // Far from the optimum the projected-feet objective can prefer a curve that loops around
  // the points (each finds some nearby part of it); keep phase 1 then. Its curve is the
  // projected phase's start, so when that phase lowered the RMS below its start's and kept
  // the length, phase 1's own errors need not be measured.
  // (Open curves: phase 1's length is the sum of its element lengths, exp of the parameters.)
  if (secondOk && !settings.closed && result.rms <= startRms * (1.0 - 1e-6)) {
    const double firstLength = afterPhase1.tail(static_cast<Eigen::Index>(elements)).array().exp().sum();
    if (std::abs(result.curve.length() - firstLength) <= 0.1 * firstLength) return result;
  }
  SplineFitResult first = result;
  const bool firstOk = finish(afterPhase1, phi, first);
  if (firstOk && (!secondOk || !(result.rms <= first.rms) ||
                  std::abs(result.curve.length() - first.curve.length()) > 0.1 * first.curve.length())) {
    first.iterations = result.iterations;
    first.converged = false;
    return first;
  }
  if (!secondOk) {
    result.curve = initial;
    result.converged = false;
    result.rms = result.max = 1e300;
  }
  return result;
}

std::vector<double> pointDistances(const AngleBasisCurve& curve, const std::vector<Vec2>& points) {
  std::vector<double> out(points.size(), 0.0);
  if (points.empty()) return out;
  const std::vector<double> s = cumulativeLength(points);
  const double total = curve.length();
  const double scale = s.back() > 0.0 ? total / s.back() : 0.0;
  CurvePoint previous = pointAt(curve, 0.0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    // From the previous foot (the points are in order); where the polyline parameter points
    // elsewhere on the curve, from there too, and keep the nearer foot.
    CurvePoint q = curve.model() == CurveModel::Polyline
                       ? projectFoot(curve, points[i], previous.s(curve), 12)
                       : refineFoot(curve, points[i], previous, 12);
    double d = (q.r - points[i]).norm();
    if (std::abs(s[i] * scale - q.s(curve)) > 0.02 * total) {
      const CurvePoint b = projectFoot(curve, points[i], s[i] * scale, 12);
      const double db = (b.r - points[i]).norm();
      if (db < d) {
        q = b;
        d = db;
      }
    }
    out[i] = d;
    previous = q;
  }
  return out;
}

// ---- segmentation ----------------------------------------------------------------------

AngleSegmentation::AngleSegmentation(const std::vector<Vec2>& points, CurveModel model)
    : model_(model), origin_(points.front()) {
  knots_ = cumulativeLength(points);
  const std::size_t segs = points.size() - 1;
  s_.resize(segs);
  theta_.resize(segs);
  double previous = 0.0;
  for (std::size_t i = 0; i < segs; ++i) {
    const Vec2 d = points[i + 1] - points[i];
    double a = std::atan2(d.y(), d.x());
    // Unwrap, but never by more than a quarter turn per step: corners were split off, so a
    // larger step is noise (a backward zigzag) and must not add a spurious full turn.
    if (i > 0) a = previous + std::clamp(std::remainder(a - previous, 2.0 * std::numbers::pi),
                                         -0.5 * std::numbers::pi, 0.5 * std::numbers::pi);
    theta_[i] = a;
    previous = a;
    s_[i] = 0.5 * (knots_[i] + knots_[i + 1]);
  }
  degree_ = model == CurveModel::Clothoid ? 2 : (model == CurveModel::Arcs ? 1 : 0);
  minPiece_ = degree_ + 1;
  prefix_.assign(segs + 1, {});
  for (std::size_t i = 0; i < segs; ++i) {
    const double s = s_[i], t = theta_[i];
    const std::array<double, 9> v = {1.0, s, s * s, s * s * s, s * s * s * s, t, t * s, t * s * s, t * t};
    for (int q = 0; q < 9; ++q) prefix_[i + 1][q] = prefix_[i][q] + v[q];
  }
  const std::size_t w = segs + 1;
  pieceCosts_.assign(w * w, 1e300);
  for (std::size_t i = 0; i < segs; ++i)
    for (std::size_t j = i + static_cast<std::size_t>(minPiece_); j <= segs; ++j) {
      double c = 0.0;
      pieceFit(static_cast<int>(i), static_cast<int>(j), &c);
      pieceCosts_[i * w + j] = c;
    }
}

int AngleSegmentation::maxSegments() const {
  return std::max(1, static_cast<int>(s_.size()) / minPiece_);
}

Eigen::Vector3d AngleSegmentation::pieceFit(int i, int j, double* cost) const {
  std::array<double, 9> v;
  for (int q = 0; q < 9; ++q) v[q] = prefix_[static_cast<std::size_t>(j)][q] - prefix_[static_cast<std::size_t>(i)][q];
  Eigen::Vector3d coef = Eigen::Vector3d::Zero();
  const int d = std::min(degree_, j - i - 1);
  if (d <= 0) {
    coef[0] = v[5] / v[0];
  } else if (d == 1) {
    Eigen::Matrix2d a;
    a << v[0], v[1], v[1], v[2];
    const Eigen::Vector2d b(v[5], v[6]);
    const double det = a.determinant();
    if (std::abs(det) > 1e-14 * (1.0 + std::abs(v[0] * v[2]))) coef.head<2>() = a.inverse() * b;
    else coef[0] = v[5] / v[0];
  } else {
    Eigen::Matrix3d a;
    a << v[0], v[1], v[2], v[1], v[2], v[3], v[2], v[3], v[4];
    const Eigen::Vector3d b(v[5], v[6], v[7]);
    const double det = a.determinant();
    if (std::abs(det) > 1e-14 * std::abs(v[0] * v[2] * v[4]) + 1e-300) coef = a.inverse() * b;
    else coef[0] = v[5] / v[0];
  }
  if (cost) {
    // sum (theta - poly)^2 = sum theta^2 - 2 coef.b + coef^T A coef = sum theta^2 - coef.b
    // at the least-squares solution.
    const double c = v[8] - (coef[0] * v[5] + coef[1] * v[6] + coef[2] * v[7]);
    *cost = std::max(c, 0.0);
  }
  return coef;
}

void AngleSegmentation::extendTo(int segments) {
  const std::size_t m = s_.size();
  const std::size_t w = m + 1;
  while (static_cast<int>(cost_.size()) < segments) {
    const std::size_t k = cost_.size();  // building layer k (k + 1 pieces)
    std::vector<double> cost(w, 1e300);
    std::vector<int> back(w, -1);
    for (std::size_t j = 1; j <= m; ++j) {
      if (k == 0) {
        cost[j] = pieceCosts_[j];
        back[j] = 0;
        continue;
      }
      for (std::size_t i = 1; i < j; ++i) {
        const double prev = cost_[k - 1][i];
        if (prev >= 1e299) continue;
        const double c = prev + pieceCosts_[i * w + j];
        if (c < cost[j]) {
          cost[j] = c;
          back[j] = static_cast<int>(i);
        }
      }
    }
    cost_.push_back(std::move(cost));
    back_.push_back(std::move(back));
  }
}

AngleBasisCurve AngleSegmentation::initialCurve(int segments) {
  segments = std::clamp(segments, 1, maxSegments());
  extendTo(segments);
  const int m = static_cast<int>(s_.size());
  // Break sample indices b_0 = 0 < ... < b_N = m.
  std::vector<int> breaks(static_cast<std::size_t>(segments) + 1);
  breaks.back() = m;
  for (int k = segments - 1, j = m; k >= 0; --k) {
    int i = back_[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)];
    if (i < 0) i = 0;  // unreachable layer: fall back to even splits below
    breaks[static_cast<std::size_t>(k)] = i;
    j = i;
  }
  bool valid = breaks.front() == 0;
  for (int k = 0; k < segments; ++k) valid = valid && breaks[k + 1] > breaks[k];
  if (!valid)
    for (int k = 0; k <= segments; ++k) breaks[k] = static_cast<int>(std::lround(double(k) * m / segments));
  std::vector<double> lengths;
  for (int k = 0; k < segments; ++k)
    lengths.push_back(knots_[static_cast<std::size_t>(breaks[k + 1])] - knots_[static_cast<std::size_t>(breaks[k])]);
  for (double& l : lengths) l = std::max(l, 1e-9 * knots_.back());
  // With the breaks chosen, theta(s) = theta0 + sum_j c_j G_j(s) is linear in (theta0, c): fit
  // it to the angle samples by least squares, with a small ridge on c (relative to the data
  // scale) so that short noisy pieces cannot produce wild curvatures.
  const std::size_t mc = coordinateCount(model_, lengths.size());
  const AngleBasisCurve shape(model_, origin_, 0.0, lengths, std::vector<double>(mc, 0.0));
  const Eigen::Index cols = static_cast<Eigen::Index>(mc + 1);
  Eigen::MatrixXd ata = Eigen::MatrixXd::Zero(cols, cols);
  Eigen::VectorXd atb = Eigen::VectorXd::Zero(cols);
  Eigen::VectorXd row(cols);
  for (std::size_t i = 0; i < s_.size(); ++i) {
    row[0] = 1.0;
    for (std::size_t j = 0; j < mc; ++j) row[static_cast<Eigen::Index>(j + 1)] = shape.basisIntegral(j, s_[i]);
    ata.selfadjointView<Eigen::Lower>().rankUpdate(row);
    atb += row * theta_[i];
  }
  ata = ata.selfadjointView<Eigen::Lower>();
  const double ridge = 1e-6 * (ata.trace() / static_cast<double>(cols) + 1e-300);
  for (Eigen::Index j = 1; j < cols; ++j) ata(j, j) += ridge;
  const Eigen::VectorXd x = ata.ldlt().solve(atb);
  const double theta0 = x.allFinite() ? x[0] : theta_.front();
  std::vector<double> coords(mc, 0.0);
  if (x.allFinite())
    for (std::size_t j = 0; j < mc; ++j) coords[j] = x[static_cast<Eigen::Index>(j + 1)];
  return AngleBasisCurve(model_, origin_, theta0, std::move(lengths), std::move(coords));
}

}  // namespace sc::fit_detail
