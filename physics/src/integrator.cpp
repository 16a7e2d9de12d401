// The implicit midpoint rule for the rod equations and its error estimate (docs/DESIGN.md,
// Time stepping). The paper's scheme (Bertails-Descoubes 2012, section 3.4) is first order and
// damps every mode at backward Euler's rate ln(1 + (omega h)^2) / h; the midpoint rule
//
//   q+ = q + h w,   w = (v + v+) / 2,
//   M(q_m) (v+ - v) = h [f(q_m, w) - K (q_m - q_rest) - (mu K + tau) w - (nu / rhoS) M(q_m) w]
//
// with q_m = q + h w / 2 is second order, A-stable and conserves the energy of the linear modes
// exactly (no numerical damping), so the damping one sees is the damping one sets. It is solved
// for the mean velocity w by a simplified Newton method whose matrix is the linear part
//
//   A = (1 + h nu / (2 rhoS)) M(q_m) + (h / 2) (mu K + tau) + (h / 2)^2 K
//
// (the semi-implicit matrix at h / 2), refreshed with M(q_m) at every iteration; the terms it
// leaves out (dM/dq, the velocity-product and gravity Jacobians) are O(h |thetadot|) and
// O((h omega_g)^2) of A, so it converges linearly at that rate. When it stalls, Newton with a
// finite-difference Jacobian of the residual (n + 1 evaluations, a small system) takes over.
#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/LU>

#include "superclothoid/physics/world.h"

