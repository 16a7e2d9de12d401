#pragma once
// Several rods stepped together with the semi-implicit Euler scheme of the super-clothoid
// paper, section 3.4, or with the implicit midpoint rule (integrator.cpp; StepOptions::
// integrator; docs/DESIGN.md, Time stepping). The semi-implicit step:
//
//   (M + h (mu K + nu/rhoS M + tau) + h^2 K) v+ = M v + h (f_explicit - K (q - q_rest))
//   q+ = q + h v+
//
// Prescribed coordinates are eliminated: their known velocity at t+h moves to the right-hand
// side, so a driven base feeds inertia into the rod. A step is split in three phases so that
// constraint and contact solvers can plug in between:
//   1. assemble: for each rod the reduced system A v_F = b over its free coordinates;
//   2. hooks (StepHook): may replace the velocities (KKT constraints, frictional contact);
//      each RodStep carries A, b, its Cholesky factor and the unconstrained velocity A^-1 b;
//   3. update: q+ = q + h v+, prescribed coordinates set to their exact values at t+h.
// The adaptive driver retries with h/2 on a large velocity change, a solver failure or a
// NaN, grows h back after successful steps and lands exactly on requested times.

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "superclothoid/physics/rod.h"

namespace sc::physics {
using namespace sc::geometry;

// A force at one abscissa of one rod, active for from <= t < to.
struct PointForce {
  std::size_t rod = 0;
  double s = 0.0;        // m
  Vec2 force{0.0, 0.0};  // N, world axes
  double torque = 0.0;   // N m, counter-clockwise couple at s
  double from = 0.0;     // s
  double to = 1e300;     // s
};

// A force per unit length along a whole rod (a gust), active for from <= t < to.
struct DistributedForce {
  std::size_t rod = 0;
  Vec2 forcePerLength{0.0, 0.0};  // N/m
  double from = 0.0;
  double to = 1e300;
};

// The time integrator (docs/DESIGN.md, Time stepping).
enum class Integrator {
  SemiImplicit,  // the paper's semi-implicit Euler (section 3.4): first order, damps
  Midpoint,      // implicit midpoint rule (integrator.cpp): second order, no numerical damping
};
// "semi-implicit", "implicit-midpoint".
std::string_view integratorName(Integrator integrator);
// Accepts the names above and "midpoint".
std::optional<Integrator> parseIntegrator(std::string_view name);

struct StepOptions {
  double maxStep = 0.01;  // s: the nominal step h (the scene's dt)
  bool adaptive = true;   // halve / grow h; otherwise every step uses maxStep
  Integrator integrator = Integrator::SemiImplicit;
  // Implicit midpoint, adaptive: the accepted local error of a step (the mass-weighted RMS
  // distance between the rod's points after the step and after its error estimate, a cubic
  // Hermite extrapolation of the last two states), as a fraction of the rod's length
  // (docs/DESIGN.md, Time stepping).
  double tolerance = 1e-5;
  // Implicit midpoint: Newton stops when the positions of the step change by less than
  // newtonTolerance x L; after maxNewtonIterations it fails (the adaptive driver retries).
  double newtonTolerance = 1e-7;
  int maxNewtonIterations = 30;
  // Implicit midpoint: the energy guard (docs/DESIGN.md, Time stepping). The world's
  // mechanical energy may exceed its budget (the energy at the start of the run, plus the
  // work of the loads, minus what damping and air drag dissipate) by at most energyTolerance
  // x its energy scale (kinetic + elastic + gravity energy above the lowest a rod can reach
  // hanging from its root); a step that would go beyond is redone with the semi-implicit
  // scheme (counted in WorldStats). <= 0: no guard. Off while a coordinate is driven (the
  // drive's work is not accounted).
  double energyTolerance = 5e-3;
  double minStep = 1e-8;  // s: below this a failing step is an error
  // Accept a step when ||v+ - v||_M <= maxRelativeChange ||v||_M + sqrt(m) (floor + |g| h).
  double maxRelativeChange = 0.5;
  double velocityFloor = 0.05;  // m/s
  int growAfter = 4;            // successful steps before h doubles (up to maxStep)
  // Bounds on the work of advanceTo (docs/DESIGN.md, Errors and failures): every attempted
  // step, accepted or rejected, counts towards maxAttempts (0: no bound), and the run stops at
  // the wall-clock deadline. Past either, advanceTo throws RunStopped with the state of the
  // last accepted step kept.
  long long maxAttempts = 0;
  std::optional<std::chrono::steady_clock::time_point> deadline;
  // Worker threads for the rods' per-step work (docs/DESIGN.md, Time stepping, "Threads"):
  // 1 steps on the calling thread, 0 takes std::thread::hardware_concurrency. The results are
  // bit-identical for every value; a WebAssembly build without pthreads always uses 1.
  int threads = 1;
};

// A run stopped by a bound of StepOptions (the time limit, the step budget): the state is
// that of the last accepted step; the run is incomplete, not wrong.
class RunStopped : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One rod's linear system for the current step, over its free coordinates.
struct RodStep {
  std::vector<int> free;                   // indices into q of the unknowns
  Eigen::MatrixXd A;                       // nf x nf, symmetric positive definite
  Eigen::VectorXd b;                       // nf
  Eigen::LLT<Eigen::MatrixXd> factor;      // of A
  Eigen::VectorXd freeVelocity;            // A^-1 b: the unconstrained v+ over the free coordinates
  Eigen::VectorXd velocity;                // nf: v+ used by the update (hooks may overwrite it)
  Eigen::VectorXd prescribedNext;          // n: values of prescribed q at t+h (others unused)
  Eigen::VectorXd prescribedVelocityNext;  // n: their velocities at t+h
  RodDynamics dynamics;                    // M, f, energies at the start of the step
  // Implicit midpoint: `velocity` is the mean velocity w = (q+ - q) / h of the step (what the
  // hooks constrain, as for the semi-implicit v+) and the end velocity is v+ = 2 w - v; A is
  // Newton's matrix for w, b = A w.
  bool midpoint = false;
  // Implicit midpoint: the end velocity over the free coordinates when a hook sets it (the
  // constraint solver projects it onto the constraints); empty: v+ = 2 w - v.
  Eigen::VectorXd endVelocity;
  // Set by a hook that found a contact on this rod: the implicit midpoint step is then redone
  // with the semi-implicit scheme (contacts are inelastic; docs/DESIGN.md, Time stepping).
  bool touching = false;
};

class World;
namespace detail {
class WorkerPool;
}

// Runs between assembly and update. Return false (and set `why`) if it failed; the adaptive
// driver then retries with a smaller step.
class StepHook {
 public:
  virtual ~StepHook() = default;
  virtual bool adjustVelocities(const World& world, std::vector<RodStep>& steps, double t, double h,
                                std::string* why) = 0;
};

struct WorldStats {
  long long steps = 0;      // accepted steps
  long long retries = 0;    // rejected attempts (each followed by a retry with h/2)
  long long attempts = 0;   // every attempted step (steps + retries, counted by advanceTo)
  double minStep = 0.0;     // s, smallest accepted step
  double maxStep = 0.0;     // s, largest accepted step
  double cpuSeconds = 0.0;  // CPU time spent stepping
  // Implicit midpoint: Newton iterations over all accepted and rejected attempts, and steps
  // redone with the semi-implicit scheme because a rod was in contact.
  long long newtonIterations = 0;
  long long semiImplicitFallbacks = 0;
  // Of those, the steps redone because the midpoint step broke the energy budget.
  long long energyFallbacks = 0;
  // Of those, the steps whose semi-implicit redo broke the budget too and whose end
  // velocities the guard scaled down onto it (integrator.cpp, the energy guard).
  long long energyProjections = 0;
};

class World {
 public:
  explicit World(Vec2 gravity = Vec2(0.0, -9.81)) : gravity_(gravity) {}

