// The least-squares spline fit: minimize the point-to-curve distances of a polyline over a
// curve's parameters, from the angle segmentation's initial curve (angle_segmentation.h), by
// Levenberg-Marquardt (levenberg_marquardt.h) on the spline cost (spline_cost.h), in two
// phases: fixed feet first (robust far from the optimum), then feet projected at every
// evaluation (fast final convergence).
//
// Closed strokes: the clothoid's last nodal curvature is the first one (one parameter), and
// the position and angle closure are penalty residuals during the solve, then made exact
// (to ~1e-13) by a minimum-norm Newton projection onto r(L) = r0, theta(L) = theta0 + 2 pi k.
#include "spline_fit.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <numbers>

#include <Eigen/Dense>

#include "curve_jacobian.h"
#include "fit_internal.h"
#include "foot_projection.h"
#include "levenberg_marquardt.h"
#include "spline_cost.h"

namespace sc::fitting::detail {
using namespace sc::geometry;
namespace {

// Make the closure of a closed curve exact: minimum-norm Newton steps on
// g(p) = (r(L) - r0, theta(L) - theta0 - 2 pi k) = 0 over the shape parameters.
AngleBasisCurve projectClosure(const AngleBasisCurve& start, double turns) {
  AngleBasisCurve curve = start;
  Eigen::VectorXd p = packParameters(curve, true);
  const std::size_t elements = curve.elementCount();
  for (int it = 0; it < 8; ++it) {
    const Vec2 gap = curve.nodePositions().back() - curve.origin();
    const double turn =
        curve.nodeAngle(elements) - curve.startAngle() - 2.0 * std::numbers::pi * turns;
    const bool closeAngle = curve.model() != CurveModel::Polyline;
    const Eigen::Vector3d g(gap.x(), gap.y(), closeAngle ? turn : 0.0);
    if (g.norm() < 1e-14) break;
    const std::vector<Moments> full = elementMoments(curve);
    const CurveJacobian cj(curve, true, full);
    const Eigen::Index np = static_cast<Eigen::Index>(cj.parameterCount());
    Eigen::MatrixXd jg = Eigen::MatrixXd::Zero(3, np);
    Eigen::Matrix<double, 2, Eigen::Dynamic> pj(2, np);
    cj.position(elements - 1, curve.lengths().back(), true, curve.nodePositions().back(),
                full.back(), pj);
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

SplineFitResult fitSpline(const std::vector<Vec2>& points, const AngleBasisCurve& initial,
                          const SplineFitSettings& settings) {
  SplineFitResult result{initial, 0.0, 0.0, 0, SplineFitEnd::Converged};
  const std::size_t elements = initial.elementCount();
  Eigen::VectorXd p = packParameters(initial, settings.closed);
  // Initial feet: polyline arc length (rescaled to the curve inside the cost).
  std::vector<double> feet = cumulativeLength(points);
  double turns = 0.0;
  if (settings.closed) {
    turns =
        std::round((initial.nodeAngle(elements) - initial.startAngle()) / (2.0 * std::numbers::pi));
  }
  int iterations = 0;
  SplineFitEnd end = SplineFitEnd::Failed;  // until the projected-feet solve runs
  // The hopeless rule's cost: 1/2 sum r^2 over the points' residuals at RMS stopAboveRms.
  const double hopelessCost =
      0.5 * settings.stopAboveRms * settings.stopAboveRms * static_cast<double>(points.size());

  // Phase 1: fixed feet (fractions of the length), alternated with re-projection. Robust far
  // from the optimum: the curve must visit the points in order, so it cannot loop or stretch.
  std::vector<double> phi = feet;
  for (double& f : phi) f /= std::max(feet.back(), 1e-300);
  bool startEvaluates = false;
  for (int outer = 0; outer < settings.alternations; ++outer) {
    SplineCost fixed(points, settings.model, settings.closed, elements,
                     static_cast<std::size_t>(p.size()), turns, phi, true);
    if (!evaluates(fixed, p)) break;
    iterations +=
        solveLeastSquares(
            fixed, p, {settings.alternationIterations, settings.functionTolerance, hopelessCost})
            .iterations;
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
    const SolveOutcome outcome = solveLeastSquares(
        cost, p, {settings.maxIterations, settings.functionTolerance, hopelessCost});
    iterations += outcome.iterations;
    switch (outcome.end) {
      case SolveEnd::Converged: end = SplineFitEnd::Converged; break;
      case SolveEnd::IterationLimit: end = SplineFitEnd::IterationLimit; break;
      case SolveEnd::Hopeless: end = SplineFitEnd::Hopeless; break;
    }
    startRms = std::sqrt(2.0 * outcome.initialCost / static_cast<double>(points.size()));
  }
  result.iterations = iterations;
  result.end = end;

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
      const CurvePoint q =
          i > 0 && i + 1 < points.size() ? projected[i] : pointAt(out.curve, i == 0 ? 0.0 : total);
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
    const double firstLength =
        afterPhase1.tail(static_cast<Eigen::Index>(elements)).array().exp().sum();
    if (std::abs(result.curve.length() - firstLength) <= 0.1 * firstLength) return result;
  }
  SplineFitResult first = result;
  const bool firstOk = finish(afterPhase1, phi, first);
  if (firstOk &&
      (!secondOk || !(result.rms <= first.rms) ||
       std::abs(result.curve.length() - first.curve.length()) > 0.1 * first.curve.length())) {
    first.iterations = result.iterations;
    first.end = SplineFitEnd::FixedFeet;
    return first;
  }
  if (!secondOk) {
    result.curve = initial;
    result.end = SplineFitEnd::Failed;
    result.rms = result.max = 1e300;
  }
  return result;
}

}  // namespace sc::fitting::detail
