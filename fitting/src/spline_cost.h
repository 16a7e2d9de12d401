#pragma once
// The spline cost: the residuals of the fitted points against a curve and their Jacobian,
// over the parameters p = (x0, y0, theta0, c, log l) of curve_jacobian.h.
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
// from one sweep along the curve (tangent_sweep.h); a warm foot then converges in one Newton
// move, taken by the same Gauss rules (foot_projection.h: no Fresnel evaluation, no libm call
// inside an element). The Jacobian call at the parameters of the accepted candidate reuses the
// candidate's curve and feet.
//
// Closed strokes: the position and angle closure r(L) = r0, theta(L) = theta0 + 2 pi turns are
// penalty residuals (three more rows).

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "curve_jacobian.h"
#include "foot_projection.h"
#include "levenberg_marquardt.h"
#include "superclothoid/geometry/curve.h"

namespace sc::fitting::detail {
using namespace sc::geometry;

class SplineCost final : public LeastSquaresProblem {
 public:
  // fixedFeet: the feet are fractions phi_i of the curve length, fixed during the solve, and
  // the residuals are the 2D differences r(phi_i L) - P_i (a smooth, well-posed problem used
  // to get near the optimum robustly). Otherwise feet are re-projected at every evaluation
  // (feet_ in curve units) and the residuals are normal distances. `points` must outlive the
  // cost; `parameters` is the size of p.
  SplineCost(const std::vector<Vec2>& points, CurveModel model, bool closed, std::size_t elements,
             std::size_t parameters, double turns, std::vector<double> feet,
             bool fixedFeet = false);

  int NumResiduals() const override { return rows_; }
  int NumParameters() const override { return static_cast<int>(parameters_); }

  // Residuals at the parameters `parameters` and, unless `jacobian` is null, their Jacobian
  // (NumResiduals x NumParameters, column-major). False: not a curve that can be evaluated.
  bool evaluate(const double* parameters, double* residuals, double* jacobian) const override;

  // The feet of the last evaluation (curve abscissae; fixed feet: fractions of the length).
  const std::vector<double>& feet() const { return feet_; }

 private:
  void sweepPoints(const AngleBasisCurve& curve) const;
  void closureJacobian(const AngleBasisCurve& curve, const CurveJacobian& cj,
                       const std::vector<Moments>& full,
                       Eigen::Matrix<double, 2, Eigen::Dynamic>& pj,
                       Eigen::Map<Eigen::MatrixXd>& jac) const;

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

}  // namespace sc::fitting::detail