  std::size_t addRod(Rod rod);
  std::vector<Rod>& rods() { return rods_; }
  const std::vector<Rod>& rods() const { return rods_; }
  Rod& rod(std::size_t i) { return rods_.at(i); }
  const Rod& rod(std::size_t i) const { return rods_.at(i); }

  const Vec2& gravity() const { return gravity_; }
  void setGravity(const Vec2& g) { gravity_ = g; }
  double time() const { return time_; }
  void setTime(double t) { time_ = t; }

  void addPointForce(const PointForce& force) { pointForces_.push_back(force); }
  void addDistributedForce(const DistributedForce& force) { distributed_.push_back(force); }
  const std::vector<PointForce>& pointForces() const { return pointForces_; }
  const std::vector<DistributedForce>& distributedForces() const { return distributed_; }
  void addHook(std::shared_ptr<StepHook> hook) { hooks_.push_back(std::move(hook)); }

  StepOptions& options() { return options_; }
  const StepOptions& options() const { return options_; }
  const WorldStats& stats() const { return stats_; }

  // Phase 1: the reduced system of rod i for a step of h from the current time.
  RodStep assemble(std::size_t i, double h) const;
  // Phase 3: q+ = q + h v+ for rod i.
  void update(std::size_t i, const RodStep& step, double h);

