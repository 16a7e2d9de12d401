#pragma once
// An inextensible elastic rod in the plane on the angle-basis curve (docs/DESIGN.md, Rod dynamics,
// after Bertails-Descoubes, "Super-Clothoids", Eurographics 2012, sections 3-4).
//
// Generalized coordinates q = (c_0 .. c_{m-1}, theta0, x0, y0); the model picks the basis:
//   SuperClothoid (G2): c = N+1 nodal curvatures   (geometry CurveModel::Clothoid)
//   SuperCircle   (G1): c = N element curvatures   (CurveModel::Arcs)
//   RigidChain    (G0): c = N-1 joint angles       (CurveModel::Polyline)
// The three share this class: they differ only in their basis and their stiffness matrix.
//
// Dynamics (docs/DESIGN.md, Rod dynamics; the paper's eqs. 14-20):
//   M q'' + mu K c' + tau theta0' + K (c - c_rest) = f
//   M = rhoS int J^T J ds,  f = int J^T (rhoS g - rhoS a_v + w) ds + sum_k J(s_k)^T P_k
// (air drag nu is handled implicitly by the stepper as (nu / rhoS) M).
//
// Quadrature: Gauss-Legendre with `points` nodes per cell (an element, split where the
// tangent turns by more than `maxTurnPerCell`); the inner integrals int_0^s (positions,
// Jacobian columns, the velocity-product term) are accumulated from cell to cell exactly and
// inside a cell with the spectral integration matrix of the same nodes. The default rule
// meets 1e-10 relative on M, f and J (tests/physics/rod_test.cpp, RodQuadrature, measures it).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "superclothoid/geometry/curve.h"
#include "superclothoid/physics/motion.h"

namespace sc::physics {
using namespace sc::geometry;

enum class RodModel { SuperClothoid, SuperCircle, RigidChain };

CurveModel toCurveModel(RodModel model);
RodModel toRodModel(CurveModel model);
// "super-clothoid", "super-circle", "rigid-chain".
std::string_view rodModelName(RodModel model);
// Accepts the rod names above and the curves-file names ("clothoid", "arcs", "polyline").
std::optional<RodModel> parseRodModel(std::string_view name);

struct Material {
  double bendingStiffness = 1e-3;  // EI, N m^2, > 0
  double massPerLength = 0.01;     // rhoS, kg/m, > 0
  double internalDamping = 0.0;    // mu, s (stiffness-proportional damping mu K c')
  double airDrag = 0.0;            // nu, kg/(m s) (viscous force -nu r' per unit length)
  double angleDamping = 0.0;       // tau, N m s (damps a free base angle: -tau theta0')

  // Empty when valid, else the first problem, naming the field ("EI must be > 0").
  std::string validate() const;
};

// How one base coordinate (x0, y0 or theta0) behaves.
enum class EndMode {
  Clamped,  // held at its initial value
  Free,     // a relaxed end: a degree of freedom like the curvatures
  Driven,   // follows `motion`
};

struct EndCoordinate {
  EndMode mode = EndMode::Clamped;
  Motion motion;  // used when mode == Driven
};

// The left end (s = 0) of a rod. Default: a cantilever (everything clamped).
struct LeftEnd {
  EndCoordinate x;
  EndCoordinate y;
  EndCoordinate angle;
};

// Default: 6 points per cell of at most 1 rad of turning; measured worst relative error on
// M and f 1.8e-12 (tests/physics/rod_test.cpp, ErrorTableForRuleChoice: 5 points / 0.5 rad
// gives 3e-13 but twice the cells on bent elements, 8 points / 2 rad 1e-12 but 8 per element).
struct QuadratureRule {
  int points = 6;               // Gauss-Legendre nodes per cell (1..16)
  double maxTurnPerCell = 1.0;  // rad; cells split an element where the tangent turns more
};

// A force applied at one abscissa (N, world axes).
struct PointLoad {
  double s = 0.0;        // m, clamped to [0, L]
  Vec2 force{0.0, 0.0};  // N
  double torque = 0.0;   // N m, counter-clockwise (a couple at s)
};

// Rod::motionEnergy: energies and the centroid at one state, without the Jacobians.
struct MotionEnergy {
  double kinetic = 0.0;       // J, 1/2 v^T M v
  double gravity = 0.0;       // J, -rhoS int g . r ds
  Vec2 centroid{0.0, 0.0};    // m, int r ds / L (the centre of mass)
  double otherKinetic = 0.0;  // J, 1/2 u^T M u for the optional second velocity u
};

// Everything the equations of motion need at one state (q, v).
struct RodDynamics {
  Eigen::MatrixXd mass;        // M, n x n, symmetric positive definite
  Eigen::VectorXd force;       // f: gravity, velocity-product, distributed and point loads
  double kineticEnergy = 0.0;  // J, 1/2 v^T M v
  double elasticEnergy = 0.0;  // J, 1/2 (c - c_rest)^T K (c - c_rest) (+ root spring)
  double gravityEnergy = 0.0;  // J, -rhoS int g . r ds
};

class Rod {
 public:
  // `shape` is in world metres; its CurveModel must match `model`. The initial state is the
  // drawn shape at rest, and the rest curvatures default to the drawn ones ("as-drawn").
  // Driven coordinates start at motion.value(0). Throws std::invalid_argument on bad input.
  Rod(std::string name, RodModel model, const AngleBasisCurve& shape, const Material& material,
      const LeftEnd& leftEnd = {}, const QuadratureRule& rule = {});

