// Semi-implicit Euler for several rods with an adaptive step (docs/DESIGN.md, Time stepping;
// the scheme of Bertails-Descoubes 2012, section 3.4: stiffness, internal damping and air drag
// implicit, the rest explicit), and the driver of the implicit midpoint rule (integrator.cpp).
#include "superclothoid/physics/world.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <sstream>
#include <stdexcept>

#include "superclothoid/geometry/input_error.h"
#include "worker_pool.h"

namespace sc::physics {
using namespace sc::geometry;

std::size_t World::addRod(Rod rod) {
  rods_.push_back(std::move(rod));
  return rods_.size() - 1;
}

RodDynamics World::evaluate(std::size_t i) const {
  RodDynamics out;
  evaluateAt(rods_.at(i), i, time_, out);
  return out;
}

void World::indexLoads() {
  if (loadsIndexed()) return;
  loadsOf_.assign(rods_.size(), RodLoads{});
  for (std::size_t k = 0; k < pointForces_.size(); ++k)
    if (pointForces_[k].rod < rods_.size()) loadsOf_[pointForces_[k].rod].point.push_back(k);
  for (std::size_t k = 0; k < distributed_.size(); ++k)
    if (distributed_[k].rod < rods_.size()) loadsOf_[distributed_[k].rod].distributed.push_back(k);
  indexedPoint_ = pointForces_.size();
  indexedDistributed_ = distributed_.size();
}

// M, f and the energies of `r` (rod i of the world, possibly at a trial state) at time t.
// The loads are those of rod i, in the order they were added (by the index when it is
// current, else by a scan of all loads: the same loads in the same order).
void World::evaluateAt(const Rod& r, std::size_t i, double t, RodDynamics& out) const {
  thread_local std::vector<PointLoad> loads;
  loads.clear();
  Vec2 dist(0, 0);
  auto point = [&](const PointForce& pf) {
    if (t >= pf.from && t < pf.to) loads.push_back({pf.s, pf.force, pf.torque});
  };
  auto distributed = [&](const DistributedForce& df) {
    if (t >= df.from && t < df.to) dist += df.forcePerLength;
  };
  if (loadsIndexed()) {
    for (std::size_t k : loadsOf_[i].point) point(pointForces_[k]);
    for (std::size_t k : loadsOf_[i].distributed) distributed(distributed_[k]);
  } else {
    for (const PointForce& pf : pointForces_)
      if (pf.rod == i) point(pf);
    for (const DistributedForce& df : distributed_)
      if (df.rod == i) distributed(df);
  }
  r.evaluate(gravity_, dist, loads, t, out);
}

// Rods in chunks of kRodsPerTask (a task of ~50-100 us on the meadow's blades: fewer would
// spend more on handing out tasks than on work); the chunks are independent, so their order
// and threads do not change any result.
void World::forEachRod(const std::function<void(std::size_t)>& body) {
  constexpr std::size_t kRodsPerTask = 16;
  const std::size_t n = rods_.size();
  const std::size_t tasks = (n + kRodsPerTask - 1) / kRodsPerTask;
  const int threads =
      std::min<long long>(detail::resolveThreads(options_.threads), static_cast<long long>(tasks));
  if (threads <= 1) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
  if (!workers_.pool || workers_.pool->workers() != threads - 1)
    workers_.pool = std::make_shared<detail::WorkerPool>(threads - 1);
  workers_.pool->run(tasks, [&](std::size_t task) {
    const std::size_t end = std::min(n, (task + 1) * kRodsPerTask);
    for (std::size_t i = task * kRodsPerTask; i < end; ++i) body(i);
  });
}

// (M (1 + h nu/rhoS) + h mu K + h tau + h^2 K) v+ = M v + h (f - K (q - q_rest)), reduced to
// the free coordinates with the prescribed velocities at t+h moved to the right-hand side.
RodStep World::assemble(std::size_t i, double h) const {
  const Rod& r = rods_.at(i);
  RodStep step;
  evaluateAt(r, i, time_, step.dynamics);
  const Material& mat = r.material();
  const auto n = static_cast<Eigen::Index>(r.size());
  const Eigen::MatrixXd& M = step.dynamics.mass;
  const Eigen::MatrixXd& K = r.stiffness();
  Eigen::MatrixXd A =
      (1.0 + h * mat.airDrag / mat.massPerLength) * M + (h * mat.internalDamping + h * h) * K;
  const auto ia = static_cast<Eigen::Index>(r.angleIndex());
  if (r.endMode(r.angleIndex()) == EndMode::Free) A(ia, ia) += h * mat.angleDamping;
  // The elastic force with the root spring's rest at t+h (a driven clamp).
  Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
  const Eigen::VectorXd& q = r.coordinates();
  const auto m = static_cast<Eigen::Index>(r.coordinateCount());
  d.head(m) = q.head(m) - r.restCoordinates();
  if (r.hasRootSpring()) d[m] = q[m] - r.prescribedValue(r.angleIndex(), time_ + h);
  Eigen::VectorXd b = M * r.velocities() + h * (step.dynamics.force - K * d);

  step.free = r.freeIndices();
  step.prescribedNext = q;
  step.prescribedVelocityNext = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd vp = Eigen::VectorXd::Zero(n);
  for (Eigen::Index k = m; k < n; ++k) {
    if (!r.isPrescribed(static_cast<std::size_t>(k))) continue;
    step.prescribedNext[k] = r.prescribedValue(static_cast<std::size_t>(k), time_ + h);
    vp[k] = r.prescribedVelocity(static_cast<std::size_t>(k), time_ + h);
  }
  step.prescribedVelocityNext = vp;
  const Eigen::VectorXd bFull = b - A * vp;  // vp is zero on the free coordinates
  const auto nf = static_cast<Eigen::Index>(step.free.size());
  step.A.resize(nf, nf);
  step.b.resize(nf);
  for (Eigen::Index a = 0; a < nf; ++a) {
    step.b[a] = bFull[step.free[a]];
    for (Eigen::Index c = 0; c < nf; ++c) step.A(a, c) = A(step.free[a], step.free[c]);
  }
  step.factor.compute(step.A);
  if (step.factor.info() == Eigen::Success) {
    step.freeVelocity = step.factor.solve(step.b);
  } else {
    step.freeVelocity = Eigen::VectorXd::Constant(nf, std::nan(""));
  }
  step.velocity = step.freeVelocity;
  return step;
}

void World::update(std::size_t i, const RodStep& step, double h) {
  Rod& r = rods_.at(i);
  Eigen::VectorXd q = step.prescribedNext;
  Eigen::VectorXd v = step.prescribedVelocityNext;
  const Eigen::VectorXd& q0 = r.coordinates();
  const Eigen::VectorXd& v0 = r.velocities();
  if (step.midpoint) {
    // q+ = q + h w, v+ = 2 w - v; prescribed velocities exact at t + h.
    for (std::size_t k = r.coordinateCount(); k < r.size(); ++k)
      if (r.isPrescribed(k)) v[static_cast<Eigen::Index>(k)] = r.prescribedVelocity(k, time_ + h);
    for (std::size_t a = 0; a < step.free.size(); ++a) {
      const int k = step.free[a];
      const double w = step.velocity[static_cast<Eigen::Index>(a)];
      q[k] = q0[k] + h * w;
      v[k] = step.endVelocity.size() == static_cast<Eigen::Index>(step.free.size())
                 ? step.endVelocity[static_cast<Eigen::Index>(a)]
                 : 2.0 * w - v0[k];
    }
    r.setState(q, v);
    return;
  }
  for (std::size_t a = 0; a < step.free.size(); ++a) {
    const int k = step.free[a];
    v[k] = step.velocity[static_cast<Eigen::Index>(a)];
    q[k] = q0[k] + h * v[k];
  }
  r.setState(q, v);
}

// The first rod (in rod order) whose task failed: its reason in `why`. The same rod for
// any thread count, since every rod's task runs.
bool World::collectOutcomes(std::string* why) {
  bool ok = true;
  for (RodOutcome& o : outcomes_) {
    stats_.newtonIterations += o.newtonIterations;
    o.newtonIterations = 0;
    if (!o.ok && ok) {
      ok = false;
      if (why) *why = o.why;
    }
  }
  return ok;
}

bool World::attempt(double h, bool checkChange, std::string* why) {
  const std::size_t n = rods_.size();
  steps_.resize(n);
  outcomes_.assign(n, RodOutcome{});
  auto fail = [&](std::size_t i, const std::string& what) {
    outcomes_[i].ok = false;
    outcomes_[i].why = "rod '" + rods_[i].name() + "': " + what;
  };
  forEachRod([&](std::size_t i) {
    steps_[i] = assemble(i, h);
    const RodStep& s = steps_[i];
    if (!s.dynamics.mass.allFinite() || !s.dynamics.force.allFinite())
      fail(i, "the mass matrix or the forces are not finite");
    else if (s.factor.info() != Eigen::Success) fail(i, "the step matrix is not positive definite");
  });
  if (!collectOutcomes(why)) return false;
  for (const auto& hook : hooks_) {
    std::string reason;
    if (!hook->adjustVelocities(*this, steps_, time_, h, &reason)) {
      if (why) *why = reason.empty() ? std::string("a step hook failed") : reason;
      return false;
    }
  }
  const double gh = gravity_.norm() * h;
  forEachRod([&](std::size_t i) {
    const RodStep& s = steps_[i];
    if (!s.velocity.allFinite()) {
      fail(i, "the velocities are not finite");
      return;
    }
    if (!checkChange) return;
    const Rod& r = rods_[i];
    Eigen::VectorXd vNew = s.prescribedVelocityNext;
    for (std::size_t a = 0; a < s.free.size(); ++a)
      vNew[s.free[a]] = s.velocity[static_cast<Eigen::Index>(a)];
    const Eigen::VectorXd dv = vNew - r.velocities();
    const double change = std::sqrt(std::max(0.0, dv.dot(s.dynamics.mass * dv)));
    const double base = std::sqrt(2.0 * s.dynamics.kineticEnergy);
    const double allowed =
        options_.maxRelativeChange * base + std::sqrt(r.mass()) * (options_.velocityFloor + gh);
    if (change > allowed) {
      std::ostringstream os;
      os << "velocity change " << change << " above " << allowed << " (kg^1/2 m/s)";
      fail(i, os.str());
    }
  });
  if (!collectOutcomes(why)) return false;
  forEachRod([&](std::size_t i) { update(i, steps_[i], h); });
  return true;
}

// One attempt with the configured integrator; an implicit midpoint step that meets a contact
// is redone with the semi-implicit scheme (docs/DESIGN.md, Time stepping).
bool World::step(double h, bool check, std::string* why) {
  lastWasFallback_ = false;
  errorRatio_ = 0.0;
  indexLoads();
  if (options_.integrator == Integrator::SemiImplicit) return attempt(h, check, why);
  if (history_.size() != rods_.size()) history_.assign(rods_.size(), History{});
  // The start states, and whether each is the state the energy guard measured last
  // (beginEnergyGuard), on the rods' tasks.
  const std::size_t n = rods_.size();
  start_.resize(n);
  const bool compare = energy_.valid && energy_.q.size() == n && energy_.v.size() == n;
  sameState_.assign(n, 0);
  forEachRod([&](std::size_t i) {
    History& s = start_[i];
    const Rod& r = rods_[i];
    s.valid = true;
    s.t = time_;
    s.q = r.coordinates();
    s.v = r.velocities();
    if (compare)
      sameState_[i] =
          energy_.q[i].size() == s.q.size() && energy_.q[i] == s.q && energy_.v[i] == s.v;
  });
  EnergyStart& energyStart = energyStart_;
  beginEnergyGuard(h, energyStart);
  bool touching = false;
  bool ok = attemptMidpoint(h, check, why, &touching);
  if (ok && !checkEnergyGuard(energyStart, h, false, true)) {
    // The step broke the energy budget (integrator.cpp, the energy guard): undo it and take
    // it with the semi-implicit scheme.
    for (std::size_t i = 0; i < rods_.size(); ++i) rods_[i].setState(start_[i].q, start_[i].v);
    ++stats_.energyFallbacks;
    ok = false;
    touching = true;
  }
  // Fixed steps: a step whose midpoint equation Newton cannot solve (a whip-like unrolling at
  // a coarse step) is taken with the semi-implicit scheme rather than ending the run; the
  // adaptive driver instead retries it smaller.
  if (!ok && !touching && !check && errorRatio_ <= 1.0) touching = true;
  if (touching) {
    centres_.clear();  // contact forces move the centres of mass: start again after it
    ++stats_.semiImplicitFallbacks;
    lastWasFallback_ = true;
    errorRatio_ = 0.0;
    ok = attempt(h, check, why);
    if (ok) checkEnergyGuard(energyStart, h, true, false);
  }
  commitStale(ok, lastWasFallback_);
  if (ok) history_.swap(start_);  // start_ keeps the old vectors' storage for the next step
  return ok;
}

bool World::attemptMidpoint(double h, bool checkError, std::string* why, bool* touching) {
  // The hooks' constraint impulse enters the midpoint equation: the step is solved again
  // with the impulse of the previous pass held fixed (the velocity-product and mass terms
  // then see the constrained motion; without it a spinning looped ring loses energy at first
  // order), until the hooks change the mean velocity by less than newtonTolerance x L / h.
  const std::size_t n = rods_.size();
  steps_.resize(n);
  std::vector<RodStep>& steps = steps_;
  impulses_.resize(n);
  for (Eigen::VectorXd& impulse : impulses_) impulse.resize(0);
  if (pendingStale_.size() != n) pendingStale_.resize(n);
  outcomes_.assign(n, RodOutcome{});
  // Rod i's end check and local error estimate (on its task).
  auto estimate = [&](std::size_t i) {
    const RodStep& s = steps[i];
    const Rod& r = rods_[i];
    RodOutcome& outcome = outcomes_[i];
    if (!s.velocity.allFinite()) {
      outcome.ok = false;
      outcome.why = "rod '" + r.name() + "': the velocities are not finite";
      return;
    }
    if (!checkError) return;
    // The local error estimate (Milne's device): the distance between the step's positions
    // and those of the cubic Hermite extrapolation of the last two states (q + h v on the
    // first step), as the mass-weighted RMS distance of the rod's points (m) relative to L.
    const Eigen::VectorXd& q = r.coordinates();
    const Eigen::VectorXd& v = r.velocities();
    Eigen::VectorXd predicted = q + h * v;
    const History& past = history_[i];
    if (past.valid && time_ - past.t > 0.0) {
      const double H = time_ - past.t;
      const double x = 1.0 + h / H;
      const double x2 = x * x, x3 = x2 * x;
      predicted = (2 * x3 - 3 * x2 + 1) * past.q + (x3 - 2 * x2 + x) * H * past.v +
                  (-2 * x3 + 3 * x2) * q + (x3 - x2) * H * v;
    }
    Eigen::VectorXd diff = Eigen::VectorXd::Zero(q.size());
    for (std::size_t a = 0; a < s.free.size(); ++a) {
      const int k = s.free[a];
      diff[k] = q[k] + h * s.velocity[static_cast<Eigen::Index>(a)] - predicted[k];
    }
    const double error = std::sqrt(std::max(0.0, diff.dot(s.dynamics.mass * diff)) / r.mass());
    const double ratio = error / (options_.tolerance * r.length());
    outcome.errorRatio = std::isfinite(ratio) ? ratio : 1e300;
  };
  constexpr int kConstraintPasses = 4;
  for (int pass = 0; pass < kConstraintPasses; ++pass) {
    forEachRod([&](std::size_t i) {
      steps[i].touching = false;
      steps[i].endVelocity.resize(0);
      outcomes_[i].ok = midpointStep(i, h, impulses_[i], steps[i], outcomes_[i]);
      // Without hooks the step is final: its estimate on the same task.
      if (hooks_.empty() && outcomes_[i].ok) estimate(i);
    });
    if (!collectOutcomes(why)) return false;
    // Without hooks nothing changes the velocities: one pass (the loop below would find
    // zero impulses and stop).
    if (hooks_.empty()) break;
    for (const auto& hook : hooks_) {
      std::string reason;
      if (!hook->adjustVelocities(*this, steps, time_, h, &reason)) {
        if (why) *why = reason.empty() ? std::string("a step hook failed") : reason;
        return false;
      }
    }
    for (const RodStep& s : steps)
      if (s.touching) {
        *touching = true;
        return false;
      }
    double worst = 0.0;
    for (std::size_t i = 0; i < rods_.size(); ++i) {
      const RodStep& s = steps[i];
      const Eigen::VectorXd dw = s.velocity - s.freeVelocity;
      if (!dw.allFinite()) break;
      const double change = h * std::sqrt(std::max(0.0, dw.dot(s.A * dw)) / rods_[i].mass());
      worst = std::max(worst, change / (options_.newtonTolerance * rods_[i].length()));
      // The impulse of this pass in momentum units: 2 A (w' - w_free) (A is half the
      // midpoint equation's matrix).
      Eigen::VectorXd& impulse = impulses_[i];
      if (impulse.size() == 0) impulse = Eigen::VectorXd::Zero(rods_[i].size());
      const Eigen::VectorXd di = 2.0 * (s.A * dw);
      for (std::size_t a = 0; a < s.free.size(); ++a)
        impulse[s.free[a]] += di[static_cast<Eigen::Index>(a)];
    }
    if (worst <= 1.0) break;
  }
  if (!hooks_.empty()) forEachRod(estimate);
  // The error ratio over the rods before the first failing one (the rods in order).
  for (const RodOutcome& o : outcomes_) {
    if (!o.ok) break;
    errorRatio_ = std::max(errorRatio_, o.errorRatio);
  }
  if (!collectOutcomes(why)) return false;
  if (checkError && errorRatio_ > 1.0) {
    std::ostringstream os;
    os << "local error " << errorRatio_ << " x the tolerance";
    if (why) *why = os.str();
    return false;
  }
  if (centres_.size() != rods_.size()) centres_.assign(rods_.size(), Centre{});
  forEachRod([&](std::size_t i) {
    // A hook that changed the velocities (a constraint) also moved the centre of mass.
    const bool constrained = steps[i].velocity != steps[i].freeVelocity;
    if (!constrained && !centres_[i].valid) correctCentre(i, 0.0, false);  // starts carrying
    update(i, steps[i], h);
    correctCentre(i, h, constrained);
    if (energyStart_.active && energy_.valid) computeGuardTerms(i, energyStart_, h);
  });
  return true;
}

bool World::tryStep(double h, std::string* why) {
  if (!(h > 0.0)) throw std::invalid_argument("step size must be > 0");
  const bool ok = step(h, false, why);
  if (ok) {
    time_ += h;
    ++stats_.steps;
  }
  return ok;
}

void World::advanceTo(double tEnd) {
  const std::clock_t start = std::clock();
  if (!(options_.maxStep > 0.0)) throw std::invalid_argument("maxStep must be > 0");
  if (currentStep_ <= 0.0 || currentStep_ > options_.maxStep) currentStep_ = options_.maxStep;
  const double eps = 1e-12 * std::max(1.0, std::abs(tEnd));
  while (time_ < tEnd - eps) {
    if (options_.maxAttempts > 0 && stats_.attempts >= options_.maxAttempts) {
      stats_.cpuSeconds += double(std::clock() - start) / CLOCKS_PER_SEC;
      throw RunStopped("stopped at t = " + readableNumber(time_) + " s after " +
                       std::to_string(stats_.attempts) + " attempted steps (" +
                       std::to_string(stats_.retries) +
                       " rejected), the step budget: the adaptive step kept shrinking (last "
                       "step " +
                       readableNumber(currentStep_) + " s)");
    }
    if (options_.deadline && std::chrono::steady_clock::now() > *options_.deadline) {
      stats_.cpuSeconds += double(std::clock() - start) / CLOCKS_PER_SEC;
      throw RunStopped("stopped at t = " + readableNumber(time_) +
                       " s: the time limit was reached");
    }
    ++stats_.attempts;
    double h = options_.adaptive ? currentStep_ : options_.maxStep;
    bool landing = false;
    if (time_ + h >= tEnd - 1e-3 * h) {  // the last step lands exactly on tEnd
      h = tEnd - time_;
      landing = true;
    }
    const bool canRetry = options_.adaptive && h > options_.minStep;
    std::string why;
    const bool ok = step(h, canRetry, &why);
    const bool midpoint = options_.integrator == Integrator::Midpoint && !lastWasFallback_;
    if (ok) {
      time_ = landing ? tEnd : time_ + h;
      ++stats_.steps;
      stats_.minStep = stats_.steps == 1 ? h : std::min(stats_.minStep, h);
      stats_.maxStep = std::max(stats_.maxStep, h);
      if (options_.adaptive && midpoint) {
        // Local error ~ h^3: the usual controller with a safety factor of 0.9, growth at most
        // 2x per step; a landing step (shortened) only ever shrinks the step.
        const double f = std::min(2.0, 0.9 * std::cbrt(1.0 / std::max(errorRatio_, 1e-6)));
        currentStep_ =
            landing ? std::min(currentStep_, currentStep_ * f) : std::min(options_.maxStep, h * f);
        continue;
      }
      if (options_.adaptive && ++successStreak_ >= options_.growAfter &&
          currentStep_ < options_.maxStep) {
        currentStep_ = std::min(2.0 * currentStep_, options_.maxStep);
        successStreak_ = 0;
      }
      continue;
    }
    if (!canRetry) {
      stats_.cpuSeconds += double(std::clock() - start) / CLOCKS_PER_SEC;
      throw NumericalFailure("simulation cannot continue at t = " + readableNumber(time_) +
                             " s (step " + readableNumber(h) + " s): " + why);
    }
    ++stats_.retries;
    successStreak_ = 0;
    if (midpoint && errorRatio_ > 1.0 && std::isfinite(errorRatio_))
      currentStep_ =
          std::max(h * std::max(0.2, 0.9 * std::cbrt(1.0 / errorRatio_)), 0.5 * options_.minStep);
    else currentStep_ = std::max(0.5 * h, 0.5 * options_.minStep);
  }
  stats_.cpuSeconds += double(std::clock() - start) / CLOCKS_PER_SEC;
}

}  // namespace sc::physics
