#include "superclothoid/geometry/curve.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "superclothoid/geometry/gauss_legendre.h"

namespace sc::geometry {
namespace {

// The 10-point Gauss-Legendre rule on [0, 1].
constexpr int kGaussPoints = 10;
using Gauss = GaussLegendre<kGaussPoints>;
// Largest tangent turn per quadrature interval (radians): with 10 Gauss points the rule is
// then exact to rounding for the analytic integrands of the Jacobian.
constexpr double kMaxTurnPerInterval = 0.5;

void requireFinite(double v, const char* what) {
  if (!std::isfinite(v)) throw std::invalid_argument(std::string(what) + " is not finite");
}

void requireFiniteValues(const Vec2& origin, double startAngle,
                         std::span<const double> coordinates) {
  requireFinite(origin.x(), "r0.x");
  requireFinite(origin.y(), "r0.y");
  requireFinite(startAngle, "theta0");
  for (double c : coordinates) requireFinite(c, "a curve coordinate");
}

}  // namespace

std::string_view curveModelName(CurveModel model) {
  switch (model) {
    case CurveModel::Clothoid: return "clothoid";
    case CurveModel::Arcs: return "arcs";
    case CurveModel::Polyline: return "polyline";
  }
  return "clothoid";
}

std::optional<CurveModel> parseCurveModel(std::string_view name) {
  if (name == "clothoid" || name == "super-clothoid") return CurveModel::Clothoid;
  if (name == "arcs" || name == "super-circle") return CurveModel::Arcs;
  if (name == "polyline" || name == "rigid-chain") return CurveModel::Polyline;
  return std::nullopt;
}

std::size_t coordinateCount(CurveModel model, std::size_t elementCount) {
  switch (model) {
    case CurveModel::Clothoid: return elementCount + 1;
    case CurveModel::Arcs: return elementCount;
    case CurveModel::Polyline: return elementCount == 0 ? 0 : elementCount - 1;
  }
  return 0;
}

AngleBasisCurve::AngleBasisCurve()
    : AngleBasisCurve(CurveModel::Clothoid, Vec2(0, 0), 0.0, {1.0}, {0.0, 0.0}) {}

AngleBasisCurve::AngleBasisCurve(CurveModel model, Vec2 origin, double startAngle,
                                 std::vector<double> lengths, std::vector<double> coordinates)
    : model_(model),
      origin_(origin),
      startAngle_(startAngle),
      lengths_(std::move(lengths)),
      coordinates_(std::move(coordinates)) {
  validate(model_, lengths_, coordinates_.size());
  rebuild();
}

void AngleBasisCurve::assign(Vec2 origin, double startAngle, std::span<const double> lengths,
                             std::span<const double> coordinates) {
  // Before any change, so that a throw leaves *this as it was (rebuild checks the values again).
  validate(model_, lengths, coordinates.size());
  requireFiniteValues(origin, startAngle, coordinates);
  origin_ = origin;
  startAngle_ = startAngle;
  lengths_.assign(lengths.begin(), lengths.end());
  coordinates_.assign(coordinates.begin(), coordinates.end());
  rebuild();
}

void AngleBasisCurve::validate(CurveModel model, std::span<const double> lengths,
                               std::size_t coordinateCount) {
  if (lengths.empty()) throw std::invalid_argument("a curve needs at least one element");
  for (double l : lengths) {
    if (!std::isfinite(l) || !(l > 0.0))
      throw std::invalid_argument("element lengths must be finite and > 0, got " +
                                  std::to_string(l));
  }
  const std::size_t expected = sc::geometry::coordinateCount(model, lengths.size());
  if (coordinateCount != expected)
    throw std::invalid_argument(std::string(curveModelName(model)) + " with " +
                                std::to_string(lengths.size()) + " elements needs " +
                                std::to_string(expected) + " coordinates, got " +
                                std::to_string(coordinateCount));
}

void AngleBasisCurve::setCoordinates(std::vector<double> coordinates) {
  if (coordinates.size() != coordinates_.size())
    throw std::invalid_argument("coordinate count changed from " +
                                std::to_string(coordinates_.size()) + " to " +
                                std::to_string(coordinates.size()));
  coordinates_ = std::move(coordinates);
  rebuild();
}

void AngleBasisCurve::setOrigin(const Vec2& origin) {
  origin_ = origin;
  rebuild();
}

void AngleBasisCurve::setStartAngle(double startAngle) {
  startAngle_ = startAngle;
  rebuild();
}

Eigen::VectorXd AngleBasisCurve::generalizedCoordinates() const {
  const std::size_t m = coordinates_.size();
  Eigen::VectorXd q(m + 3);
  for (std::size_t j = 0; j < m; ++j) q[j] = coordinates_[j];
  q[m] = startAngle_;
  q[m + 1] = origin_.x();
  q[m + 2] = origin_.y();
  return q;
}

void AngleBasisCurve::setGeneralizedCoordinates(const Eigen::VectorXd& q) {
  const std::size_t m = coordinates_.size();
  if (static_cast<std::size_t>(q.size()) != m + 3)
    throw std::invalid_argument("generalized coordinate vector has the wrong size");
  coordinates_.assign(q.data(), q.data() + m);
  startAngle_ = q[m];
  origin_ = Vec2(q[m + 1], q[m + 2]);
  rebuild();
}

void AngleBasisCurve::rebuild() {
  requireFiniteValues(origin_, startAngle_, coordinates_);

  const std::size_t n = lengths_.size();
  nodes_.resize(n + 1);
  nodePositions_.resize(n + 1);
  elements_.resize(n);
  nodes_[0] = 0.0;
  nodePositions_[0] = origin_;
  double theta = startAngle_;
  for (std::size_t e = 0; e < n; ++e) {
    ClothoidElement& el = elements_[e];
    el.start = nodePositions_[e];
    el.length = lengths_[e];
    switch (model_) {
      case CurveModel::Clothoid:
        el.curvature = coordinates_[e];
        el.curvatureSlope = (coordinates_[e + 1] - coordinates_[e]) / lengths_[e];
        break;
      case CurveModel::Arcs:
        el.curvature = coordinates_[e];
        el.curvatureSlope = 0.0;
        break;
      case CurveModel::Polyline:
        if (e > 0) theta += coordinates_[e - 1];
        el.curvature = 0.0;
        el.curvatureSlope = 0.0;
        break;
    }
    el.startAngle = theta;
    theta = el.endAngle();
    nodes_[e + 1] = nodes_[e] + lengths_[e];
    nodePositions_[e + 1] = el.end();
  }
}

double AngleBasisCurve::nodeAngle(std::size_t j) const {
  if (j < elements_.size()) return elements_[j].startAngle;
  return elements_.back().endAngle();
}

std::size_t AngleBasisCurve::elementAt(double s) const {
  if (!(s > 0.0)) return 0;
  const auto it = std::upper_bound(nodes_.begin() + 1, nodes_.end() - 1, s);
  return static_cast<std::size_t>(it - (nodes_.begin() + 1));
}

double AngleBasisCurve::angle(double s) const {
  const std::size_t e = elementAt(s);
  return elements_[e].angle(s - nodes_[e]);
}

double AngleBasisCurve::curvature(double s) const {
  const std::size_t e = elementAt(s);
  return elements_[e].curvatureAt(s - nodes_[e]);
}

Vec2 AngleBasisCurve::position(double s) const {
  const std::size_t e = elementAt(s);
  return elements_[e].position(s - nodes_[e]);
}

std::vector<Vec2> AngleBasisCurve::sample(std::size_t count) const {
  count = std::max<std::size_t>(count, 2);
  std::vector<Vec2> points(count);
  const double total = length();
  for (std::size_t i = 0; i < count; ++i) {
    const double s = total * static_cast<double>(i) / static_cast<double>(count - 1);
    points[i] = position(s);
  }
  points.back() = nodePositions_.back();
  return points;
}

BoundingBox AngleBasisCurve::boundingBox() const {
  BoundingBox box{origin_, origin_};
  constexpr double kQuarter = 0.5 * std::numbers::pi;
  for (const ClothoidElement& el : elements_) {
    box.extend(el.start);
    box.extend(el.end());
    // Interior extrema: theta(u) = m pi / 2. theta is quadratic in u.
    const double a = 0.5 * el.curvatureSlope;
    const double b = el.curvature;
    double lo = std::min(el.startAngle, el.endAngle());
    double hi = std::max(el.startAngle, el.endAngle());
    if (a != 0.0) {
      const double uv = -b / (2.0 * a);
      if (uv > 0.0 && uv < el.length) {
        lo = std::min(lo, el.angle(uv));
        hi = std::max(hi, el.angle(uv));
      }
    }
    for (double m = std::ceil(lo / kQuarter); m * kQuarter <= hi; m += 1.0) {
      const double target = m * kQuarter - el.startAngle;  // a u^2 + b u = target
      double roots[2];
      int count = 0;
      if (a == 0.0) {
        if (b != 0.0) roots[count++] = target / b;
      } else {
        const double disc = b * b + 4.0 * a * target;
        if (disc >= 0.0) {
          const double sq = std::sqrt(disc);
          const double qq = -0.5 * (b + std::copysign(sq, b));  // stable quadratic roots
          if (qq != 0.0) {
            roots[count++] = qq / a;
            roots[count++] = -target / qq;
          } else {
            roots[count++] = 0.0;
          }
        }
      }
      for (int r = 0; r < count; ++r)
        if (roots[r] > 0.0 && roots[r] < el.length) box.extend(el.position(roots[r]));
    }
  }
  return box;
}

double AngleBasisCurve::basisValue(std::size_t j, double s) const {
  const std::size_t n = elements_.size();
  switch (model_) {
    case CurveModel::Clothoid: {
      // Hat function at node j: rises on element j-1, falls on element j.
      if (j > 0 && s >= nodes_[j - 1] && s <= nodes_[j])
        return (s - nodes_[j - 1]) / lengths_[j - 1];
      if (j < n && s >= nodes_[j] && s <= nodes_[j + 1]) return (nodes_[j + 1] - s) / lengths_[j];
      return 0.0;
    }
    case CurveModel::Arcs: return (s >= nodes_[j] && s <= nodes_[j + 1]) ? 1.0 : 0.0;
    case CurveModel::Polyline: return 0.0;
  }
  return 0.0;
}

double AngleBasisCurve::basisIntegral(std::size_t j, double s) const {
  const std::size_t n = elements_.size();
  switch (model_) {
    case CurveModel::Clothoid: {
      double g = 0.0;
      if (j > 0) {
        const double l = lengths_[j - 1];
        const double u = std::clamp(s - nodes_[j - 1], 0.0, l);
        g += 0.5 * u * u / l;
      }
      if (j < n) {
        const double l = lengths_[j];
        const double u = std::clamp(s - nodes_[j], 0.0, l);
        g += u - 0.5 * u * u / l;
      }
      return g;
    }
    case CurveModel::Arcs: return std::clamp(s - nodes_[j], 0.0, lengths_[j]);
    case CurveModel::Polyline: return s >= nodes_[j + 1] ? 1.0 : 0.0;
  }
  return 0.0;
}

AngleBasisCurve::Jacobian AngleBasisCurve::positionJacobian(double s) const {
  const std::size_t m = coordinates_.size();
  Jacobian jac = Jacobian::Zero(2, static_cast<Eigen::Index>(m + 3));
  const Vec2 r = position(s);
  jac.col(static_cast<Eigen::Index>(m)) = perp(r - origin_);
  jac(0, static_cast<Eigen::Index>(m + 1)) = 1.0;
  jac(1, static_cast<Eigen::Index>(m + 2)) = 1.0;
  const double sc = std::clamp(s, 0.0, length());

  if (model_ == CurveModel::Polyline) {
    // G_j is the unit step at node j+1: column = R (r(s) - r(s_{j+1})) for s > s_{j+1}.
    for (std::size_t j = 0; j < m; ++j)
      if (s > nodes_[j + 1])
        jac.col(static_cast<Eigen::Index>(j)) = perp(r - nodePositions_[j + 1]);
    return jac;
  }

  // Column j = R int_0^s (r(s) - r(s')) F_j(s') ds' (integration by parts of
  // int n G_j). F_j is a polynomial on each element, so integrate element by element over
  // [s_{e-1}, min(s, s_e)] with Gauss-Legendre, splitting where the tangent turns a lot.
  for (std::size_t e = 0; e < elements_.size() && nodes_[e] < sc; ++e) {
    const ClothoidElement& el = elements_[e];
    const double uEnd = std::min(sc, nodes_[e + 1]) - nodes_[e];
    const double turn =
        std::abs(el.curvature) * uEnd + 0.5 * std::abs(el.curvatureSlope) * uEnd * uEnd;
    const int pieces = std::clamp(static_cast<int>(std::ceil(turn / kMaxTurnPerInterval)), 1, 256);
    const double h = uEnd / pieces;
    Vec2 left(0, 0);   // int (r(s) - r(s')) * (1 - u/l)   (falling part, coordinate e)
    Vec2 right(0, 0);  // int (r(s) - r(s')) * (u/l)       (rising part, coordinate e+1)
    Vec2 flat(0, 0);   // int (r(s) - r(s'))               (arcs)
    for (int p = 0; p < pieces; ++p) {
      for (int g = 0; g < kGaussPoints; ++g) {
        const double u = (p + Gauss::nodes[g]) * h;
        const Vec2 d = (r - el.position(u)) * (Gauss::weights[g] * h);
        flat += d;
        const double w = u / el.length;
        right += d * w;
        left += d * (1.0 - w);
      }
    }
    if (model_ == CurveModel::Arcs) {
      jac.col(static_cast<Eigen::Index>(e)) += perp(flat);
    } else {
      jac.col(static_cast<Eigen::Index>(e)) += perp(left);
      jac.col(static_cast<Eigen::Index>(e + 1)) += perp(right);
    }
  }
  return jac;
}

Eigen::RowVectorXd AngleBasisCurve::angleJacobian(double s) const {
  const std::size_t m = coordinates_.size();
  Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(static_cast<Eigen::Index>(m + 3));
  for (std::size_t j = 0; j < m; ++j) row[static_cast<Eigen::Index>(j)] = basisIntegral(j, s);
  row[static_cast<Eigen::Index>(m)] = 1.0;
  return row;
}

AngleBasisCurve AngleBasisCurve::mapped(double scale, bool flipY, const Vec2& offset) const {
  if (!(scale > 0.0) || !std::isfinite(scale))
    throw std::invalid_argument("curve mapping scale must be finite and > 0");
  const double sign = flipY ? -1.0 : 1.0;
  std::vector<double> lengths = lengths_;
  for (double& l : lengths) l *= scale;
  std::vector<double> coords = coordinates_;
  const double coordScale = model_ == CurveModel::Polyline ? sign : sign / scale;
  for (double& c : coords) c *= coordScale;
  const Vec2 origin(scale * origin_.x() + offset.x(), sign * scale * origin_.y() + offset.y());
  return AngleBasisCurve(model_, origin, sign * startAngle_, std::move(lengths), std::move(coords));
}

AngleBasisCurve AngleBasisCurve::reversed() const {
  std::vector<double> lengths(lengths_.rbegin(), lengths_.rend());
  std::vector<double> coords(coordinates_.rbegin(), coordinates_.rend());
  for (double& c : coords) c = -c;
  return AngleBasisCurve(model_, nodePositions_.back(),
                         nodeAngle(elements_.size()) + std::numbers::pi, std::move(lengths),
                         std::move(coords));
}

}  // namespace sc::geometry