namespace sc::physics {
using namespace sc::geometry;

std::string_view integratorName(Integrator integrator) {
  switch (integrator) {
    case Integrator::SemiImplicit: return "semi-implicit";
    case Integrator::Midpoint: return "implicit-midpoint";
  }
  return "semi-implicit";
}

std::optional<Integrator> parseIntegrator(std::string_view name) {
  if (name == "semi-implicit") return Integrator::SemiImplicit;
  if (name == "implicit-midpoint" || name == "midpoint") return Integrator::Midpoint;
  return std::nullopt;
}

namespace {

// The midpoint residual over all n coordinates at the mean velocity w (full, prescribed
// entries fixed), and the dynamics at the midpoint state.
struct Residual {
  Eigen::VectorXd value;  // n
  RodDynamics dynamics;   // at (q_m, w), time t + h/2
};

}  // namespace

bool World::midpointStep(std::size_t i, double h, const Eigen::VectorXd& impulse, RodStep& step,
                         std::string* why) {
  const Rod& r = rods_.at(i);
  const Material& mat = r.material();
  const auto n = static_cast<Eigen::Index>(r.size());
  const auto m = static_cast<Eigen::Index>(r.coordinateCount());
  const Eigen::VectorXd& q = r.coordinates();
  const Eigen::VectorXd& v = r.velocities();
  const Eigen::MatrixXd& K = r.stiffness();
  const double tm = time_ + 0.5 * h;
  const bool freeAngle = r.endMode(r.angleIndex()) == EndMode::Free;
  const auto ia = static_cast<Eigen::Index>(r.angleIndex());

  step.midpoint = true;
  step.free = r.freeIndices();
  step.prescribedNext = q;
  step.prescribedVelocityNext = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd w = v;
  Eigen::VectorXd vEnd = v;  // prescribed entries: their velocities at t + h
  for (Eigen::Index k = m; k < n; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    if (!r.isPrescribed(ku)) continue;
    step.prescribedNext[k] = r.prescribedValue(ku, time_ + h);
    vEnd[k] = r.prescribedVelocity(ku, time_ + h);
    // What the hooks see for a prescribed coordinate is, like for the free ones, the mean
    // velocity of the step (their predicted positions are q + h w).
    w[k] = (step.prescribedNext[k] - q[k]) / h;
    step.prescribedVelocityNext[k] = w[k];
  }
  const auto nf = static_cast<Eigen::Index>(step.free.size());

  // Predictor: the cubic Hermite extrapolation of the last two states (its velocity at
  // t + h/2), else v.
  const History& past = history_.size() > i ? history_[i] : History{};
  if (past.valid && time_ - past.t > 0.0) {
    const double H = time_ - past.t;
    const double x = 1.0 + 0.5 * h / H;
    const double d00 = 6 * x * x - 6 * x, d10 = 3 * x * x - 4 * x + 1, d01 = -d00,
                 d11 = 3 * x * x - 2 * x;
    const Eigen::VectorXd wp = (d00 * past.q + d10 * H * past.v + d01 * q + d11 * H * v) / H;
    for (int k : step.free) w[k] = wp[k];
  }

  Rod trial = r;
  auto residual = [&](const Eigen::VectorXd& wf, Residual& out) {
    Eigen::VectorXd vPlus = vEnd;
    for (int k : step.free) vPlus[k] = 2.0 * wf[k] - v[k];
    trial.setState(q + 0.5 * h * wf, wf);
    out.dynamics = evaluateAt(trial, i, tm);
    const Eigen::MatrixXd& M = out.dynamics.mass;
    const Eigen::VectorXd& qm = trial.coordinates();
    Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
    d.head(m) = qm.head(m) - r.restCoordinates();
    if (r.hasRootSpring()) d[m] = qm[m] - r.prescribedValue(r.angleIndex(), tm);
    Eigen::VectorXd damping =
        mat.internalDamping * (K * wf) + (mat.airDrag / mat.massPerLength) * (M * wf);
    if (freeAngle) damping[ia] += mat.angleDamping * wf[ia];
    out.value = M * (vPlus - v) - h * (out.dynamics.force - K * d - damping);
    if (impulse.size() == n) out.value -= impulse;
  };

  Residual res;
  const double lengthScale = r.length();
  const double tolerance = options_.newtonTolerance * lengthScale;
  bool converged = false;
  Eigen::MatrixXd A(nf, nf);
  Eigen::VectorXd rf(nf);
  // The simplified Newton's matrix over the free coordinates at mass matrix M (the
  // semi-implicit one at h / 2), factored into step.factor.
  auto factorStepMatrix = [&](const Eigen::MatrixXd& M) {
    const Eigen::MatrixXd Afull = (1.0 + 0.5 * h * mat.airDrag / mat.massPerLength) * M +
                                  (0.5 * h * mat.internalDamping + 0.25 * h * h) * K;
    for (Eigen::Index a = 0; a < nf; ++a)
      for (Eigen::Index c = 0; c < nf; ++c) A(a, c) = Afull(step.free[a], step.free[c]);
    if (freeAngle) {
      const auto it = std::find(step.free.begin(), step.free.end(), static_cast<int>(ia));
      const auto a = static_cast<Eigen::Index>(it - step.free.begin());
      A(a, a) += 0.5 * h * mat.angleDamping;
    }
    step.factor.compute(A);
  };
  double previous = 0.0;
  int iterations = 0;
  for (; iterations < options_.maxNewtonIterations; ++iterations) {
    residual(w, res);
    const Eigen::MatrixXd& M = res.dynamics.mass;
    if (!M.allFinite() || !res.dynamics.force.allFinite()) {
      if (why) *why = "rod '" + r.name() + "': the mass matrix or the forces are not finite";
      return false;
    }
    for (Eigen::Index a = 0; a < nf; ++a) rf[a] = res.value[step.free[a]];
    factorStepMatrix(M);
    if (step.factor.info() != Eigen::Success) {
      if (why) *why = "rod '" + r.name() + "': the step matrix is not positive definite";
      return false;
    }
    // The residual is M (2 w - 2 v) + ..., twice the A-scaled one.
    const Eigen::VectorXd dw = step.factor.solve(-0.5 * rf);
    for (Eigen::Index a = 0; a < nf; ++a) w[step.free[a]] += dw[a];
    // Size of the correction as the mass-weighted RMS displacement of the rod's points over
    // the step (m): h sqrt(dw^T M dw / m).
    Eigen::VectorXd dwFull = Eigen::VectorXd::Zero(n);
    for (Eigen::Index a = 0; a < nf; ++a) dwFull[step.free[a]] = dw[a];
    const double change = h * std::sqrt(std::max(0.0, dwFull.dot(M * dwFull)) / r.mass());
    if (!std::isfinite(change)) break;
    if (change <= tolerance) {
      converged = true;
      ++iterations;
      break;
    }
    if (iterations >= 3 && change > 0.9 * previous) break;  // not contracting
    previous = change;
  }
  if (!converged) {
    // The simplified Newton stalled (fast rotation: the velocity-product Jacobian it leaves
    // out is ~h |thetadot| of A): Newton with a forward-difference Jacobian of the residual
    // over the free mean velocities (nf + 1 evaluations), halving the step while |R| grows.
    w = v;
    for (Eigen::Index k = m; k < n; ++k)
      if (r.isPrescribed(static_cast<std::size_t>(k))) w[k] = (step.prescribedNext[k] - q[k]) / h;
    auto freePart = [&](const Residual& x) {
      Eigen::VectorXd out(nf);
      for (Eigen::Index a = 0; a < nf; ++a) out[a] = x.value[step.free[a]];
      return out;
    };
    residual(w, res);
    Eigen::VectorXd R = freePart(res);
    Eigen::MatrixXd Jf(nf, nf);
    Residual probe;
    for (int it = 0; it < options_.maxNewtonIterations && !converged; ++it, ++iterations) {
      if (!R.allFinite()) break;
      for (Eigen::Index a = 0; a < nf; ++a) {
        const int k = step.free[a];
        const double delta = 1e-7 * std::max(1.0, std::abs(w[k]));
        Eigen::VectorXd wp = w;
        wp[k] += delta;
        residual(wp, probe);
        Jf.col(a) = (freePart(probe) - R) / delta;
      }
      const Eigen::VectorXd dw = Jf.partialPivLu().solve(-R);
      if (!dw.allFinite()) break;
      double lambda = 1.0;
      Eigen::VectorXd wTrial = w;
      for (int halving = 0; halving < 12; ++halving, lambda *= 0.5) {
        wTrial = w;
        for (Eigen::Index a = 0; a < nf; ++a) wTrial[step.free[a]] += lambda * dw[a];
        residual(wTrial, probe);
        if (freePart(probe).norm() < R.norm() || halving == 11) break;
      }
      Eigen::VectorXd dwFull = Eigen::VectorXd::Zero(n);
      for (Eigen::Index a = 0; a < nf; ++a) dwFull[step.free[a]] = lambda * dw[a];
      const double change =
          h * std::sqrt(std::max(0.0, dwFull.dot(res.dynamics.mass * dwFull)) / r.mass());
      w = wTrial;
      res = probe;
      R = freePart(res);
      if (change <= tolerance) converged = true;
    }
    if (converged) {
      // Newton's matrix at the solution for the hooks (A, its factor).
      factorStepMatrix(res.dynamics.mass);
      if (step.factor.info() != Eigen::Success) converged = false;
    }
  }
  stats_.newtonIterations += iterations;
  if (!converged) {
    std::ostringstream os;
    os << "rod '" << r.name() << "': the implicit midpoint's Newton iteration did not converge in "
       << iterations << " iterations";
    if (why) *why = os.str();
    return false;
  }
  step.A = A;
  step.freeVelocity.resize(nf);
  for (Eigen::Index a = 0; a < nf; ++a) step.freeVelocity[a] = w[step.free[a]];
  step.b = A * step.freeVelocity;
  step.velocity = step.freeVelocity;
  step.dynamics = std::move(res.dynamics);
  return true;
}

namespace {

// The centre of mass of `rod` at coordinates q, and its velocity along v: a central
// difference over q +- eps v with eps v ~ 1e-6 L (truncation ~1e-12 L, round-off ~1e-10).
void centreOf(const Rod& rod, const Eigen::VectorXd& q, const Eigen::VectorXd& v, Vec2& position,
              Vec2& velocity) {
  thread_local std::optional<Rod> scratch;
  if (!scratch || scratch->size() != rod.size() || scratch->name() != rod.name()) scratch = rod;
  const double L = rod.length();
  const auto m = static_cast<Eigen::Index>(rod.coordinateCount());
  const double speed = v.segment(m + 1, 2).norm() + L * v.head(m + 1).cwiseAbs().maxCoeff();
  const double eps = 1e-6 * L / std::max(speed, 1e-300);
  if (!(speed > 0.0)) {
    scratch->setState(q, v);
    position = scratch->centerOfMass();
    velocity = Vec2(0.0, 0.0);
    return;
  }
  scratch->setState(q + eps * v, v);
  const Vec2 plus = scratch->centerOfMass();
  scratch->setState(q - eps * v, v);
  const Vec2 minus = scratch->centerOfMass();
  position = 0.5 * (plus + minus);
  velocity = (plus - minus) / (2.0 * eps);
}

}  // namespace

// The implicit midpoint rule in the coordinates q = (c, theta0, x0, y0) conserves neither the
// linear momentum nor the motion of the centre of mass exactly (the centre is a nonlinear
// function of q; a spinning free ring drifts by O(h^2)). The centre obeys m r_c'' = F (gravity,
// loads, air drag -nu L r_c'), which the midpoint rule integrates exactly for these forces:
//   V+ = (V (1 - a) + h F / m) / (1 + a),  a = h nu / (2 rhoS),  r_c+ = r_c + h (V + V+) / 2.
// A translation of (x0, y0) moves every point of the rod by the same amount, so shifting q+
// and v+ along (x0, y0) puts the centre exactly on that motion without changing the shape.
// Only on a rod free to translate and free of constraint impulses (else the carried centre is
// dropped and taken again from the state after the step).
void World::correctCentre(std::size_t i, double h, bool constrained) {
  Rod& r = rods_.at(i);
  Centre& c = centres_.at(i);
  const bool translates =
      r.endMode(r.xIndex()) == EndMode::Free && r.endMode(r.yIndex()) == EndMode::Free;
  if (!translates) {
    c.valid = false;
    return;
  }
  if (h == 0.0 || constrained || !c.valid) {
    centreOf(r, r.coordinates(), r.velocities(), c.position, c.velocity);
    c.valid = !constrained;
    return;
  }
  const double tm = time_ + 0.5 * h;
  const Material& mat = r.material();
  Vec2 force = r.mass() * gravity_;
  for (const PointForce& pf : pointForces_)
    if (pf.rod == i && tm >= pf.from && tm < pf.to) force += pf.force;
  for (const DistributedForce& df : distributed_)
    if (df.rod == i && tm >= df.from && tm < df.to) force += r.length() * df.forcePerLength;
  const double a = 0.5 * h * mat.airDrag / mat.massPerLength;
  const Vec2 vNext = (c.velocity * (1.0 - a) + (h / r.mass()) * force) / (1.0 + a);
  const Vec2 pNext = c.position + 0.5 * h * (c.velocity + vNext);
  Vec2 position, velocity;
  centreOf(r, r.coordinates(), r.velocities(), position, velocity);
  Eigen::VectorXd q = r.coordinates(), v = r.velocities();
  const auto ix = static_cast<Eigen::Index>(r.xIndex()), iy = static_cast<Eigen::Index>(r.yIndex());
  q[ix] += pNext.x() - position.x();
  q[iy] += pNext.y() - position.y();
  v[ix] += vNext.x() - velocity.x();
  v[iy] += vNext.y() - velocity.y();
  r.setState(q, v);
  c.position = pNext;
  c.velocity = vNext;
}

}  // namespace sc::physics
