// The fit's parameters and the curve Jacobian (see curve_jacobian.h).
#include "curve_jacobian.h"

#include <cmath>
#include <utility>

namespace sc::fitting::detail {
using namespace sc::geometry;

CurveJacobian::CurveJacobian(const AngleBasisCurve& curve, bool closed,
                             const std::vector<Moments>& full)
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
      const Vec2 d = tangents_[e] - ((k[e + 1] - k[e]) / (2.0 * l * l)) * perp(f.t2) -
                     mean * perp(nodes[e + 1]);
      lengthAffine_[e] = {l * d, l * mean};
    } else {
      coordAffine_[e] = {perp(f.t1) - l * perp(nodes[e + 1]), l};
      lengthAffine_[e] = {l * (tangents_[e] - k[e] * perp(nodes[e + 1])), l * k[e]};
    }
  }
}

std::size_t CurveJacobian::coordinateParams() const {
  const std::size_t m = curve_.coordinateCount();
  return (closed_ && curve_.model() == CurveModel::Clothoid) ? m - 1 : m;
}

void CurveJacobian::position(std::size_t ep, double u, bool atEnd, const Vec2& r,
                             const Moments& part,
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

void CurveJacobian::endAngle(Eigen::Ref<Eigen::RowVectorXd> row) const {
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

AngleBasisCurve unpackParameters(const Eigen::Ref<const Eigen::VectorXd>& p, CurveModel model,
                                 bool closed, std::size_t elements) {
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
  const Moments part =
      curve.model() == CurveModel::Polyline ? Moments{} : tangentMoments(curve.element(element), u);
  cj.position(element, u, atEnd, r, part, jac);
  return jac;
}

}  // namespace sc::fitting::detail
