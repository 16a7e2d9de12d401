#include "superclothoid/geometry/curve.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "superclothoid/geometry/curve_limits.h"
#include "superclothoid/geometry/gauss_legendre.h"
#include "superclothoid/geometry/input_error.h"
#include "superclothoid/geometry/limits.h"

namespace sc::geometry {
namespace {

// The 10-point Gauss-Legendre rule on [0, 1].
constexpr int kGaussPoints = 10;
using Gauss = GaussLegendre<kGaussPoints>;
// Largest tangent turn per quadrature interval (radians): with 10 Gauss points the rule is
// then exact to rounding for the analytic integrands of the Jacobian.
constexpr double kMaxTurnPerInterval = 0.5;
// Intervals per element: enough for every element within the turning limit (limits.h).
constexpr int kMaxIntervals =
    static_cast<int>(limits::kGeometryMaxElementTurning / kMaxTurnPerInterval);
static_assert(kMaxIntervals * kMaxTurnPerInterval >= limits::kGeometryMaxElementTurning);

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

// The bounding box of a spiral: the part [ua, ub] of an element on which the curvature keeps
// one sign, so that |kappa| is linear and theta monotone (docs/DESIGN.md, 3). Walking from
// the end of smaller |kappa| (the outer end), the turning is tau(t) = k0 t + g t^2 / 2
// (k0 = |kappa| there, g = |kappa'|), and the extrema of x and y are where theta crosses a
// multiple of pi / 2. They are found exactly over the first kExactBoxTurning of turning; the
// rest of the spiral lies inside the osculating circle at that point (Tait-Kneser: the
// osculating circles of an arc of monotone curvature are nested), whose box bounds it. So the
// work is bounded whatever the turning, and the box is exact up to that turning.
constexpr double kExactBoxTurning = 8.0 * std::numbers::pi;  // four turns

void extendBySpiral(const ClothoidElement& el, double ua, double ub, BoundingBox& box) {
  const double ka = el.curvatureAt(ua), kb = el.curvatureAt(ub);
  const bool fromStart = std::abs(ka) <= std::abs(kb);
  const double outer = fromStart ? ua : ub;
  const double walk = fromStart ? 1.0 : -1.0;  // du/dt
  const double k0 = std::abs(fromStart ? ka : kb);
  const double g = std::abs(el.curvatureSlope);
  const double span = ub - ua;
  const double total = span * (k0 + 0.5 * g * span);
  if (!(total > 0.0)) return;                            // straight
  const double kappaSign = ka + kb >= 0.0 ? 1.0 : -1.0;  // one sign on [ua, ub]
  // dtheta/dt along the walk has the sign of kappa du/dt.
  const double turnSign = kappaSign * walk;
  // t(tau): the root of g t^2 / 2 + k0 t - tau = 0 without cancellation.
  auto abscissa = [&](double tau) {
    const double t = 2.0 * tau / (k0 + std::sqrt(std::max(0.0, k0 * k0 + 2.0 * g * tau)));
    return std::clamp(outer + walk * t, ua, ub);
  };
  constexpr double kQuarter = 0.5 * std::numbers::pi;
  const double exact = std::min(total, kExactBoxTurning);
  // The angle at the outer end reduced to (-pi, pi] (as accurate as the angle itself, and
  // defined for any angle, even one too large to mean anything: refused at the input).
  const Vec2 tangent = el.tangent(outer);
  const double theta0 = std::atan2(tangent.y(), tangent.x());
  // Turning to the first multiple of pi / 2 ahead of theta0, in [0, pi / 2].
  double first = turnSign > 0.0 ? kQuarter * std::ceil(theta0 / kQuarter) - theta0
                                : theta0 - kQuarter * std::floor(theta0 / kQuarter);
  if (!(first >= 0.0 && first <= kQuarter)) first = 0.0;
  constexpr int kMaxCrossings = static_cast<int>(kExactBoxTurning / kQuarter) + 2;
  for (int m = 0; m < kMaxCrossings; ++m) {
    const double tau = first + m * kQuarter;
    if (tau > exact) break;
    box.extend(el.position(abscissa(tau)));
  }
  if (total <= kExactBoxTurning) return;
  const double u = abscissa(kExactBoxTurning);
  const double kappa = el.curvatureAt(u);
  const Vec2 centre = el.position(u) + perp(el.tangent(u)) / kappa;
  const double radius = 1.0 / std::abs(kappa);
  box.extend(centre - Vec2(radius, radius));
  box.extend(centre + Vec2(radius, radius));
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

double elementTurning(const ClothoidElement& el) {
  // theta(u) - theta(0) = curvature u + curvatureSlope u^2 / 2, monotone on each side of the
  // zero of the curvature, u* = -curvature / curvatureSlope.
  auto swept = [&](double u) { return u * (el.curvature + 0.5 * el.curvatureSlope * u); };
  if (el.curvatureSlope != 0.0) {
    const double zero = -el.curvature / el.curvatureSlope;
    if (zero > 0.0 && zero < el.length)
      return std::abs(swept(zero)) + std::abs(swept(el.length) - swept(zero));
  }
  return std::abs(swept(el.length));
}

std::optional<CurveLimitViolation> checkCurveLimits(CurveModel model, const Vec2& origin,
                                                    double startAngle,
                                                    std::span<const double> lengths,
                                                    std::span<const double> coordinates) {
  using namespace sc::limits;
  auto violation = [](std::string field, std::optional<std::size_t> index, std::string what) {
    return CurveLimitViolation{std::move(field), index, std::move(what)};
  };
  auto beyond = [](double value, double limit) { return !(std::abs(value) <= limit); };
  const char* axes[] = {"x", "y"};
  for (int i = 0; i < 2; ++i)
    if (beyond(origin[i], kGeometryMaxCoordinate))
      return violation("r0", i,
                       std::string("expected |") + axes[i] +
                           "| <= " + readableNumber(kGeometryMaxCoordinate) +
                           " (the coordinate limit), got " + readableNumber(origin[i]));
  if (beyond(startAngle, kGeometryMaxAngle))
    return violation("theta0", std::nullopt,
                     "expected |theta0| <= " + readableNumber(kGeometryMaxAngle) +
                         " rad (the angle limit: beyond it an angle has no meaningful value in "
                         "double precision), got " +
                         readableNumber(startAngle));
  double total = 0.0;
  for (std::size_t e = 0; e < lengths.size(); ++e) {
    if (beyond(lengths[e], kGeometryMaxCurveLength))
      return violation("lengths", e,
                       "expected an element length <= " + readableNumber(kGeometryMaxCurveLength) +
                           " (the length limit), got " + readableNumber(lengths[e]));
    total += lengths[e];
  }
  if (beyond(total, kGeometryMaxCurveLength))
    return violation("lengths", std::nullopt,
                     "expected a total length <= " + readableNumber(kGeometryMaxCurveLength) +
                         " (the length limit), got " + readableNumber(total));
  for (std::size_t e = 0; e < lengths.size(); ++e)
    if (!(lengths[e] >= kGeometryMinRelativeElementLength * total))
      return violation(
          "lengths", e,
          "expected an element length >= " + readableNumber(kGeometryMinRelativeElementLength) +
              " of the curve's length " + readableNumber(total) + ", got " +
              readableNumber(lengths[e]));
  // The elements as rebuild() makes them: their turning and the angle at every node.
  double theta = startAngle;
  for (std::size_t e = 0; e < lengths.size(); ++e) {
    ClothoidElement el;
    el.length = lengths[e];
    std::size_t last = e;  // the coordinate that ends the element, named when its end fails
    switch (model) {
      case CurveModel::Clothoid:
        el.curvature = coordinates[e];
        el.curvatureSlope = (coordinates[e + 1] - coordinates[e]) / lengths[e];
        last = e + 1;
        break;
      case CurveModel::Arcs: el.curvature = coordinates[e]; break;
      case CurveModel::Polyline:
        if (e > 0) {
          theta += coordinates[e - 1];
          if (beyond(theta, kGeometryMaxAngle))
            return violation("kappa", e - 1,
                             "the tangent angle after this joint is " + readableNumber(theta) +
                                 " rad, beyond the angle limit " +
                                 readableNumber(kGeometryMaxAngle) + " rad");
        }
        break;
    }
    el.startAngle = theta;
    const double turning = elementTurning(el);
    if (beyond(turning, kGeometryMaxElementTurning))
      return violation("kappa", e,
                       "element " + std::to_string(e) + " (length " + readableNumber(el.length) +
                           ") turns by " + readableNumber(turning) + " rad, beyond the limit of " +
                           readableNumber(kGeometryMaxElementTurning) +
                           " rad per element (the turning limit)");
    theta = el.endAngle();
    if (model != CurveModel::Polyline && beyond(theta, kGeometryMaxAngle))
      return violation("kappa", last,
                       "the tangent angle at node " + std::to_string(e + 1) + " is " +
                           readableNumber(theta) + " rad, beyond the angle limit " +
                           readableNumber(kGeometryMaxAngle) + " rad");
  }
  return std::nullopt;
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
  for (const ClothoidElement& el : elements_) {
    box.extend(el.start);
    box.extend(el.end());
    // theta is monotone on each side of the zero of the curvature (docs/DESIGN.md, 3).
    double zero = -1.0;
    if (el.curvatureSlope != 0.0) zero = -el.curvature / el.curvatureSlope;
    if (zero > 0.0 && zero < el.length) {
      extendBySpiral(el, 0.0, zero, box);
      extendBySpiral(el, zero, el.length, box);
    } else {
      extendBySpiral(el, 0.0, el.length, box);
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
    const int pieces =
        std::clamp(static_cast<int>(std::ceil(turn / kMaxTurnPerInterval)), 1, kMaxIntervals);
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
