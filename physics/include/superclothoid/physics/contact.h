#pragma once
// Frictional contact and the constraint/contact hook (docs/DESIGN.md, Constraints and contact).
//
// Per step, after the stepper has assembled A v = b for every rod (world.h), the hook
//   1. enforces the bilateral constraints (constraints.h) with the KKT system
//      [A H^T; H 0]: v0 = A^-1 b + Y S^-1 (e - H A^-1 b), Y = A^-1 H^T, S = H Y;
//   2. detects contacts between the rods and the obstacles (ground, half-planes, segments,
//      circles, filled polygons) and, when asked, between rods: candidate material points at a
//      spacing tied to each element's length and curvature (the curve between two samples
//      deviates from their chord by at most `sagTolerance`) plus the point of each element
//      nearest to the obstacle; a candidate is a contact when its gap, now or after the
//      unconstrained step, is below `margin`;
//   3. builds each contact's frame (normal n, tangent t), the rows H_c = [n^T; t^T] J(s) over
//      the free coordinates, the Delassus operator W = H_c P H_c^T with P the inverse of A
//      restricted to the constraint manifold, and u = W r + u_free;
//   4. solves exact 2D Coulomb friction: 0 <= r_n _|_ u_n + g/h >= 0, |r_t| <= mu r_n,
//      r_t = -mu r_n sign(u_t) when sliding, as the zero of the Alart-Curnier function
//      (Alart & Curnier 1991; Bertails-Descoubes et al., "A nonsmooth Newton solver for
//      capturing exact Coulomb friction in fiber assemblies", ACM TOG 2011, eq. 7-9) with a
//      generalized Newton method and an Armijo line search on 1/2 |Phi|^2; when Newton stalls
//      a projected Gauss-Seidel with exact 2D local solves takes over (reported);
//   5. sets v+ = v0 + P H_c^T r and projects the predicted positions q + h v+ back onto the
//      position constraints (chord Newton with the same S).
// Who touches whom (docs/DESIGN.md, 6): rods collide with rods of their collision group only;
// two rods that overlap as drawn (at the first step) never touch each other; the parts of a
// rod that start inside an obstacle ignore it. A broad phase (broad_phase.h) over the rods'
// boxes picks the candidate pairs; contacts split into islands (rods linked by contacts or
// constraints) solved apart; impulses are warm-started from the previous step. Newton's
// impact law (restitution e) applies to contacts that close within the step; e = 0 is
// inelastic.

#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "superclothoid/geometry/obstacle.h"
#include "superclothoid/physics/constraints.h"
#include "superclothoid/physics/world.h"

