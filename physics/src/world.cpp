// Semi-implicit Euler for several rods with an adaptive step (docs/DESIGN.md, Time stepping;
// the scheme of Bertails-Descoubes 2012, section 3.4: stiffness, internal damping and air drag
// implicit, the rest explicit).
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

RodDynamics World::evaluate(std::size_t i) const {
  RodDynamics dyn;
  const Rod& r = rods_.at(i);
  std::vector<PointLoad> loads;
  Vec2 dist(0, 0);
  for (const PointForce& pf : pointForces_)
    if (pf.rod == i && time_ >= pf.from && time_ < pf.to)
      loads.push_back({pf.s, pf.force, pf.torque});
  for (const DistributedForce& df : distributed_)
    if (df.rod == i && time_ >= df.from && time_ < df.to) dist += df.forcePerLength;
  r.evaluate(gravity_, dist, loads, time_, dyn);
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

bool World::tryStep(double h, std::string* why) {
  if (!(h > 0.0)) throw std::invalid_argument("step size must be > 0");
  const bool ok = attempt(h, false, why);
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
    double h = options_.adaptive ? currentStep_ : options_.maxStep;
    bool landing = false;
    if (time_ + h >= tEnd - 1e-3 * h) {  // the last step lands exactly on tEnd
      h = tEnd - time_;
      landing = true;
    }
    const bool canRetry = options_.adaptive && h > options_.minStep;
    std::string why;
    const bool ok = attempt(h, canRetry, &why);
    if (ok) {
      time_ = landing ? tEnd : time_ + h;
      ++stats_.steps;
      stats_.minStep = stats_.steps == 1 ? h : std::min(stats_.minStep, h);
      stats_.maxStep = std::max(stats_.maxStep, h);
      if (options_.adaptive && ++successStreak_ >= options_.growAfter &&
          currentStep_ < options_.maxStep) {
        currentStep_ = std::min(2.0 * currentStep_, options_.maxStep);
        successStreak_ = 0;
      }
      continue;
    }
    if (!canRetry) {
      stats_.cpuSeconds += double(std::clock() - start) / CLOCKS_PER_SEC;
      std::ostringstream os;
      os << "simulation cannot continue at t = " << time_ << " s (step " << h << " s): " << why;
      throw NumericalFailure(os.str());
    }
    ++stats_.retries;
    successStreak_ = 0;
    currentStep_ = std::max(0.5 * h, 0.5 * options_.minStep);
  }
  stats_.cpuSeconds += double(std::clock() - start) / CLOCKS_PER_SEC;
}

}  // namespace sc::physics
