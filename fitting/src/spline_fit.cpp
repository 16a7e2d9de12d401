// The least-squares spline fit: segmentation of the tangent-angle profile (initial guess) and
// the Ceres problem over (r0, theta0, c, log l) with point-to-curve residuals.
//
// Residuals. For a fitted point P with foot s (the nearest curve point, re-projected by Newton
// at every evaluation, warm-started from the previous one) the residual is the signed normal
// distance n(s) . (r(s) - P). Because s minimizes |r(s) - P|, its derivative with respect to
// any curve parameter p is n . dr/dp at fixed s (the envelope theorem; the tangential part of
// a moving foot drops out), which is the "tangent distance" Gauss-Newton model of curve
// fitting. The two ends of the stroke are tied to the curve's ends with 2D residuals
// r(0) - P_0 and r(L) - P_last, as is any point whose foot is clamped at an end.
//
// Jacobians are analytic. dr/d(c, theta0, r0) is the column formula of DESIGN.md section 4,
// int_0^s n G_j ds', evaluated from three tangent moments int t u^k du (k = 0, 1, 2) per
// element and per point (one 10-point Gauss pass each), the same quantity as
// AngleBasisCurve::positionJacobian (the tests compare them) but shared by all points.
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
#include <numbers>

#include <Eigen/Dense>
#include <ceres/ceres.h>

#include "fit_internal.h"

namespace sc::fit_detail {
namespace {

constexpr int kGaussPoints = 10;
constexpr double kGaussNodes[kGaussPoints] = {
    0.013046735741414128, 0.067468316655507732, 0.16029521585048778, 0.28330230293537639,
    0.42556283050918442,  0.57443716949081558,  0.71669769706462361, 0.83970478414951222,
    0.93253168334449232,  0.98695326425858587};
constexpr double kGaussWeights[kGaussPoints] = {
    0.033335672154344069, 0.074725674575290297, 0.10954318125799102, 0.13463335965499818,
    0.14776211235737644,  0.14776211235737644,  0.13463335965499818, 0.10954318125799102,
    0.074725674575290297, 0.033335672154344069};
// Largest tangent turn per Gauss interval (radians): the 10-point rule is then exact to
// rounding for the smooth moment integrands (as in geometry/src/curve.cpp).
constexpr double kMaxTurnPerInterval = 0.5;
// Weight of the closure penalty residuals relative to a point residual (normalized units).
constexpr double kClosureWeight = 10.0;

struct Moments {
  Vec2 t0{0, 0}, t1{0, 0}, t2{0, 0};  // int_0^u t(u') u'^k du'
};

Moments tangentMoments(const ClothoidElement& el, double u) {
  Moments m;
  if (!(u > 0.0)) return m;
  const double turn = std::abs(el.curvature) * u + 0.5 * std::abs(el.curvatureSlope) * u * u;
  const int pieces = std::clamp(static_cast<int>(std::ceil(turn / kMaxTurnPerInterval)), 1, 4096);
  const double h = u / pieces;
  for (int p = 0; p < pieces; ++p) {
    for (int g = 0; g < kGaussPoints; ++g) {
      const double x = (p + kGaussNodes[g]) * h;
      const double w = kGaussWeights[g] * h;
      const Vec2 t = unitVector(el.angle(x));
      m.t0 += w * t;
      m.t1 += (w * x) * t;
      m.t2 += (w * x * x) * t;
    }
  }
  return m;
}

// Per-curve data shared by all point Jacobians.
class CurveJacobian {
 public:
  CurveJacobian(const AngleBasisCurve& curve, bool closed) : curve_(curve), closed_(closed) {
    const std::size_t n = curve.elementCount();
    full_.resize(n);
    if (curve.model() != CurveModel::Polyline)
      for (std::size_t e = 0; e < n; ++e) full_[e] = tangentMoments(curve.element(e), curve.lengths()[e]);
  }

  std::size_t coordinateParams() const {
    const std::size_t m = curve_.coordinateCount();
    return (closed_ && curve_.model() == CurveModel::Clothoid) ? m - 1 : m;
  }
  std::size_t parameterCount() const { return 3 + coordinateParams() + curve_.elementCount(); }

