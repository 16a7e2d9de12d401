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

#include "quadrature.h"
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
                         RodOutcome& outcome) {
  std::string* why = &outcome.why;
  Rod& r = rods_.at(i);
  const Material& mat = r.material();
  const auto n = static_cast<Eigen::Index>(r.size());
  const auto m = static_cast<Eigen::Index>(r.coordinateCount());
  // The residual is evaluated on the rod itself at trial states; its state is put back on
  // every return (cheaper than a copy of the rod at every step).
  const Eigen::VectorXd q = r.coordinates();
  const Eigen::VectorXd v = r.velocities();
  struct RestoreState {
    Rod& rod;
    const Eigen::VectorXd &q, &v;
    ~RestoreState() { rod.setState(q, v); }
  } restore{r, q, v};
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

  // The midpoint residual at w given M and f at (q_m, w).
  auto residualWith = [&](const Eigen::VectorXd& wf, const Eigen::MatrixXd& M,
                          const Eigen::VectorXd& force, Eigen::VectorXd& value) {
    Eigen::VectorXd vPlus = vEnd;
    for (int k : step.free) vPlus[k] = 2.0 * wf[k] - v[k];
    Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
    d.head(m) = q.head(m) + 0.5 * h * wf.head(m) - r.restCoordinates();
    if (r.hasRootSpring()) d[m] = q[m] + 0.5 * h * wf[m] - r.prescribedValue(r.angleIndex(), tm);
    Eigen::VectorXd damping =
        mat.internalDamping * (K * wf) + (mat.airDrag / mat.massPerLength) * (M * wf);
    if (freeAngle) damping[ia] += mat.angleDamping * wf[ia];
    value = M * (vPlus - v) - h * (force - K * d - damping);
    if (impulse.size() == n) value -= impulse;
  };
  auto residual = [&](const Eigen::VectorXd& wf, Residual& out) {
    r.setState(q + 0.5 * h * wf, wf);
    evaluateAt(r, i, tm, out.dynamics);
    residualWith(wf, out.dynamics.mass, out.dynamics.force, out.value);
  };

  // Scratch reused between calls on one thread (no allocation of the matrices per step).
  thread_local Residual res, probe;
  thread_local Eigen::MatrixXd A, Afull;
  A.resize(nf, nf);
  const double lengthScale = r.length();
  const double tolerance = options_.newtonTolerance * lengthScale;
  bool converged = false;
  Eigen::VectorXd rf(nf);
  // The simplified Newton's matrix over the free coordinates at mass matrix M (the
  // semi-implicit one at h / 2), factored into step.factor.
  auto factorStepMatrix = [&](const Eigen::MatrixXd& M) {
    Afull = (1.0 + 0.5 * h * mat.airDrag / mat.massPerLength) * M +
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
  // Predictor, second part: a linear step with the stale M and f of the previous steps (f
  // extrapolated linearly in time to t + h/2), exact in the stiff linear terms (K, damping)
  // that the extrapolation above cannot follow at a coarse step (omega h > 1): it takes the
  // first correction from ~1e-3 L to ~6e-5 L on the heavy swing at 1/60 s (docs/DESIGN.md,
  // Time stepping). The iterations below factor their matrix once, at the first (fresh)
  // M(q_m), and keep it (M moves by O(h |dw|) over the iterations: the contraction is the same).
  bool factored = false;
  if (stale_.size() > i && stale_[i].count > 0 && stale_[i].mass.rows() == n &&
      stale_[i].mass.allFinite()) {
    const Stale& st = stale_[i];
    Eigen::VectorXd force = st.force[1];
    if (st.count == 2 && st.time[1] > st.time[0])
      force += (st.force[1] - st.force[0]) * ((tm - st.time[1]) / (st.time[1] - st.time[0]));
    if (force.allFinite()) {
      factorStepMatrix(st.mass);
      if (step.factor.info() == Eigen::Success) {
        factored = true;
        Eigen::VectorXd value;
        residualWith(w, st.mass, force, value);
        for (Eigen::Index a = 0; a < nf; ++a) rf[a] = value[step.free[a]];
        const Eigen::VectorXd dw = step.factor.solve(-0.5 * rf);
        if (dw.allFinite())
          for (Eigen::Index a = 0; a < nf; ++a) w[step.free[a]] += dw[a];
      }
    }
  }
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
    if (iterations == 0 || !factored) {
      factorStepMatrix(M);
      if (step.factor.info() != Eigen::Success) {
        if (why) *why = "rod '" + r.name() + "': the step matrix is not positive definite";
        return false;
      }
      factored = true;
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
    // Stop when the correction, or the error left after it, is below the tolerance: with the
    // measured contraction rho = change / previous the error left is rho / (1 - rho) x change
    // (Hairer & Wanner, Solving ODEs II, IV.8: the simplified Newton's stopping test).
    const double rho = iterations > 0 && previous > 0.0 ? change / previous : 0.0;
    if (change <= tolerance ||
        (rho > 0.0 && rho < 0.5 && rho / (1.0 - rho) * change <= tolerance)) {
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
  outcome.newtonIterations += iterations;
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
  PendingStale& pending = pendingStale_[i];  // sized by attemptMidpoint
  pending.valid = true;
  pending.mass = res.dynamics.mass;
  pending.force = res.dynamics.force;
  pending.time = tm;
  std::swap(step.dynamics, res.dynamics);  // res keeps the old storage for the next call
  return true;
}

// After a step: the accepted midpoint attempt's last evaluation becomes the newest stale
// entry; a step taken semi-implicitly (a fallback) clears them, a rejected one keeps them.
void World::commitStale(bool accepted, bool fallback) {
  if (stale_.size() != rods_.size()) stale_.assign(rods_.size(), Stale{});
  for (std::size_t i = 0; i < rods_.size(); ++i) {
    const bool have = i < pendingStale_.size() && pendingStale_[i].valid;
    Stale& st = stale_[i];
    if (accepted && !fallback && have) {
      PendingStale& p = pendingStale_[i];
      if (st.count > 0) {
        std::swap(st.force[0], st.force[1]);
        st.time[0] = st.time[1];
      }
      st.count = std::min(2, st.count + 1);
      st.mass.swap(p.mass);
      st.force[1].swap(p.force);
      st.time[1] = p.time;
    } else if (accepted || fallback) {
      st.count = 0;
    }
    if (i < pendingStale_.size()) pendingStale_[i].valid = false;
  }
}

namespace {

// The centre of mass of `rod` at coordinates q, and its velocity along v: a central
// difference over q +- eps v with eps v ~ 1e-6 L (truncation ~1e-12 L, round-off ~1e-10).
void centreOf(const Rod& rod, const Eigen::VectorXd& q, const Eigen::VectorXd& v, Vec2& position,
              Vec2& velocity) {
  thread_local std::optional<Rod> scratch;
  if (!scratch || scratch->size() != rod.size() || scratch->name() != rod.name() ||
      scratch->lengths() != rod.lengths())
    scratch = rod;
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

namespace sc::physics {

namespace {

// The mechanical energy of a rod at its state (kinetic + elastic + gravity, J), its energy
// scale (the same with gravity measured from the lowest a rod of its length can reach
// hanging from its root (x0, y0): V_g + m g.r0 + m |g| L / 2 >= 0), its centroid and, for
// `other` (the step's mean velocity), 1/2 other^T M other, all from one Rod::motionEnergy pass.
struct RodEnergy {
  double energy = 0.0, scale = 0.0, kinetic = 0.0, otherKinetic = 0.0;
  Vec2 centroid{0.0, 0.0};
};

RodEnergy rodEnergy(const Rod& r, const Vec2& gravity, double t,
                    const Eigen::VectorXd* other = nullptr) {
  const Eigen::VectorXd& q = r.coordinates();
  const MotionEnergy d = r.motionEnergy(gravity, other);
  const Vec2 root(q[static_cast<Eigen::Index>(r.xIndex())],
                  q[static_cast<Eigen::Index>(r.yIndex())]);
  RodEnergy e;
  e.energy = d.kinetic + r.elasticEnergy(t) + d.gravity;
  e.kinetic = d.kinetic;
  e.otherKinetic = d.otherKinetic;
  e.centroid = d.centroid;
  e.scale =
      std::max(0.0, e.energy + r.mass() * (gravity.dot(root) + 0.5 * gravity.norm() * r.length()));
  return e;
}

bool driven(const Rod& r) {
  for (std::size_t k : {r.angleIndex(), r.xIndex(), r.yIndex()})
    if (r.endMode(k) == EndMode::Driven) return true;
  return false;
}

}  // namespace

// The energy guard (docs/DESIGN.md, Time stepping, "Energy guard"). The midpoint rule conserves
// the energy of the linear part exactly but not that of the full rod (M depends on q): on a
// fast whip at a coarse step it can gain energy without bound. The guard carries a budget,
// the energy at the start plus the work of the loads minus the dissipation of damping and air
// drag, and redoes with the semi-implicit scheme (which never gains energy) a step that
// would take the energy above it by more than energyTolerance x the energy scale. The rods'
// terms are computed on their own tasks (forEachRod) and summed in rod order.
void World::beginEnergyGuard(double h, EnergyStart& s) {
  s.active = false;
  if (options_.integrator != Integrator::Midpoint || !(options_.energyTolerance > 0.0)) return;
  for (const Rod& r : rods_)
    if (driven(r)) {
      energy_.valid = false;
      return;
    }
  const std::size_t n = rods_.size();
  // The state the guard measured at the end of the last step is the state now (compared on
  // the rods' tasks by step(); else: a new run, or a state set from outside).
  bool same = energy_.valid && energy_.q.size() == n && energy_.centroid.size() == n &&
              sameState_.size() == n;
  for (std::size_t i = 0; same && i < n; ++i) same = sameState_[i] != 0;
  guardTerms_.resize(n);
  guardQ_.resize(n);
  guardV_.resize(n);
  if (!same) {
    // The budget starts again from this energy.
    energy_.q.resize(n);
    energy_.v.resize(n);
    energy_.centroid.resize(n);
    forEachRod([&](std::size_t i) {
      const RodEnergy e = rodEnergy(rods_[i], gravity_, time_);
      guardTerms_[i].energy = e.energy;
      energy_.centroid[i] = e.centroid;
      energy_.q[i] = rods_[i].coordinates();
      energy_.v[i] = rods_[i].velocities();
    });
    energy_.energy = 0.0;
    for (std::size_t i = 0; i < n; ++i) energy_.energy += guardTerms_[i].energy;
    energy_.budget = energy_.energy;
    energy_.valid = true;
  }
  s.active = true;
  s.energy = energy_.energy;
  const double tm = time_ + 0.5 * h;
  s.points.resize(pointForces_.size());
  s.angles.resize(pointForces_.size());
  for (std::size_t k = 0; k < pointForces_.size(); ++k) {
    const PointForce& pf = pointForces_[k];
    if (tm >= pf.from && tm < pf.to && pf.rod < n) {
      s.points[k] = rods_[pf.rod].position(pf.s);
      s.angles[k] = rods_[pf.rod].angle(pf.s);
    }
  }
  s.centres = energy_.centroid;
}

void World::computeGuardTerms(std::size_t i, const EnergyStart& s, double h) {
  const Rod& r = rods_[i];
  RodGuardTerms& g = guardTerms_[i];
  const double tm = time_ + 0.5 * h;
  // Damping and air drag dissipate h w^T (mu K + nu / rhoS M + tau) w over the step (the
  // midpoint equation times w), w the step's mean velocity; w^T M w is twice the kinetic
  // energy at velocity w, from the same pass as the energy.
  const Material& mat = r.material();
  thread_local Eigen::VectorXd w;
  w = (r.coordinates() - energy_.q[i]) / h;
  const RodEnergy e = rodEnergy(r, gravity_, time_ + h, mat.airDrag > 0.0 ? &w : nullptr);
  g.energy = e.energy;
  g.scale = e.scale;
  g.kinetic = e.kinetic;
  g.centroid = e.centroid;
  double rate = mat.internalDamping * w.dot(r.stiffness() * w);
  if (mat.airDrag > 0.0) rate += (mat.airDrag / mat.massPerLength) * 2.0 * e.otherKinetic;
  if (r.endMode(r.angleIndex()) == EndMode::Free) {
    const double wa = w[static_cast<Eigen::Index>(r.angleIndex())];
    rate += mat.angleDamping * wa * wa;
  }
  g.dissipated = h * rate;
  // The loads are constant over the step (world axes): their work is force x displacement
  // (of the centroid for a distributed load).
  g.work = 0.0;
  for (std::size_t k : loadsOf_[i].point) {
    const PointForce& pf = pointForces_[k];
    if (tm >= pf.from && tm < pf.to)
      g.work +=
          pf.force.dot(r.position(pf.s) - s.points[k]) + pf.torque * (r.angle(pf.s) - s.angles[k]);
  }
  for (std::size_t k : loadsOf_[i].distributed) {
    const DistributedForce& df = distributed_[k];
    if (tm >= df.from && tm < df.to)
      g.work += r.length() * df.forcePerLength.dot(e.centroid - s.centres[i]);
  }
  guardQ_[i] = r.coordinates();
  guardV_[i] = r.velocities();
}

bool World::checkEnergyGuard(const EnergyStart& s, double h, bool fallback, bool termsReady) {
  if (!s.active || !energy_.valid) return true;
  const std::size_t n = rods_.size();
  if (!termsReady) forEachRod([&](std::size_t i) { computeGuardTerms(i, s, h); });
  double energy = 0.0, scale = 0.0, dissipated = 0.0, work = 0.0, kinetic = 0.0;
  for (const RodGuardTerms& g : guardTerms_) {
    energy += g.energy;
    scale += g.scale;
    kinetic += g.kinetic;
    dissipated += g.dissipated;
    work += g.work;
  }
  const double budget = energy_.budget + work - dissipated;
  const double allowed = budget + options_.energyTolerance * scale;
  if (!fallback && energy > allowed) return false;
  if (fallback && energy > allowed) {
    // The semi-implicit step gained energy too (its velocity-product terms are explicit: a
    // whip at a coarse step): the last resort. When the end shape is within the budget, the
    // end velocities are scaled down so that the energy lands on it (or the velocities are
    // zeroed when the shape alone is above it); when the end shape is beyond the tolerance,
    // the step keeps the start shape, which was within it, with its velocities scaled so.
    // Rare: a few steps of a violent whip at a coarse fixed step (docs/DESIGN.md).
    double potential = energy - kinetic;
    if (potential > allowed) {
      energy = kinetic = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        rods_[i].setState(energy_.q[i], energy_.v[i]);
        const RodEnergy e = rodEnergy(rods_[i], gravity_, time_ + h);
        energy += e.energy;
        kinetic += e.kinetic;
        guardTerms_[i].centroid = e.centroid;
      }
      potential = energy - kinetic;
    }
    const double alpha =
        kinetic > 0.0 ? std::sqrt(std::clamp((budget - potential) / kinetic, 0.0, 1.0)) : 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      Rod& r = rods_[i];
      r.setState(r.coordinates(), alpha * r.velocities());
      guardQ_[i] = r.coordinates();
      guardV_[i] = r.velocities();
    }
    energy = potential + alpha * alpha * kinetic;
    ++stats_.energyProjections;
  }
  // The budget is never raised (raising it to a fallback's energy would let it ratchet up
  // by the tolerance at each fallback): every accepted state stays within the tolerance.
  energy_.budget = budget;
  energy_.energy = energy;
  energy_.q.swap(guardQ_);  // the end states; guardQ_ / V_ keep the storage for the next step
  energy_.v.swap(guardV_);
  for (std::size_t i = 0; i < n; ++i) energy_.centroid[i] = guardTerms_[i].centroid;
  return true;
}

}  // namespace sc::physics
