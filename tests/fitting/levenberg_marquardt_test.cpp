// The Levenberg-Marquardt adapter on small problems with known minima: Rosenbrock's valley
// (zero residual at (1, 1)), a line fit with a closed-form least-squares solution (nonzero
// residual), a problem that cannot be evaluated beyond a wall, and each way a solve ends.
#include "levenberg_marquardt.h"

#include <cmath>
#include <functional>

#include <gtest/gtest.h>

namespace sc {
using namespace sc::fitting;
namespace {

using fitting::detail::LeastSquaresProblem;
using fitting::detail::SolveEnd;
using fitting::detail::SolveSettings;

// Rosenbrock as least squares: r = (10 (y - x^2), 1 - x). Evaluations fail where x > wall.
class Rosenbrock final : public LeastSquaresProblem {
 public:
  explicit Rosenbrock(double wall = 1e300) : wall_(wall) {}
  int NumResiduals() const override { return 2; }
  int NumParameters() const override { return 2; }
  bool evaluate(const double* p, double* r, double* jac) const override {
    ++evaluations;
    if (p[0] > wall_) return false;
    r[0] = 10.0 * (p[1] - p[0] * p[0]);
    r[1] = 1.0 - p[0];
    if (jac) {  // column-major 2 x 2
      jac[0] = -20.0 * p[0];
      jac[1] = -1.0;
      jac[2] = 10.0;
      jac[3] = 0.0;
    }
    return true;
  }
  mutable int evaluations = 0;

 private:
  double wall_;
};

// The line y = a + b x through points that it cannot all meet: the minimum is the normal
// equations' solution, with a cost of 1/2 sum of squared residuals above zero.
class LineFit final : public LeastSquaresProblem {
 public:
  int NumResiduals() const override { return 4; }
  int NumParameters() const override { return 2; }
  bool evaluate(const double* p, double* r, double* jac) const override {
    for (int i = 0; i < 4; ++i) {
      r[i] = p[0] + p[1] * x_[i] - y_[i];
      if (jac) {
        jac[i] = 1.0;
        jac[4 + i] = x_[i];
      }
    }
    return true;
  }
  double x_[4] = {0.0, 1.0, 2.0, 3.0};
  double y_[4] = {1.0, 2.0, 2.0, 5.0};  // least squares: a = 0.7, b = 1.2 (closed form)
};

// Rosenbrock's minimum is exact (zero residual): LM converges quadratically near it; the
// parameter tolerance 1e-9 relative stops it within ~1e-9 of (1, 1).
constexpr double kRosenbrockTol = 1e-8;
// The line fit is linear: one undamped Gauss-Newton step solves it; the damping leaves a
// geometric tail that the relative function tolerance cuts at ~1e-5 of the cost.
constexpr double kLineTol = 1e-4;

TEST(LevenbergMarquardt, FindsTheRosenbrockMinimum) {
  const Rosenbrock problem;
  Eigen::VectorXd p(2);
  p << -1.2, 1.0;
  const auto out = fitting::detail::solveLeastSquares(problem, p, {100, 1e-12, 0.0});
  EXPECT_EQ(out.end, SolveEnd::Converged);
  EXPECT_TRUE(out.converged());
  EXPECT_NEAR(p[0], 1.0, kRosenbrockTol);
  EXPECT_NEAR(p[1], 1.0, kRosenbrockTol);
  // r = (-4.4, 2.2) at the start: 1/2 |r|^2 to rounding.
  constexpr double kCostTol = 1e-12;
  EXPECT_NEAR(out.initialCost, 0.5 * (4.4 * 4.4 + 2.2 * 2.2), kCostTol);
  EXPECT_GT(out.iterations, 1);
}

TEST(LevenbergMarquardt, LineFitReachesTheNormalEquations) {
  const LineFit problem;
  Eigen::VectorXd p = Eigen::VectorXd::Zero(2);
  const auto out = fitting::detail::solveLeastSquares(problem, p, {50, 1e-10, 0.0});
  EXPECT_TRUE(out.converged());
  EXPECT_NEAR(p[0], 0.7, kLineTol);
  EXPECT_NEAR(p[1], 1.2, kLineTol);
}

TEST(LevenbergMarquardt, StopsAtTheIterationLimit) {
  const Rosenbrock problem;
  Eigen::VectorXd p(2);
  p << -1.2, 1.0;
  // Rosenbrock's valley takes ~20 steps from (-1.2, 1): two are not enough.
  const auto out = fitting::detail::solveLeastSquares(problem, p, {2, 1e-12, 0.0});
  EXPECT_EQ(out.end, SolveEnd::IterationLimit);
  EXPECT_FALSE(out.converged());
  EXPECT_GT(std::abs(p[0] - 1.0), 0.1);
}

TEST(LevenbergMarquardt, StopsAHopelessSolve) {
  // The line fit's minimum cost is 1/2 (0.3^2 + 0.1^2 + 1.1^2 + 0.7^2) = 0.9: a target below
  // it is hopeless, and the solve stops once its steps gain less than 1% of the cost.
  const LineFit problem;
  Eigen::VectorXd p = Eigen::VectorXd::Zero(2);
  const auto out = fitting::detail::solveLeastSquares(problem, p, {50, 0.0, 0.5});
  EXPECT_EQ(out.end, SolveEnd::Hopeless);
  EXPECT_FALSE(out.converged());
  // Not when the target is above the minimum cost.
  p.setZero();
  EXPECT_EQ(fitting::detail::solveLeastSquares(problem, p, {50, 1e-10, 2.0}).end,
            SolveEnd::Converged);
}

TEST(LevenbergMarquardt, StepsIntoAFailingRegionAreRejected) {
  // Evaluations fail beyond x = 1.05: steps that overshoot are rejected (damping grows), and
  // the solve still ends at the minimum (1, 1), inside.
  const Rosenbrock problem(1.05);
  Eigen::VectorXd p(2);
  p << -1.2, 1.0;
  ASSERT_TRUE(fitting::detail::evaluates(problem, p));
  const auto out = fitting::detail::solveLeastSquares(problem, p, {200, 1e-12, 0.0});
  EXPECT_TRUE(out.converged());
  EXPECT_NEAR(p[0], 1.0, kRosenbrockTol);
  Eigen::VectorXd outside(2);
  outside << 2.0, 0.0;
  EXPECT_FALSE(fitting::detail::evaluates(problem, outside));
}

}  // namespace
}  // namespace sc
