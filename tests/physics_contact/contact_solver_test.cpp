// The frictional contact solver on its own: closed forms for one contact, the Coulomb
// conditions checked directly on random problems (regular and redundant), and the fallback.
#include <random>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "superclothoid/physics/contact.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::physics;
namespace {

// Converged Newton lands on the piecewise-linear solution up to rounding.
constexpr double kResidualTol = 1e-10;  // m/s: ContactSolverOptions::gaussSeidelTolerance
// Checking complementarity on u = W r + uFree: rounding of O(1) numbers.
constexpr double kConditionTol = 1e-9;

TEST(ContactSolver, SingleContactClosedForms) {
  const double w = 2.0, mu = 0.4;
  Eigen::MatrixXd W = Eigen::MatrixXd::Identity(2, 2) * w;
  Eigen::VectorXd muv(1);
  muv << mu;
  {  // separating: no impulse
    Eigen::VectorXd u(2);
    u << 0.3, -1.0;
    const ContactSolution s = solveFrictionalContact(W, u, muv);
    EXPECT_TRUE(s.converged);
    EXPECT_NEAR(s.impulses.norm(), 0.0, kConditionTol);
  }
  {  // sticking: the impulse cancels the relative velocity
    Eigen::VectorXd u(2);
    u << -1.0, 0.2;
    const ContactSolution s = solveFrictionalContact(W, u, muv);
    EXPECT_TRUE(s.converged);
    EXPECT_NEAR(s.impulses[0], 1.0 / w, kConditionTol);
    EXPECT_NEAR(s.impulses[1], -0.2 / w, kConditionTol);
  }
  {  // sliding: r_t = -mu r_n sign(u_t)
    Eigen::VectorXd u(2);
    u << -1.0, 3.0;
    const ContactSolution s = solveFrictionalContact(W, u, muv);
    EXPECT_TRUE(s.converged);
    EXPECT_FALSE(s.fellBack);
    EXPECT_NEAR(s.impulses[0], 1.0 / w, kConditionTol);
    EXPECT_NEAR(s.impulses[1], -mu / w, kConditionTol);
    EXPECT_LE(s.residual, kResidualTol);
  }
}

// Coulomb's law checked on (r, u) without the Alart-Curnier function.
void expectCoulomb(const Eigen::MatrixXd& W, const Eigen::VectorXd& uFree,
                   const Eigen::VectorXd& mu, const Eigen::VectorXd& r) {
  const Eigen::VectorXd u = W * r + uFree;
  const double scale = 1.0 + uFree.cwiseAbs().maxCoeff();
  for (Eigen::Index i = 0; i < mu.size(); ++i) {
    const double rn = r[2 * i], rt = r[2 * i + 1], un = u[2 * i], ut = u[2 * i + 1];
    const double rscale = 1.0 + r.cwiseAbs().maxCoeff();
    EXPECT_GE(rn, -kConditionTol * rscale);
    EXPECT_GE(un, -kConditionTol * scale);
    EXPECT_NEAR(rn * un, 0.0, kConditionTol * scale * rscale);
    EXPECT_LE(std::abs(rt), mu[i] * rn + kConditionTol * rscale);
    if (rn > kConditionTol * rscale && std::abs(rt) < mu[i] * rn - 1e-7 * rscale)
      EXPECT_NEAR(ut, 0.0, 1e-8 * scale) << "sticking contact " << i << " slips";
    else EXPECT_LE(rt * ut, kConditionTol * scale * rscale) << "friction does not oppose sliding";
  }
}

// Random problems u = W r + uFree with W = H M^-1 H^T. `gapped`: uFree_n = H_n v + g with gaps
// g >= 0, so a feasible motion always exists (stopping) even when W is singular; otherwise
// every contact approaches at 1 m/s more than H v.
void randomProblems(int contacts, int dofs, int trials, ContactSolverOptions options, bool gapped,
                    bool expectFallback) {
  std::mt19937 rng(1234 + contacts * 31 + dofs);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  int fallbacks = 0, trivial = 0;
  for (int trial = 0; trial < trials; ++trial) {
    Eigen::MatrixXd H(2 * contacts, dofs), B(dofs, dofs);
    for (int i = 0; i < H.size(); ++i) H.data()[i] = normal(rng);
    for (int i = 0; i < B.size(); ++i) B.data()[i] = normal(rng);
    const Eigen::MatrixXd Minv =
        (B * B.transpose() + 0.5 * Eigen::MatrixXd::Identity(dofs, dofs)).inverse();
    const Eigen::MatrixXd W = H * Minv * H.transpose();
    Eigen::VectorXd v(dofs), mu(contacts);
    for (int i = 0; i < dofs; ++i) v[i] = normal(rng);
    for (int i = 0; i < contacts; ++i) mu[i] = 1.2 * uni(rng);
    Eigen::VectorXd uFree = H * v;
    for (int i = 0; i < contacts; ++i) uFree[2 * i] += gapped ? 0.1 * uni(rng) : -1.0;
    // r = 0 solves a problem where nothing approaches: Newton has nothing to do there.
    bool approaching = false;
    for (int i = 0; i < contacts; ++i) approaching = approaching || uFree[2 * i] < 0.0;
    if (!approaching) ++trivial;
    const ContactSolution s = solveFrictionalContact(W, uFree, mu, options);
    fallbacks += s.fellBack ? 1 : 0;
    ASSERT_TRUE(s.converged) << "trial " << trial << " residual " << s.residual << " newton "
                             << s.newtonIterations << " sweeps " << s.gaussSeidelSweeps;
    EXPECT_LE(s.residual, options.gaussSeidelTolerance);
    if (!s.fellBack) {
      EXPECT_LE(s.residual, kResidualTol);
    }
    EXPECT_NEAR(alartCurnierResidual(W, uFree, mu, s.impulses), s.residual, 1e-12);
    expectCoulomb(W, uFree, mu, s.impulses);
  }
  if (expectFallback) {
    EXPECT_EQ(fallbacks, trials - trivial);
  }
}

TEST(ContactSolver, RandomRegularProblemsSatisfyCoulomb) {
  randomProblems(4, 12, 50, {}, false, false);
}

TEST(ContactSolver, RandomRedundantProblemsSatisfyCoulomb) {
  // More contact rows than degrees of freedom: W is singular, as for a rod lying flat.
  ContactSolverOptions options;
  options.maxGaussSeidelSweeps = 20000;
  randomProblems(8, 6, 50, options, true, false);
}

TEST(ContactSolver, FallbackIsReported) {
  ContactSolverOptions options;
  options.maxNewtonIterations = 0;  // Newton "stalls" at once: Gauss-Seidel must take over
  options.maxGaussSeidelSweeps = 20000;
  randomProblems(3, 10, 10, options, false, true);
}

}  // namespace
}  // namespace sc