  const std::string& name() const { return name_; }
  RodModel model() const { return model_; }
  const Material& material() const { return material_; }
  const LeftEnd& leftEnd() const { return leftEnd_; }
  const QuadratureRule& quadratureRule() const { return rule_; }
  void setQuadratureRule(const QuadratureRule& rule);

  std::size_t elementCount() const { return lengths_.size(); }
  std::size_t coordinateCount() const { return m_; }  // m
  std::size_t size() const { return m_ + 3; }         // n = m + 3
  // Indices of the base coordinates in q.
  std::size_t angleIndex() const { return m_; }
  std::size_t xIndex() const { return m_ + 1; }
  std::size_t yIndex() const { return m_ + 2; }
  const std::vector<double>& lengths() const { return lengths_; }
  const std::vector<double>& nodeAbscissae() const { return nodes_; }
  double length() const { return nodes_.back(); }
  double mass() const { return material_.massPerLength * length(); }

  // State. q = (c, theta0, x0, y0), v = q'.
  const Eigen::VectorXd& coordinates() const { return q_; }
  const Eigen::VectorXd& velocities() const { return v_; }
  void setState(const Eigen::VectorXd& q, const Eigen::VectorXd& v);
  // The rest curvatures c_rest (m values).
  const Eigen::VectorXd& restCoordinates() const { return rest_; }
  void setRestCoordinates(const Eigen::VectorXd& rest);

  // Mode of base coordinate i in {angleIndex, xIndex, yIndex}; curvatures are always free.
  EndMode endMode(std::size_t i) const;
  bool isPrescribed(std::size_t i) const;
  // Prescribed value / velocity of q_i at time t (the clamped value or the motion).
  double prescribedValue(std::size_t i, double t) const;
  double prescribedVelocity(std::size_t i, double t) const;
  // Indices of the free coordinates (the unknowns of the stepper), ascending.
  const std::vector<int>& freeIndices() const { return free_; }

  // A rigid chain with a prescribed angle has a root spring EI / (l_1 / 2) on theta0 toward
  // the prescribed angle (docs/DESIGN.md, Rod dynamics): its coordinate then stays free.
  bool hasRootSpring() const;
  double rootStiffness() const;  // N m / rad, 0 without root spring

  // K over all n coordinates (curvature block and the root spring), N m.
  const Eigen::MatrixXd& stiffness() const { return stiffness_; }
  // The elastic generalized force -K (q - q_rest) at time t (root spring rest: the
  // prescribed angle at t).
  Eigen::VectorXd elasticForce(double t) const;
  double elasticEnergy(double t) const;

  // The current shape as an angle-basis curve (world metres), exact positions.
  const AngleBasisCurve& curve() const;
  Vec2 position(double s) const { return curve().position(s); }
  double angle(double s) const { return curve().angle(s); }
  // dr(s)/dq (2 x n) and dtheta(s)/dq (1 x n) at any s.
  AngleBasisCurve::Jacobian positionJacobian(double s) const { return curve().positionJacobian(s); }
  Eigen::RowVectorXd angleJacobian(double s) const { return curve().angleJacobian(s); }
  // K samples uniform in arc length.
  std::vector<Vec2> sample(std::size_t count) const { return curve().sample(count); }
  Vec2 centerOfMass() const;

  // M, f and the energies at the current state, with gravity g (m/s^2), a distributed load
  // w (N/m, e.g. a gust) and point loads. `t` sets the root spring's rest angle.
  void evaluate(const Vec2& gravity, const Vec2& distributedLoad,
                const std::vector<PointLoad>& pointLoads, double t, RodDynamics& out) const;
  RodDynamics evaluate(const Vec2& gravity, double t = 0.0) const;

  // The energy-only pass at the current state (no Jacobians, no M: the energy guard's,
  // docs/DESIGN.md, Time stepping): 1/2 rhoS int |r'|^2 ds with r'(s) = r0' + int_0^s
  // thetadot n, -rhoS int g . r ds and the centroid int r ds / L, on the cells and Gauss rule
  // of evaluate (they agree with its 1/2 v^T M v and gravity energy to the quadrature's
  // error, 1e-10 relative). `otherVelocity` (n), if given: also 1/2 u^T M u for that velocity
  // u at the same positions, in the same pass.
  MotionEnergy motionEnergy(const Vec2& gravity,
                            const Eigen::VectorXd* otherVelocity = nullptr) const;
  double gravityEnergy(const Vec2& gravity) const;  // J, by motionEnergy
  double kineticEnergy() const;                     // J, by motionEnergy

 private:
  void rebuildStiffness();
  void invalidate() { curveValid_ = false; }

  std::string name_;
  RodModel model_;
  Material material_;
  LeftEnd leftEnd_;
  QuadratureRule rule_;
  std::vector<double> lengths_;
  std::vector<double> nodes_;
  std::size_t m_ = 0;
  Eigen::VectorXd q_, v_, rest_;
  Eigen::VectorXd initialBase_;  // theta0, x0, y0 at construction (clamped values)
  Eigen::MatrixXd stiffness_;
  std::vector<int> free_;  // freeIndices(): fixed by the end modes at construction
  mutable AngleBasisCurve curve_;
  mutable bool curveValid_ = false;
};

// K / EI for a model and element lengths: the T of docs/DESIGN.md, Inverse statics (m x m,
// curvature block only; the rigid chain's root spring is not included).
Eigen::MatrixXd stiffnessT(RodModel model, const std::vector<double>& lengths);

}  // namespace sc::physics