namespace sc::physics {
using namespace sc::geometry;

struct ContactSolverOptions {
  int maxNewtonIterations = 30;
  double tolerance = 1e-12;  // m/s: converged when max_i |Phi_i| / rho_i <= tolerance
  int maxGaussSeidelSweeps = 5000;
  double gaussSeidelTolerance = 1e-10;  // m/s, the fallback's acceptance
  // Bound on the fallback's work: sweeps x (2 contacts)^2 <= this (multiply-adds), so that a
  // large island costs at most ~0.1 s per solve; at least 20 sweeps always run.
  double maxGaussSeidelWork = 2e8;
  // The matrix-free Gauss-Seidel of large islands (docs/DESIGN.md, 6, step 4'): the
  // over-relaxation omega of each local solve (r <- r + omega (r_local - r), then projected
  // onto the friction cone; 1 = plain Gauss-Seidel, halved towards 1 when the residual grows)
  // and the active-set Newton step tried between sweeps (off: sweeps only).
  double overRelaxation = 1.7;
  bool activeSetNewton = true;
  // An island of several rods without bilateral constraints and with more contacts than this
  // is solved by the matrix-free Gauss-Seidel, not the dense Newton (docs/DESIGN.md, 6).
  int matrixFreeAbove = 24;
};

enum class ContactSolver { None, Newton, GaussSeidel };

// The 2D frictional contact problem u = W r + uFree (pairs (n, t) per contact).
struct ContactSolution {
  Eigen::VectorXd impulses;  // r = (r_n0, r_t0, r_n1, ...), N s
  ContactSolver solver = ContactSolver::None;
  bool converged = false;
  bool fellBack = false;  // Newton stalled and Gauss-Seidel ran
  int newtonIterations = 0;
  int gaussSeidelSweeps = 0;
  double residual = 0.0;  // m/s: max_i |Phi_i(r)| / rho_i (Alart-Curnier)
};

// Solve with Alart-Curnier Newton, then projected Gauss-Seidel if Newton stalls. `friction`
// has one mu per contact. W must be symmetric positive semi-definite.
// `initial` (optional, same size as uFree): the warm start, projected onto the cones; the
// solve starts from zero when it is worse than zero.
ContactSolution solveFrictionalContact(const Eigen::MatrixXd& W, const Eigen::VectorXd& uFree,
                                       const Eigen::VectorXd& friction,
                                       const ContactSolverOptions& options = {},
                                       const Eigen::VectorXd* initial = nullptr);
// The Alart-Curnier residual max_i |Phi_i(r)| / rho_i of any r (rho_i = 1 / W_ii).
double alartCurnierResidual(const Eigen::MatrixXd& W, const Eigen::VectorXd& uFree,
                            const Eigen::VectorXd& friction, const Eigen::VectorXd& r);

struct ContactOptions {
  double radius = 0.0;         // m: rod half-thickness (contact when gap < radius)
  double margin = 1e-3;        // m: a candidate closer than this (now or predicted) is a contact
  double sagTolerance = 1e-4;  // m: max chord deviation between two candidate points
  int minSamplesPerElement = 4;
  double penetrationCorrection = 0.5;  // fraction of a penetration removed per step
  double compliance = 1e-9;            // x max diag(W), added to W's diagonal (uniqueness)
  double constraintCorrection = 1.0;   // beta of H v+ = -beta C/h
  int projectionIterations = 4;        // position projection after the velocity solve
  double projectionTolerance = 1e-13;  // m (relative to the rod length)
  bool selfContact = false;            // contact between distant parts of one rod
  bool rodContact = false;             // contact between different rods
  double rodFriction = 0.0;            // mu between rods
  // Newton's impact law: a contact whose gap closes within the step leaves with normal
  // velocity >= -e x its approach velocity (docs/DESIGN.md, 6). 0: inelastic.
  double restitution = 0.0;
  // The drawing decides (docs/DESIGN.md, 6): rods that overlap at the first step never touch
  // each other, and the parts of a rod inside an obstacle at the first step ignore it.
  bool drawnExclusions = true;
  // An unconverged solve is accepted and counted (ContactStatsSink::unconverged); one with
  // non-finite impulses, or (when this is > 0) a residual above it (m/s), fails the step (the
  // driver retries with a smaller step). 0: no residual bound (a penetration correction of
  // g/h that a clamp prevents grows as h shrinks, so an absolute bound can fail every retry).
  double maxAcceptedResidual = 0.0;
  bool warmStart = true;  // start each solve from the impulses of the previous step
  ContactSolverOptions solver;

  // Empty when valid, else the first problem, naming the field.
  std::string validate() const;
};

// What one hook invocation did (one attempted step: the adaptive driver may retry).
struct ContactStepStats {
  double time = 0.0;  // s, start of the step
  double step = 0.0;  // s
  int contacts = 0;
  int constraintRows = 0;
  ContactSolver solver = ContactSolver::None;
  int islands = 0;        // independent contact problems solved
  int warmStarted = 0;    // contacts that started from the previous step's impulse
  int iterations = 0;     // Newton iterations + Gauss-Seidel sweeps
  double residual = 0.0;  // m/s, Alart-Curnier
  bool fellBack = false;
  bool converged = true;
  double constraintError = 0.0;  // max |C| after the position projection (m, rad, 1/m)
};

// Collects per-step statistics (summaries always, the history when keepHistory).
struct ContactStatsSink {
  bool keepHistory = false;
  std::vector<ContactStepStats> history;
  ContactStepStats last;
  long long solves = 0;         // hook invocations
  long long contactSolves = 0;  // invocations with at least one contact
  long long fallbacks = 0;
  long long unconverged = 0;
  long long newtonIterations = 0;
  long long gaussSeidelSweeps = 0;
  long long rejected = 0;  // hook invocations that failed the step (residual, non-finite)
  int maxContacts = 0;
  double maxResidual = 0.0;
  double maxConstraintError = 0.0;

