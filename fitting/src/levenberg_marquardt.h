#pragma once
// Levenberg-Marquardt by Ceres' TinySolver (ceres/tiny_solver.h): the same step, damping
// schedule and Jacobi scaling as ceres::Solve with DENSE_NORMAL_CHOLESKY, without the
// machinery of ceres::Problem, which costs as much as the evaluations themselves at the
// fitter's size (32-64 points, ~10 parameters, about seven solves per stroke). TinySolver has
// no iteration callbacks and an absolute function tolerance only; the adapter in
// levenberg_marquardt.cpp adds a relative function tolerance and an early stop for solves that
// cannot meet their target.

#include <Eigen/Core>

namespace sc::fitting::detail {

// A least-squares problem as the solver sees it: min 1/2 |r(p)|^2.
class LeastSquaresProblem {
 public:
  virtual ~LeastSquaresProblem() = default;
  virtual int NumResiduals() const = 0;
  virtual int NumParameters() const = 0;
  // Residuals at `parameters` and, unless `jacobian` is null, their Jacobian (NumResiduals x
  // NumParameters, column-major). False: the problem cannot be evaluated there.
  virtual bool evaluate(const double* parameters, double* residuals, double* jacobian) const = 0;
};

struct SolveSettings {
  int maxIterations = 40;  // Levenberg-Marquardt steps tried (>= 1)
  // Converged: an accepted step gains at most this fraction of the cost.
  double functionTolerance = 1e-5;
  // Hopeless (0: never): from the third step on, an accepted step leaves the cost above this
  // and gains less than 1% of it. Model selection only needs to know that such a segment
  // count is not enough; the slow tail of its solve would cost more than the rest of the fit.
  double hopelessCost = 0.0;
};

// How a solve ended.
enum class SolveEnd {
  Converged,       // by the function tolerance, a zero gradient or a vanishing step
  IterationLimit,  // SolveSettings::maxIterations steps without converging
  Hopeless,        // stopped early by the hopeless rule
};

struct SolveOutcome {
  int iterations = 0;  // Levenberg-Marquardt steps tried
  SolveEnd end = SolveEnd::IterationLimit;
  double initialCost = 0.0;  // 1/2 sum r^2 at the start
  bool converged() const { return end == SolveEnd::Converged; }
};

// Minimizes `problem` from p (where it must evaluate) for at most settings.maxIterations steps.
SolveOutcome solveLeastSquares(const LeastSquaresProblem& problem, Eigen::VectorXd& p,
                               const SolveSettings& settings);

// Whether `problem` can be evaluated at p (a solve starts only from such a point).
bool evaluates(const LeastSquaresProblem& problem, const Eigen::VectorXd& p);

}  // namespace sc::fitting::detail