  // One step of exactly h. Returns false with a reason (state unchanged) on solver failure,
  // a NaN, or a failing hook; does not apply the adaptive velocity-change test.
  bool tryStep(double h, std::string* why);
  // Advance to time tEnd with the adaptive driver (or fixed steps of maxStep, the last one
  // shortened to land on tEnd). Throws NumericalFailure (input_error.h) naming the time and the rod when
  // the run cannot continue.
  void advanceTo(double tEnd);

  // Per-rod energies at the current state (J).
  RodDynamics evaluate(std::size_t i) const;

 private:
  struct RodOutcome;
  bool step(double h, bool check, std::string* why);
  bool attempt(double h, bool checkChange, std::string* why);
  bool attemptMidpoint(double h, bool checkError, std::string* why, bool* touching);
  // Implicit midpoint for rod i (integrator.cpp): the unconstrained step as a RodStep.
  // `impulse` (n, N s): a generalized impulse held fixed in the midpoint equation (the
  // constraint impulse of the previous pass, attemptMidpoint).
  // Runs on rod i's task: writes only rod i's state (restored), `step`, `outcome` and
  // pendingStale_[i].
  bool midpointStep(std::size_t i, double h, const Eigen::VectorXd& impulse, RodStep& step,
                    RodOutcome& outcome);
  void evaluateAt(const Rod& rod, std::size_t i, double t, RodDynamics& out) const;

  // Runs body(i) for every rod i, on StepOptions::threads threads (worker_pool.h): body must
  // write only what belongs to rod i (results independent of the thread count).
  void forEachRod(const std::function<void(std::size_t)>& body);
  // The loads of each rod (indices into pointForces_ / distributed_), rebuilt by indexLoads
  // when a load or a rod was added: evaluateAt reads only those of its rod.
  struct RodLoads {
    std::vector<std::size_t> point, distributed;
  };
  std::vector<RodLoads> loadsOf_;
  std::size_t indexedPoint_ = 0, indexedDistributed_ = 0;
  void indexLoads();
  bool loadsIndexed() const {
    return loadsOf_.size() == rods_.size() && indexedPoint_ == pointForces_.size() &&
           indexedDistributed_ == distributed_.size();
  }
  // What one rod's part of a step reports (written by that rod's task only).
  struct RodOutcome {
    bool ok = true;
    std::string why;
    long long newtonIterations = 0;
    double errorRatio = 0.0;
  };
  std::vector<RodOutcome> outcomes_;
  // Adds the rods' Newton iterations to the stats; false (and the first failure's reason)
  // when a rod failed.
  bool collectOutcomes(std::string* why);
  // Reused from step to step (no allocation per step): the rods' systems and start states.
  std::vector<RodStep> steps_;
  std::vector<Eigen::VectorXd> impulses_;
  // The worker threads, made on first use; a copy of the World starts without them.
  struct Workers {
    Workers() = default;
    Workers(const Workers&) {}
    Workers& operator=(const Workers&) {
      pool.reset();
      return *this;
    }
    Workers(Workers&&) noexcept = default;
    Workers& operator=(Workers&&) noexcept = default;
    std::shared_ptr<detail::WorkerPool> pool;
  };
  Workers workers_;