  // dr/dp at (element e, local u) into jac (2 x P). r is the position there.
  void position(std::size_t ep, double u, bool atEnd, const Vec2& r,
                Eigen::Ref<Eigen::Matrix<double, 2, Eigen::Dynamic>> jac) const {
    const AngleBasisCurve& c = curve_;
    const std::size_t n = c.elementCount();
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
    const Moments part =
        c.model() == CurveModel::Polyline ? Moments{} : tangentMoments(own, u);

    switch (c.model()) {
      case CurveModel::Clothoid: {
        auto ginf = [&](std::size_t j) {
          return 0.5 * ((j > 0 ? lengths[j - 1] : 0.0) + (j < n ? lengths[j] : 0.0));
        };
        auto base = [&](std::size_t j) { return j > 0 ? 0.5 * lengths[j - 1] : 0.0; };
        // R int over element e of t G_j for j = e (falling side) and j = e + 1 (rising side).
        auto fallFull = [&](std::size_t e) {
          const Moments& f = full_[e];
          return perp(base(e) * f.t0 + f.t1 - f.t2 / (2.0 * lengths[e]));
        };
        auto riseFull = [&](std::size_t e) { return perp(full_[e].t2 / (2.0 * lengths[e])); };
        for (std::size_t j = 0; j <= std::min(ep + 1, m - 1); ++j) {
          Vec2 col(0, 0);
          if (j < ep) {
            if (j >= 1) col += riseFull(j - 1);
            col += fallFull(j) + ginf(j) * perp(r - nodes[j + 1]);
          } else if (j == ep) {
            if (j >= 1) col += riseFull(j - 1);
            col += perp(base(j) * part.t0 + part.t1 - part.t2 / (2.0 * lengths[j]));
          } else {  // j == ep + 1
            col += perp(part.t2 / (2.0 * lengths[ep]));
          }
          jac.col(coordCol(j)) += col;
        }
        for (std::size_t e = 0; e <= ep; ++e) {
          const double l = lengths[e];
          const double dk = k[e + 1] - k[e];
          Vec2 d(0, 0);
          if (e < ep) {
            const ClothoidElement& el = c.element(e);
            d = el.tangent(l) - (dk / (2.0 * l * l)) * perp(full_[e].t2) +
                (0.5 * (k[e] + k[e + 1])) * perp(r - nodes[e + 1]);
          } else {
            d = -(dk / (2.0 * l * l)) * perp(part.t2);
            if (atEnd) d += own.tangent(u);
          }
          jac.col(static_cast<Eigen::Index>(len0 + e)) = l * d;
        }
        break;
      }
      case CurveModel::Arcs: {
        for (std::size_t j = 0; j <= ep; ++j) {
          Vec2 col = j < ep ? Vec2(perp(full_[j].t1) + lengths[j] * perp(r - nodes[j + 1]))
                            : Vec2(perp(part.t1));
          jac.col(coordCol(j)) = col;
        }
        for (std::size_t e = 0; e <= ep; ++e) {
          Vec2 d(0, 0);
          if (e < ep) {
            d = c.element(e).tangent(lengths[e]) + k[e] * perp(r - nodes[e + 1]);
          } else if (atEnd) {
            d = own.tangent(u);
          }
          jac.col(static_cast<Eigen::Index>(len0 + e)) = lengths[e] * d;
        }
        break;
      }
      case CurveModel::Polyline: {
        for (std::size_t j = 0; j < m; ++j)
          if (ep >= j + 1) jac.col(coordCol(j)) = perp(r - nodes[j + 1]);
        for (std::size_t e = 0; e <= ep; ++e) {
          Vec2 d(0, 0);
          if (e < ep) d = c.element(e).tangent(0.0);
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
  const AngleBasisCurve& curve_;
  bool closed_;
  std::vector<Moments> full_;
};

// Foot of P on the curve by Newton on t(s) . (r(s) - P) = 0 from s, clamped to [0, L].
double projectFoot(const AngleBasisCurve& curve, const Vec2& p, double s, int iterations) {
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
    return s;
  }
  for (int it = 0; it < iterations; ++it) {
    const std::size_t e = curve.elementAt(s);
    const ClothoidElement& el = curve.element(e);
    const double u = s - curve.nodeAbscissae()[e];
    const Vec2 d = el.position(u) - p;
    const Vec2 t = el.tangent(u);
    const double f = t.dot(d);
    double fp = 1.0 + el.curvatureAt(u) * perp(t).dot(d);
    if (fp < 0.2) fp = 1.0;  // near the centre of curvature: a plain gradient step
    double step = -f / fp;
    step = std::clamp(step, -0.25 * total, 0.25 * total);
    const double next = std::clamp(s + step, 0.0, total);
    const bool done = std::abs(next - s) <= 1e-13 * (1.0 + total);
    s = next;
    if (done) break;
  }
  return s;
}

class SplineCost final : public ceres::CostFunction {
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
        feet_(std::move(feet)) {
    set_num_residuals(static_cast<int>(2 * points.size() + (closed ? 3 : 0)));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(parameters));
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Eigen::Map<const Eigen::VectorXd> p(parameters[0], static_cast<Eigen::Index>(parameters_));
    for (Eigen::Index i = 0; i < p.size(); ++i)
      if (!std::isfinite(p[i])) return false;
    // Lengths beyond e^30 or below e^-30 of the normalized stroke are not a curve.
    for (std::size_t e = 0; e < elements_; ++e)
      if (std::abs(p[static_cast<Eigen::Index>(parameters_ - elements_ + e)]) > 30.0) return false;
    AngleBasisCurve curve;
    try {
      curve = unpackParameters(p, model_, closed_, elements_);
    } catch (const std::exception&) {
      return false;
    }
    const double total = curve.length();
    const CurveJacobian cj(curve, closed_);
    const std::size_t np = points_.size();
    const double scale = total / std::max(feet_.back(), 1e-300);
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    const bool wantJac = jacobians != nullptr && jacobians[0] != nullptr;
    Eigen::Map<RowMajor> jac(wantJac ? jacobians[0] : nullptr, num_residuals(),
                             static_cast<Eigen::Index>(parameters_));
    Eigen::Matrix<double, 2, Eigen::Dynamic> pj(2, static_cast<Eigen::Index>(parameters_));
    for (std::size_t i = 0; i < np; ++i) {
      double s;
      if (i == 0) s = 0.0;
      else if (i + 1 == np) s = total;
      else if (fixedFeet_) s = std::clamp(feet_[i], 0.0, 1.0) * total;
      else s = projectFoot(curve, points_[i], feet_[i] * scale, 4);
      if (fixedFeet_) {
        const std::size_t e = curve.elementAt(s);
        const bool atEnd = i + 1 == np;
        const double u = atEnd ? curve.lengths()[e] : s - curve.nodeAbscissae()[e];
        const ClothoidElement& el = curve.element(e);
        const Vec2 r = atEnd ? curve.nodePositions().back() : el.position(u);
        const Eigen::Index row = static_cast<Eigen::Index>(2 * i);
        residuals[row] = r.x() - points_[i].x();
        residuals[row + 1] = r.y() - points_[i].y();
        if (wantJac) {
          cj.position(e, u, false, r, pj);
          // At fixed phi the point slides along the curve as lengths change:
          // ds_local / dl_q = phi - [q before its element].
          const double phi = i + 1 == np ? 1.0 : std::clamp(feet_[i], 0.0, 1.0);
          const Vec2 t = el.tangent(u);
          const std::size_t len0 = parameters_ - elements_;
          for (std::size_t q = 0; q < elements_; ++q)
            pj.col(static_cast<Eigen::Index>(len0 + q)) +=
                curve.lengths()[q] * (phi - (q < e ? 1.0 : 0.0)) * t;
          jac.row(row) = pj.row(0);
          jac.row(row + 1) = pj.row(1);
        }
        continue;
      }
      feet_[i] = s;
      const bool atStart = s <= 0.0;
      const bool atEnd = s >= total;
      const std::size_t e = curve.elementAt(s);
      const double u = atEnd ? curve.lengths()[e] : s - curve.nodeAbscissae()[e];
      const ClothoidElement& el = curve.element(e);
      const Vec2 r = atEnd ? curve.nodePositions().back() : el.position(u);
      const Vec2 d = r - points_[i];
      const Eigen::Index row = static_cast<Eigen::Index>(2 * i);
      if (atStart || atEnd) {
        residuals[row] = d.x();
        residuals[row + 1] = d.y();
      } else {
        const Vec2 nrm = perp(el.tangent(u));
        residuals[row] = nrm.dot(d);
        residuals[row + 1] = 0.0;
      }
      if (wantJac) {
        cj.position(e, u, atEnd, r, pj);
        if (atStart || atEnd) {
          jac.row(row) = pj.row(0);
          jac.row(row + 1) = pj.row(1);
        } else {
          const Vec2 nrm = perp(el.tangent(u));
          jac.row(row) = nrm.transpose() * pj;
          jac.row(row + 1).setZero();
        }
      }
    }
    if (closed_) {
      const Eigen::Index row = static_cast<Eigen::Index>(2 * np);
      const Vec2 gap = curve.nodePositions().back() - curve.origin();
      const double turn = curve.nodeAngle(curve.elementCount()) - curve.startAngle() -
                          2.0 * std::numbers::pi * turns_;
      residuals[row] = kClosureWeight * gap.x();
      residuals[row + 1] = kClosureWeight * gap.y();
      // A polyline's seam is a joint: only its position closes.
      const bool closeAngle = model_ != CurveModel::Polyline;
      residuals[row + 2] = closeAngle ? kClosureWeight * turn : 0.0;
      if (wantJac) {
        const std::size_t last = curve.elementCount() - 1;
        cj.position(last, curve.lengths()[last], true, curve.nodePositions().back(), pj);
        pj.col(0).setZero();  // r(L) - r0 does not move with r0
        pj.col(2) = perp(gap);
        jac.row(row) = kClosureWeight * pj.row(0);
        jac.row(row + 1) = kClosureWeight * pj.row(1);
        Eigen::RowVectorXd a(static_cast<Eigen::Index>(parameters_));
        cj.endAngle(a);
        a[2] = 0.0;
        jac.row(row + 2) = closeAngle ? Eigen::RowVectorXd(kClosureWeight * a)
                                      : Eigen::RowVectorXd::Zero(a.size());
      }
    }
    return true;
  }

  const std::vector<double>& feet() const { return feet_; }

 private:
  bool fixedFeet_;
  const std::vector<Vec2>& points_;
  CurveModel model_;
  bool closed_;
  std::size_t elements_;
  std::size_t parameters_;
  double turns_;
  mutable std::vector<double> feet_;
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
    const CurveJacobian cj(curve, true);
    const Eigen::Index np = static_cast<Eigen::Index>(cj.parameterCount());
    Eigen::MatrixXd jg = Eigen::MatrixXd::Zero(3, np);
    Eigen::Matrix<double, 2, Eigen::Dynamic> pj(2, np);
    cj.position(elements - 1, curve.lengths().back(), true, curve.nodePositions().back(), pj);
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

AngleBasisCurve unpackParameters(const Eigen::VectorXd& p, CurveModel model, bool closed,
                                 std::size_t elements) {
  std::size_t m = coordinateCount(model, elements);
  const bool shared = closed && model == CurveModel::Clothoid;
  const std::size_t stored = shared ? m - 1 : m;
  std::vector<double> coords(m);
  for (std::size_t j = 0; j < stored; ++j) coords[j] = p[static_cast<Eigen::Index>(3 + j)];
  if (shared) coords[m - 1] = coords[0];
  std::vector<double> lengths(elements);
  for (std::size_t e = 0; e < elements; ++e)
    lengths[e] = std::exp(p[static_cast<Eigen::Index>(3 + stored + e)]);
  return AngleBasisCurve(model, Vec2(p[0], p[1]), p[2], std::move(lengths), std::move(coords));
}

Eigen::Matrix<double, 2, Eigen::Dynamic> footJacobian(const AngleBasisCurve& curve, bool closed,
                                                      std::size_t element, double u, bool atEnd) {
  const CurveJacobian cj(curve, closed);
  Eigen::Matrix<double, 2, Eigen::Dynamic> jac(2, static_cast<Eigen::Index>(cj.parameterCount()));
  const Vec2 r = curve.element(element).position(u);
  cj.position(element, u, atEnd, r, jac);
  return jac;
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
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.function_tolerance = 1e-14;
  options.gradient_tolerance = 1e-16;
  options.parameter_tolerance = 1e-12;
  ceres::Problem::Options problemOptions;
  problemOptions.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Solver::Summary summary;
  int iterations = 0;

  // Phase 1: fixed feet (fractions of the length), alternated with re-projection. Robust far
  // from the optimum: the curve must visit the points in order, so it cannot loop or stretch.
  std::vector<double> phi = feet;
  for (double& f : phi) f /= std::max(feet.back(), 1e-300);
  for (int outer = 0; outer < settings.alternations; ++outer) {
    SplineCost fixed(points, settings.model, settings.closed, elements,
                     static_cast<std::size_t>(p.size()), turns, phi, true);
    ceres::Problem problem(problemOptions);
    problem.AddResidualBlock(&fixed, nullptr, p.data());
    options.max_num_iterations = settings.alternationIterations;
    ceres::Solve(options, &problem, &summary);
    iterations += static_cast<int>(summary.iterations.size());
    AngleBasisCurve curve;
    try {
      curve = unpackParameters(p, settings.model, settings.closed, elements);
    } catch (const std::exception&) {
      break;
    }
    const double total = curve.length();
    for (std::size_t i = 1; i + 1 < points.size(); ++i)
      phi[i] = projectFoot(curve, points[i], phi[i] * total, 8) / total;
    // Feet stay in order (a stroke is drawn in order).
    for (std::size_t i = 1; i < phi.size(); ++i) phi[i] = std::max(phi[i], phi[i - 1]);
  }
  for (std::size_t i = 0; i < feet.size(); ++i) feet[i] = phi[i];

  const Eigen::VectorXd afterPhase1 = p;

  // Phase 2: normal distances with feet re-projected at every evaluation (tangent distance
  // Gauss-Newton): fast final convergence to the point-to-curve optimum.
  SplineCost cost(points, settings.model, settings.closed, elements,
                  static_cast<std::size_t>(p.size()), turns, feet);
  {
    ceres::Problem problem(problemOptions);
    problem.AddResidualBlock(&cost, nullptr, p.data());
    options.max_num_iterations = settings.maxIterations;
    ceres::Solve(options, &problem, &summary);
    iterations += static_cast<int>(summary.iterations.size());
  }
  result.iterations = iterations;
  result.converged = summary.termination_type == ceres::CONVERGENCE;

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
    double sum = 0.0, worst = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      double s = i == 0 ? 0.0 : (i + 1 == points.size() ? total : fractions[i] * total);
      if (i > 0 && i + 1 < points.size()) s = projectFoot(out.curve, points[i], s, 8);
      const double d = (out.curve.position(s) - points[i]).norm();
      sum += d * d;
      worst = std::max(worst, d);
    }
    out.rms = std::sqrt(sum / static_cast<double>(points.size()));
    out.max = worst;
    return std::isfinite(out.rms);
  };
  std::vector<double> fractions = cost.feet();
  for (double& f : fractions) f /= std::max(fractions.back(), 1e-300);
  SplineFitResult first = result;
  const bool firstOk = finish(afterPhase1, phi, first);
  const bool secondOk = finish(p, fractions, result);
  // Far from the optimum the projected-feet objective can prefer a curve that loops around
  // the points (each finds some nearby part of it); keep phase 1 then.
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
  double previous = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    // Two starts: the polyline parameter and the previous foot; keep the nearer result.
    const double a = projectFoot(curve, points[i], s[i] * scale, 12);
    const double b = projectFoot(curve, points[i], previous, 12);
    const double da = (curve.position(a) - points[i]).norm();
    const double db = (curve.position(b) - points[i]).norm();
    out[i] = std::min(da, db);
    previous = da <= db ? a : b;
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
