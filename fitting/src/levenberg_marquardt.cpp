// Levenberg-Marquardt by TinySolver, through an adapter (see levenberg_marquardt.h).
#include "levenberg_marquardt.h"

#include <algorithm>
#include <limits>
#include <vector>

#include <Eigen/Dense>
#include <ceres/tiny_solver.h>

namespace sc::fitting::detail {
namespace {

// TinySolver evaluates the Jacobian exactly at the start and at every accepted point, so the
// adapter sees each accepted cost there, and ends the solve by returning a zero Jacobian: its
// zero gradient is TinySolver's GRADIENT_TOO_SMALL termination, at the accepted point.
// TinySolver ignores a failed evaluation of a trial point; the adapter gives it infinite
// residuals instead, so that its step is rejected and the damping grows.
class SolverAdapter {
 public:
  using Scalar = double;
  enum { NUM_RESIDUALS = Eigen::Dynamic, NUM_PARAMETERS = Eigen::Dynamic };
  enum class Stop { None, Converged, Hopeless };

  // Converged: an accepted step gains at most `functionTolerance` of the cost. Hopeless (a
  // solve that cannot meet its target; hopelessCost 0: never): from the third step on, an
  // accepted step leaves the cost above `hopelessCost` and gains less than 1% of it.
  SolverAdapter(const LeastSquaresProblem& problem, double functionTolerance, double hopelessCost)
      : problem_(problem), functionTolerance_(functionTolerance), hopelessCost_(hopelessCost) {}

  int NumResiduals() const { return problem_.NumResiduals(); }
  int NumParameters() const { return problem_.NumParameters(); }
  Stop stop() const { return stop_; }

  bool operator()(const double* p, double* residuals, double* jacobian) const {
    const int rows = problem_.NumResiduals();
    if (jacobian == nullptr) {  // a trial point
      ++trials_;
      if (!problem_.evaluate(p, residuals, nullptr))
        std::fill_n(residuals, rows, std::numeric_limits<double>::infinity());
      return true;
    }
    // The start (checked by `evaluates` before a solve) or an accepted trial point, whose
    // residuals were finite: this evaluation reuses them and does not fail.
    if (!problem_.evaluate(p, residuals, jacobian)) return false;
    double cost = 0.0;
    for (int r = 0; r < rows; ++r) cost += 0.5 * residuals[r] * residuals[r];
    if (accepted_ > 0) {
      const double gain = last_ - cost;
      if (gain <= functionTolerance_ * last_) stop_ = Stop::Converged;
      else if (hopelessCost_ > 0.0 && trials_ >= 3 && cost > hopelessCost_ &&
               gain < kHopelessGain * cost)
        stop_ = Stop::Hopeless;
      if (stop_ != Stop::None)
        std::fill_n(jacobian, static_cast<std::size_t>(rows) * NumParameters(), 0.0);
    }
    last_ = cost;
    ++accepted_;
    return true;
  }

 private:
  static constexpr double kHopelessGain = 1e-2;
  const LeastSquaresProblem& problem_;
  double functionTolerance_, hopelessCost_;
  mutable int trials_ = 0, accepted_ = 0;
  mutable double last_ = 0.0;
  mutable Stop stop_ = Stop::None;
};

}  // namespace

SolveOutcome solveLeastSquares(const LeastSquaresProblem& problem, Eigen::VectorXd& p,
                               const SolveSettings& settings) {
  // Cholesky of the damped normal equations, as DENSE_NORMAL_CHOLESKY (TinySolver's default
  // is a pivoted LDLT): J^T J + lambda D is positive definite. A factor that fails in
  // floating point gives a poor trial step, which is only accepted if it lowers the cost.
  using Solver = ceres::TinySolver<SolverAdapter, Eigen::LLT<Eigen::MatrixXd>>;
  const SolverAdapter adapter(problem, settings.functionTolerance, settings.hopelessCost);
  Solver solver;
  solver.options.max_num_iterations = settings.maxIterations + 1;  // its loop counts from 1
  solver.options.gradient_tolerance = 1e-12;
  solver.options.parameter_tolerance = 1e-9;
  solver.options.function_tolerance = 0.0;  // relative, in the adapter
  const Solver::Summary& summary = solver.Solve(adapter, &p);
  SolveOutcome out;
  out.iterations = summary.iterations;
  out.initialCost = summary.initial_cost;
  if (adapter.stop() == SolverAdapter::Stop::Hopeless) out.end = SolveEnd::Hopeless;
  else if (summary.status == Solver::HIT_MAX_ITERATIONS) out.end = SolveEnd::IterationLimit;
  else out.end = SolveEnd::Converged;
  return out;
}

bool evaluates(const LeastSquaresProblem& problem, const Eigen::VectorXd& p) {
  std::vector<double> r(static_cast<std::size_t>(problem.NumResiduals()));
  return problem.evaluate(p.data(), r.data(), nullptr);
}

}  // namespace sc::fitting::detail
