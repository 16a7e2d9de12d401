// Exact 2D Coulomb friction: the zero of the Alart-Curnier function by a generalized Newton
// method with line search, and a projected Gauss-Seidel fallback with exact local solves.
//
// Alart & Curnier, "A mixed formulation for frictional contact problems prone to Newton like
// solution methods", CMAME 1991; Bertails-Descoubes, Cadoux, Daviet, Acary, "A nonsmooth
// Newton solver for capturing exact Coulomb friction in fiber assemblies", ACM TOG 30(1) 2011,
// section 4 (eq. 7-9 for the function, generalized Jacobian and line search). In 2D the cone
// is the interval |r_t| <= mu r_n, so for each contact i with rho_i > 0:
//   z_n = r_n - rho u_n,  Phi_n = r_n - max(0, z_n),
//   z_t = r_t - rho u_t,  Phi_t = r_t - proj_[-mu max(0,z_n), mu max(0,z_n)](z_t),
// with u = W r + u_free. The problem is piecewise linear in r, so Newton with the right active
// set lands on the solution up to rounding.
#include <algorithm>
#include <cmath>

#include <Eigen/LU>
#include <Eigen/QR>

#include "superclothoid/physics/contact.h"

namespace sc::physics {
using namespace sc::geometry;

int gaussSeidel(const Eigen::MatrixXd& W, const Eigen::VectorXd& uFree,
                const Eigen::VectorXd& friction, int sweeps, double tolerance, Eigen::VectorXd& r);
Eigen::Vector2d localContactSolve(const Eigen::Matrix2d& W, const Eigen::Vector2d& q, double mu);

namespace {

struct AcEval {
  Eigen::VectorXd phi;  // scaled by 1/rho: m/s
  Eigen::MatrixXd jac;  // d phi / d r (scaled the same way)
};

Eigen::VectorXd rhoOf(const Eigen::MatrixXd& W) {
  const Eigen::Index nc = W.rows() / 2;
  Eigen::VectorXd rho(nc);
  for (Eigen::Index i = 0; i < nc; ++i) {
    const double d = std::max(W(2 * i, 2 * i), W(2 * i + 1, 2 * i + 1));
    rho[i] = d > 0.0 ? 1.0 / d : 1.0;
  }
  return rho;
}

// Phi / rho and its generalized Jacobian (Bertails et al. 2011, eq. 8-9).
void evaluateAc(const Eigen::MatrixXd& W, const Eigen::VectorXd& uFree, const Eigen::VectorXd& mu,
                const Eigen::VectorXd& rho, const Eigen::VectorXd& r, bool withJacobian,
                AcEval& out) {
  const Eigen::Index n = r.size();
  const Eigen::VectorXd u = W * r + uFree;
  out.phi.resize(n);
  if (withJacobian) out.jac.setZero(n, n);
  for (Eigen::Index i = 0; i < n / 2; ++i) {
    const Eigen::Index in = 2 * i, it = 2 * i + 1;
    const double p = rho[i];
    const double zn = r[in] - p * u[in];
    const double zt = r[it] - p * u[it];
    const bool pressing = zn > 0.0;
    const double bound = mu[i] * std::max(0.0, zn);
    out.phi[in] = (r[in] - std::max(0.0, zn)) / p;
    double proj = std::clamp(zt, -bound, bound);
    out.phi[it] = (r[it] - proj) / p;
    if (!withJacobian) continue;
    // dz/dr = e - rho W_row.
    // Normal row: e_n - [zn > 0] (e_n - rho W_n) = rho W_n when pressing, e_n otherwise.
    if (pressing) {
      out.jac.row(in) = W.row(in);
    } else {
      out.jac(in, in) = 1.0 / p;
    }
    if (std::abs(zt) < bound) {  // sticking: Phi_t = rho u_t
      out.jac.row(it) = W.row(it);
    } else {
      out.jac(it, it) = 1.0 / p;
      if (pressing) {  // sliding: Phi_t = r_t -+ mu z_n
        const double sign = zt > 0.0 ? 1.0 : -1.0;
        out.jac.row(it) -= (sign * mu[i] / p) * (-p * W.row(in));
        out.jac(it, in) -= sign * mu[i] / p;
      }
    }
  }
}

double infNorm(const Eigen::VectorXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

// Exact solution of one contact's 2D problem u = Wl r + q.
Eigen::Vector2d localSolve(const Eigen::Matrix2d& Wl, const Eigen::Vector2d& q, double mu) {
  if (q[0] >= 0.0 || !(Wl(0, 0) > 0.0)) return Eigen::Vector2d::Zero();
  const double det = Wl.determinant();
  if (det > 1e-14 * Wl(0, 0) * Wl(1, 1) && Wl(1, 1) > 0.0) {
    const Eigen::Vector2d r = -Wl.inverse() * q;
    if (r[0] >= 0.0 && std::abs(r[1]) <= mu * r[0]) return r;
  }
  for (double sigma : {1.0, -1.0}) {
    const double denom = Wl(0, 0) - sigma * mu * Wl(0, 1);
    if (!(denom > 0.0)) continue;
    const double rn = -q[0] / denom;
    if (rn < 0.0) continue;
    const double ut = (Wl(1, 0) - sigma * mu * Wl(1, 1)) * rn + q[1];
    if (sigma * ut >= -1e-15 * (std::abs(q[1]) + 1.0)) return {rn, -sigma * mu * rn};
  }
  return {std::max(0.0, -q[0] / Wl(0, 0)), 0.0};
}

// Generalized Newton with an Armijo line search on 1/2 |Phi/rho|^2. Returns iterations.
int newton(const Eigen::MatrixXd& W, const Eigen::VectorXd& uFree, const Eigen::VectorXd& mu,
           const Eigen::VectorXd& rho, const ContactSolverOptions& options, Eigen::VectorXd& r,
           double& residual, bool& stalled) {
  AcEval ev, trial;
  stalled = false;
  evaluateAc(W, uFree, mu, rho, r, true, ev);
  residual = infNorm(ev.phi);
  int it = 0;
  for (; it < options.maxNewtonIterations && residual > options.tolerance; ++it) {
    Eigen::VectorXd dir;
    Eigen::PartialPivLU<Eigen::MatrixXd> lu(ev.jac);
    dir = lu.solve(-ev.phi);
    const double scale = std::max(1.0, infNorm(ev.phi));
    if (!dir.allFinite() || infNorm(ev.jac * dir + ev.phi) > 1e-9 * scale) {
      // Redundant contacts make the Jacobian singular: the minimum-norm least-squares step.
      dir = ev.jac.completeOrthogonalDecomposition().solve(-ev.phi);
    }
    if (!dir.allFinite()) {
      stalled = true;
      break;
    }
    const double f0 = 0.5 * ev.phi.squaredNorm();
    double alpha = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < 30; ++ls, alpha *= 0.5) {
      const Eigen::VectorXd rt = r + alpha * dir;
      evaluateAc(W, uFree, mu, rho, rt, false, trial);
      if (0.5 * trial.phi.squaredNorm() <= (1.0 - 1e-4 * alpha) * f0) {
        r = rt;
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      stalled = true;
      break;
    }
    evaluateAc(W, uFree, mu, rho, r, true, ev);
    residual = infNorm(ev.phi);
  }
  if (residual > options.tolerance) stalled = true;
  return it;
}

}  // namespace

Eigen::Vector2d localContactSolve(const Eigen::Matrix2d& W, const Eigen::Vector2d& q, double mu) {
  return localSolve(W, q, mu);
}

// Projected Gauss-Seidel with exact local solves; stops when the residual <= tolerance (checked
// after each sweep; tolerance < 0: run all sweeps). Returns the sweeps done.
int gaussSeidel(const Eigen::MatrixXd& W, const Eigen::VectorXd& uFree,
                const Eigen::VectorXd& friction, int sweeps, double tolerance, Eigen::VectorXd& r) {
  const Eigen::Index nc = uFree.size() / 2;
  Eigen::VectorXd u = W * r + uFree;
  int done = 0;
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    for (Eigen::Index i = 0; i < nc; ++i) {
      const Eigen::Matrix2d Wl = W.block<2, 2>(2 * i, 2 * i);
      const Eigen::Vector2d ri = r.segment<2>(2 * i);
      const Eigen::Vector2d qi = u.segment<2>(2 * i) - Wl * ri;
      const Eigen::Vector2d rn = localSolve(Wl, qi, friction[i]);
      const Eigen::Vector2d d = rn - ri;
      if (d[0] != 0.0 || d[1] != 0.0) {
        u += W.middleCols<2>(2 * i) * d;
        r.segment<2>(2 * i) = rn;
      }
    }
    ++done;
    if (tolerance >= 0.0 && alartCurnierResidual(W, uFree, friction, r) <= tolerance) break;
  }
  return done;
}

double alartCurnierResidual(const Eigen::MatrixXd& W, const Eigen::VectorXd& uFree,
                            const Eigen::VectorXd& friction, const Eigen::VectorXd& r) {
  AcEval ev;
  evaluateAc(W, uFree, friction, rhoOf(W), r, false, ev);
  return infNorm(ev.phi);
}

ContactSolution solveFrictionalContact(const Eigen::MatrixXd& W, const Eigen::VectorXd& uFree,
                                       const Eigen::VectorXd& friction,
                                       const ContactSolverOptions& options,
                                       const Eigen::VectorXd* initial) {
  ContactSolution sol;
  const Eigen::Index n = uFree.size();
  sol.impulses = Eigen::VectorXd::Zero(n);
  if (n == 0) {
    sol.converged = true;
    return sol;
  }
  const Eigen::VectorXd rho = rhoOf(W);
  Eigen::VectorXd r = Eigen::VectorXd::Zero(n);
  bool warm = false;
  if (initial && initial->size() == n && initial->allFinite()) {
    // The warm start, projected onto the cones; kept only when it beats r = 0.
    Eigen::VectorXd w = *initial;
    for (Eigen::Index i = 0; i < n / 2; ++i) {
      w[2 * i] = std::max(0.0, w[2 * i]);
      w[2 * i + 1] = std::clamp(w[2 * i + 1], -friction[i] * w[2 * i], friction[i] * w[2 * i]);
    }
    if (alartCurnierResidual(W, uFree, friction, w) < alartCurnierResidual(W, uFree, friction, r)) {
      r = w;
      warm = true;
    }
  }
  double residual = 0.0;
  bool stalled = false;
  sol.solver = ContactSolver::Newton;
  sol.newtonIterations = newton(W, uFree, friction, rho, options, r, residual, stalled);
  if (stalled && warm) {
    // A warm start can hold a stale active set that Newton's line search cannot leave: once
    // more from zero (the cold solve) before the fallback.
    r.setZero();
    sol.newtonIterations += newton(W, uFree, friction, rho, options, r, residual, stalled);
  }
  if (!stalled) {
    sol.impulses = r;
    sol.residual = residual;
    sol.converged = true;
    return sol;
  }
  // Projected Gauss-Seidel from the Newton iterate projected onto the cone.
  sol.fellBack = true;
  sol.solver = ContactSolver::GaussSeidel;
  const Eigen::Index nc = n / 2;
  for (Eigen::Index i = 0; i < nc; ++i) {
    r[2 * i] = std::max(0.0, r[2 * i]);
    r[2 * i + 1] = std::clamp(r[2 * i + 1], -friction[i] * r[2 * i], friction[i] * r[2 * i]);
    if (!std::isfinite(r[2 * i]) || !std::isfinite(r[2 * i + 1])) r[2 * i] = r[2 * i + 1] = 0.0;
  }
  // The sweep cap bounded by the work budget (each sweep costs ~ (2 nc)^2 multiply-adds).
  const double perSweep = 4.0 * static_cast<double>(nc) * static_cast<double>(nc);
  const int sweeps = static_cast<int>(std::min<double>(
      options.maxGaussSeidelSweeps, std::max(20.0, options.maxGaussSeidelWork / perSweep)));
  sol.gaussSeidelSweeps += gaussSeidel(W, uFree, friction, sweeps, options.gaussSeidelTolerance, r);
  residual = alartCurnierResidual(W, uFree, friction, r);
  // A Newton polish from the Gauss-Seidel point often finds the exact active set.
  Eigen::VectorXd polished = r;
  double polishedResidual = 0.0;
  bool polishStalled = false;
  sol.newtonIterations +=
      newton(W, uFree, friction, rho, options, polished, polishedResidual, polishStalled);
  if (polishedResidual < residual) {
    r = polished;
    residual = polishedResidual;
  }
  sol.impulses = r;
  sol.residual = residual;
  sol.converged = residual <= options.gaussSeidelTolerance;
  return sol;
}

}  // namespace sc::physics
