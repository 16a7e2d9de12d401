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

namespace sc::physics {
using namespace sc::geometry;

std::size_t World::addRod(Rod rod) {
  rods_.push_back(std::move(rod));
  return rods_.size() - 1;
}

RodDynamics World::evaluate(std::size_t i) const { return evaluateAt(rods_.at(i), i, time_); }

// M, f and the energies of `r` (rod i of the world, possibly at a trial state) at time t.
RodDynamics World::evaluateAt(const Rod& r, std::size_t i, double t) const {
  RodDynamics dyn;
  std::vector<PointLoad> loads;
  Vec2 dist(0, 0);
  for (const PointForce& pf : pointForces_)
    if (pf.rod == i && t >= pf.from && t < pf.to) loads.push_back({pf.s, pf.force, pf.torque});
  for (const DistributedForce& df : distributed_)
    if (df.rod == i && t >= df.from && t < df.to) dist += df.forcePerLength;
  r.evaluate(gravity_, dist, loads, t, dyn);
  return dyn;
}

// (M (1 + h nu/rhoS) + h mu K + h tau + h^2 K) v+ = M v + h (f - K (q - q_rest)), reduced to
// the free coordinates with the prescribed velocities at t+h moved to the right-hand side.
RodStep World::assemble(std::size_t i, double h) const {
  const Rod& r = rods_.at(i);
  RodStep step;
  step.dynamics = evaluate(i);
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

bool World::attempt(double h, bool checkChange, std::string* why) {
  std::vector<RodStep> steps;
  steps.reserve(rods_.size());
  auto describe = [&](std::size_t i, const std::string& what) {
    if (why) *why = "rod '" + rods_[i].name() + "': " + what;
  };
  for (std::size_t i = 0; i < rods_.size(); ++i) {
    steps.push_back(assemble(i, h));
    const RodStep& s = steps.back();
    if (!s.dynamics.mass.allFinite() || !s.dynamics.force.allFinite()) {
      describe(i, "the mass matrix or the forces are not finite");
      return false;
    }
    if (s.factor.info() != Eigen::Success) {
      describe(i, "the step matrix is not positive definite");
      return false;
    }
  }
  for (const auto& hook : hooks_) {
    std::string reason;
    if (!hook->adjustVelocities(*this, steps, time_, h, &reason)) {
      if (why) *why = reason.empty() ? std::string("a step hook failed") : reason;
      return false;
    }
  }
  const double gh = gravity_.norm() * h;
  for (std::size_t i = 0; i < rods_.size(); ++i) {
    const RodStep& s = steps[i];
    if (!s.velocity.allFinite()) {
      describe(i, "the velocities are not finite");
      return false;
    }
    if (!checkChange) continue;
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
      describe(i, os.str());
      return false;
    }
  }
  for (std::size_t i = 0; i < rods_.size(); ++i) update(i, steps[i], h);
  return true;
}

// One attempt with the configured integrator; an implicit midpoint step that meets a contact
// is redone with the semi-implicit scheme (docs/DESIGN.md, Time stepping).
bool World::step(double h, bool check, std::string* why) {
  lastWasFallback_ = false;
  errorRatio_ = 0.0;
  if (options_.integrator == Integrator::SemiImplicit) return attempt(h, check, why);
  if (history_.size() != rods_.size()) history_.assign(rods_.size(), History{});
  std::vector<History> start(rods_.size());
  for (std::size_t i = 0; i < rods_.size(); ++i)
    start[i] = {true, time_, rods_[i].coordinates(), rods_[i].velocities()};
  const EnergyStart energyStart = beginEnergyGuard(h);
  bool touching = false;
  bool ok = attemptMidpoint(h, check, why, &touching);
  if (ok && !checkEnergyGuard(energyStart, h, false)) {
    // The step broke the energy budget (integrator.cpp, the energy guard): undo it and take
    // it with the semi-implicit scheme.
    for (std::size_t i = 0; i < rods_.size(); ++i) rods_[i].setState(start[i].q, start[i].v);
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
    if (ok) checkEnergyGuard(energyStart, h, true);
  }
  commitStale(ok, lastWasFallback_);
  if (ok) history_ = std::move(start);
  return ok;
}

bool World::attemptMidpoint(double h, bool checkError, std::string* why, bool* touching) {
  // The hooks' constraint impulse enters the midpoint equation: the step is solved again
  // with the impulse of the previous pass held fixed (the velocity-product and mass terms
  // then see the constrained motion; without it a spinning looped ring loses energy at first
  // order), until the hooks change the mean velocity by less than newtonTolerance x L / h.
  std::vector<RodStep> steps(rods_.size());
  std::vector<Eigen::VectorXd> impulses(rods_.size());
  constexpr int kConstraintPasses = 4;
  for (int pass = 0; pass < kConstraintPasses; ++pass) {
    for (std::size_t i = 0; i < rods_.size(); ++i) {
      steps[i].touching = false;
      steps[i].endVelocity.resize(0);
      if (!midpointStep(i, h, impulses[i], steps[i], why)) return false;
    }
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
      if (impulses[i].size() == 0) impulses[i] = Eigen::VectorXd::Zero(rods_[i].size());
      const Eigen::VectorXd di = 2.0 * (s.A * dw);
      for (std::size_t a = 0; a < s.free.size(); ++a)
        impulses[i][s.free[a]] += di[static_cast<Eigen::Index>(a)];
    }
    if (worst <= 1.0) break;
  }
  for (std::size_t i = 0; i < rods_.size(); ++i) {
    const RodStep& s = steps[i];
    const Rod& r = rods_[i];
    if (!s.velocity.allFinite()) {
      if (why) *why = "rod '" + r.name() + "': the velocities are not finite";
      return false;
    }
    if (!checkError) continue;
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
    errorRatio_ = std::max(errorRatio_, std::isfinite(ratio) ? ratio : 1e300);
  }
  if (checkError && errorRatio_ > 1.0) {
    std::ostringstream os;
    os << "local error " << errorRatio_ << " x the tolerance";
    if (why) *why = os.str();
    return false;
  }
  if (centres_.size() != rods_.size()) centres_.assign(rods_.size(), Centre{});
  for (std::size_t i = 0; i < rods_.size(); ++i) {
    // A hook that changed the velocities (a constraint) also moved the centre of mass.
    const bool constrained = steps[i].velocity != steps[i].freeVelocity;
    if (!constrained && !centres_[i].valid) correctCentre(i, 0.0, false);  // starts carrying
    update(i, steps[i], h);
    correctCentre(i, h, constrained);
  }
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