  // Per rod, the state at the start of the previous accepted step (the error estimate's
  // history; empty before the first step).
  struct History {
    bool valid = false;
    double t = 0.0;
    Eigen::VectorXd q, v;
  };
  std::vector<History> history_, start_;  // start_: the states at the start of this step
  // Implicit midpoint, per rod: the mass matrix and forces of the last evaluations of the
  // previous accepted steps and their times (the predictor's stale linear step,
  // integrator.cpp); `pending` is the attempt in progress, committed when it is accepted.
  struct Stale {
    int count = 0;  // 0, 1 or 2 valid entries of force/time
    Eigen::MatrixXd mass;
    Eigen::VectorXd force[2];  // [0] the older
    double time[2] = {0.0, 0.0};
  };
  struct PendingStale {
    bool valid = false;
    Eigen::MatrixXd mass;
    Eigen::VectorXd force;
    double time = 0.0;
  };
  std::vector<Stale> stale_;
  std::vector<PendingStale> pendingStale_;
  void commitStale(bool accepted, bool fallback);
  // Implicit midpoint on a rod free to translate: its centre of mass, carried exactly
  // (m r'' = the external force, integrated by the same midpoint rule), to which the step's
  // translation is corrected (integrator.cpp, correctCentre).
  struct Centre {
    bool valid = false;
    Vec2 position{0.0, 0.0}, velocity{0.0, 0.0};
  };
  std::vector<Centre> centres_;
  void correctCentre(std::size_t i, double h, bool constrained);
  // The energy guard of the implicit midpoint (integrator.cpp; StepOptions::energyTolerance).
  // `budget` (J) is carried from step to step with the state it was measured at.
  struct EnergyGuard {
    bool valid = false;  // budget, energy and the state below belong together
    double budget = 0.0, energy = 0.0, time = 0.0;
    std::vector<Eigen::VectorXd> q, v;
    std::vector<Vec2> centroid;  // per rod, at q (Rod::motionEnergy)
  };
  // One rod's part of the guard at the end of a step (checkEnergyGuard).
  struct RodGuardTerms {
    double energy = 0.0, scale = 0.0, kinetic = 0.0, dissipated = 0.0, work = 0.0;
    Vec2 centroid{0.0, 0.0};
  };
  std::vector<RodGuardTerms> guardTerms_;
  std::vector<char> sameState_;  // per rod: the state is the guard's (beginEnergyGuard)
  // Per rod: the end state the guard measured, swapped into energy_.q / v when it accepts.
  std::vector<Eigen::VectorXd> guardQ_, guardV_;
  // What a step needs from its start (the loads' points, the energy) and its verdict.
  struct EnergyStart {
    bool active = false;
    double energy = 0.0;
    std::vector<Vec2> points;    // the point forces' points at the start (pointForces_ order)
    std::vector<double> angles;  // the point torques' angles at the start
    std::vector<Vec2> centres;   // the rods' centroids at the start (rods_ order)
  };
  EnergyStart energyStart_;
  EnergyGuard energy_;
  void beginEnergyGuard(double h, EnergyStart& start);
  // After a step of h (the state is the end state, time_ not yet advanced): true when the
  // midpoint step kept its energy budget (or `fallback`: the budget is carried through a
  // semi-implicit step, which is accepted whatever its energy).
  // Rod i's part of checkEnergyGuard at the end state (on rod i's task: the midpoint
  // attempt's update computes it with the update).
  void computeGuardTerms(std::size_t i, const EnergyStart& start, double h);
  // `termsReady`: guardTerms_ were computed with the update (attemptMidpoint).
  bool checkEnergyGuard(const EnergyStart& start, double h, bool fallback, bool termsReady);

  Vec2 gravity_;
  double time_ = 0.0;
  std::vector<Rod> rods_;
  std::vector<PointForce> pointForces_;
  std::vector<DistributedForce> distributed_;
  std::vector<std::shared_ptr<StepHook>> hooks_;
  StepOptions options_;
  WorldStats stats_;
  double currentStep_ = 0.0;
  int successStreak_ = 0;
  double errorRatio_ = 0.0;       // last midpoint attempt: local error / tolerance
  bool lastWasFallback_ = false;  // last attempt was redone semi-implicitly (contact)
};

}  // namespace sc::physics