  void record(const ContactStepStats& s);
};

// The step hook of constraints and contact. Install with World::addHook.
class ConstraintContactHook : public StepHook {
 public:
  explicit ConstraintContactHook(ContactOptions options = {}) : options_(options) {}

  void addConstraint(const BilateralConstraint& c) { constraints_.push_back(c); }
  void addObstacle(const Obstacle& o) { obstacles_.push_back(o); }
  const std::vector<BilateralConstraint>& constraints() const { return constraints_; }
  const std::vector<Obstacle>& obstacles() const { return obstacles_; }
  ContactOptions& options() { return options_; }
  const ContactOptions& options() const { return options_; }
  // Statistics go to the hook's own sink and, if set, to an external one.
  const ContactStatsSink& stats() const { return stats_; }
  ContactStatsSink& stats() { return stats_; }
  void setExternalSink(ContactStatsSink* sink) { external_ = sink; }
  // Collision group per rod (rods collide with rods of the same group); empty: one group.
  void setCollisionGroups(std::vector<int> groups) { groups_ = std::move(groups); }
  const std::vector<int>& collisionGroups() const { return groups_; }
  // Whether rods a and b may touch (groups, and the drawn overlaps once the first step ran).
  bool mayTouch(std::size_t a, std::size_t b) const;
  // The rod pairs that overlapped as drawn and never touch (set at the first step).
  const std::vector<std::pair<std::size_t, std::size_t>>& drawnOverlaps() const {
    return drawnOverlaps_;
  }

  // Throws std::invalid_argument for bad constraints or obstacles.
  void validate(const World& world) const;

  bool adjustVelocities(const World& world, std::vector<RodStep>& steps, double t, double h,
                        std::string* why) override;

 private:
  ContactOptions options_;
  std::vector<BilateralConstraint> constraints_;
  std::vector<Obstacle> obstacles_;
  ContactStatsSink stats_;
  ContactStatsSink* external_ = nullptr;
  std::vector<int> groups_;
  // Drawn exclusions, found at the first step (docs/DESIGN.md, 6).
  bool exclusionsReady_ = false;
  std::vector<std::pair<std::size_t, std::size_t>> drawnOverlaps_;  // sorted
  // Per rod and obstacle (rod * obstacles + o): abscissa intervals inside it as drawn.
  std::vector<std::vector<std::pair<double, double>>> inside_;
  void prepareExclusions(const World& world);
  // Warm start: the impulses of the last accepted step, per contact key.
  struct Remembered {
    std::size_t rod = 0;
    long long other = 0;  // obstacle o: -1 - o; rod b: b
    double s = 0.0, rn = 0.0, rt = 0.0;
  };
  std::vector<Remembered> remembered_;
};

// dr/dq at ascending abscissae `s` (AngleBasisCurve::positionJacobian at each, to rounding)
// in one pass along the curve: column j = R ((r(s) - r0) G_j(s) - int_0^s (r(s') - r0) F_j),
// the integrals carried from one abscissa to the next (docs/DESIGN.md, 6). Throws
// std::invalid_argument when `s` is not ascending.
std::vector<AngleBasisCurve::Jacobian> positionJacobians(const AngleBasisCurve& curve,
                                                         const std::vector<double>& s);

// Max |C| over a set of constraints at the world's current state (m, rad, 1/m).
double constraintViolation(const World& world, const std::vector<BilateralConstraint>& cs);

}  // namespace sc::physics
