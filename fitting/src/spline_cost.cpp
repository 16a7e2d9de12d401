// The spline cost (see spline_cost.h).
#include "spline_cost.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <numbers>

namespace sc::fitting::detail {
using namespace sc::geometry;
namespace {

// Weight of the closure penalty residuals relative to a point residual (normalized units).
constexpr double kClosureWeight = 10.0;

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

// The residual of an interior point is its distance to the curve, signed by the normal: at
// a foot inside the curve d = r - P is normal (n . d = +-|d|); at a foot clamped to an end
// it is not, and the distance is |d|. Its gradient is the direction times dr/dp at the fixed
// foot (the envelope theorem).
Vec2 distanceDirection(const CurvePoint& q, const Vec2& point) {
  const Vec2 n = perp(q.t);
  if (!q.clamped) return n;
  const Vec2 d = q.r - point;
  const double len = d.norm();
  return len > 0.0 ? Vec2(d / len) : n;
}
double signedDistance(const CurvePoint& q, const Vec2& point) {
  return distanceDirection(q, point).dot(q.r - point);
}

}  // namespace

SplineCost::SplineCost(const std::vector<Vec2>& points, CurveModel model, bool closed,
                       std::size_t elements, std::size_t parameters, double turns,
                       std::vector<double> feet, bool fixedFeet)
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

bool SplineCost::evaluate(const double* parameters, double* residuals, double* jacobian) const {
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
      foot_[i] = model_ == CurveModel::Polyline
                     ? projectFoot(curve, points_[i], warm_[i], 4)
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

// foot_[i] = the curve point at abscissa warm_[i] and part_[i] its element's tangent
// moments up to it, for all i, and full_[e] the moments of every element, by one sweep
// along the curve: the tangent integrated over the intervals between consecutive abscissae
// from each element's start node (one Gauss pass per interval instead of a Fresnel
// evaluation). Projection then moves each foot and its moments a little (refineFoot).
void SplineCost::sweepPoints(const AngleBasisCurve& curve) const {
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

void SplineCost::closureJacobian(const AngleBasisCurve& curve, const CurveJacobian& cj,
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
  jac.row(row + 2) =
      closeAngle ? Eigen::RowVectorXd(kClosureWeight * a) : Eigen::RowVectorXd::Zero(a.size());
}

}  // namespace sc::fitting::detail
