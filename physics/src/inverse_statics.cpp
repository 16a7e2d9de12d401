// Inverse statics and the stability threshold (docs/DESIGN.md, Inverse statics; paper eqs. 22-23).
#include "superclothoid/physics/inverse_statics.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "superclothoid/geometry/input_error.h"
#include "superclothoid/physics/statics.h"

namespace sc::physics {
using namespace sc::geometry;
namespace {

// The free coordinates that enter the static problem: all curvatures, plus theta0 when it
// is held by a root spring (rigid chain). Throws for a free base.
std::vector<Eigen::Index> staticUnknowns(const Rod& rod) {
  if (!rod.isPrescribed(rod.xIndex()) || !rod.isPrescribed(rod.yIndex()))
    throw std::invalid_argument("rod '" + rod.name() +
                                "': inverse statics needs a clamped (or driven) base position");
  std::vector<Eigen::Index> unknowns;
  for (std::size_t j = 0; j < rod.coordinateCount(); ++j)
    unknowns.push_back(static_cast<Eigen::Index>(j));
  if (rod.hasRootSpring()) {
    unknowns.push_back(static_cast<Eigen::Index>(rod.angleIndex()));
  } else if (!rod.isPrescribed(rod.angleIndex())) {
    throw std::invalid_argument("rod '" + rod.name() +
                                "': inverse statics needs a clamped (or driven) base angle");
  }
  return unknowns;
}

Eigen::MatrixXd restrict(const Eigen::MatrixXd& a, const std::vector<Eigen::Index>& idx) {
  const auto n = static_cast<Eigen::Index>(idx.size());
  Eigen::MatrixXd out(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) out(i, j) = a(idx[i], idx[j]);
  return out;
}

// Thomas algorithm for the symmetric tridiagonal super-clothoid stiffness (diagonal d,
// off-diagonal e): solves K x = rhs in O(N).
Eigen::VectorXd solveTridiagonal(const Eigen::MatrixXd& K, const Eigen::VectorXd& rhs) {
  const Eigen::Index n = rhs.size();
  Eigen::VectorXd c(n), d(n), x(n);
  double diag = K(0, 0);
  c[0] = n > 1 ? K(0, 1) / diag : 0.0;
  d[0] = rhs[0] / diag;
  for (Eigen::Index i = 1; i < n; ++i) {
    diag = K(i, i) - K(i, i - 1) * c[i - 1];
    c[i] = i + 1 < n ? K(i, i + 1) / diag : 0.0;
    d[i] = (rhs[i] - K(i, i - 1) * d[i - 1]) / diag;
  }
  x[n - 1] = d[n - 1];
  for (Eigen::Index i = n - 2; i >= 0; --i) x[i] = d[i] - c[i] * x[i + 1];
  return x;
}

// The same rod with another bending stiffness and/or clamp-angle motion.
Rod rebuilt(const Rod& rod, const Material& material, const LeftEnd& leftEnd) {
  Rod out(rod.name(), rod.model(), rod.curve(), material, leftEnd, rod.quadratureRule());
  out.setState(rod.coordinates(), Eigen::VectorXd::Zero(static_cast<Eigen::Index>(rod.size())));
  out.setRestCoordinates(rod.restCoordinates());
  return out;
}

Motion shifted(const Motion& motion, double shift) {
  Motion out = motion;
  out.offset += shift;
  for (auto& key : out.keyframes) key.second += shift;
  return out;
}

// Gravity and constant loads at the current state at rest, from the simulator's own quadrature.
Eigen::VectorXd externalForceAtRest(const Rod& rod, const Vec2& gravity,
                                    const std::vector<PointLoad>& loads) {
  RodDynamics dynamics;
  rod.evaluate(gravity, Vec2(0.0, 0.0), loads, 0.0, dynamics);
  return dynamics.force;
}

}  // namespace

std::string InverseStaticsOptions::validate() const {
  if (!(safety > 1.0) || !std::isfinite(safety))
    return "safety must be a finite number > 1, got " + std::to_string(safety);
  return {};
}

StabilityReport analyzeStability(const Rod& rod, const Vec2& gravity) {
  return analyzeStability(rod, gravity, {}, {});
}

StabilityReport analyzeStability(const Rod& rod, const Vec2& gravity,
                                 const std::vector<PointLoad>& loads,
                                 const std::vector<double>& loadArmWork) {
  const std::vector<Eigen::Index> unknowns = staticUnknowns(rod);
  const double EI = rod.material().bendingStiffness;
  const double rhoS = rod.material().massPerLength;
  // T = K / EI over the unknowns (the rigid chain's root spring included), S over the same;
  // held loads enter S divided by rhoS, so that the threshold stays one on EI / rhoS.
  const Eigen::MatrixXd T = restrict(rod.stiffness(), unknowns) / EI;
  Eigen::MatrixXd SFull = gravityHessianWithAngle(rod, gravity);
  for (std::size_t k = 0; k < loads.size() && k < loadArmWork.size(); ++k)
    SFull += pointLoadHessianWithAngle(rod, loads[k].s, loads[k].force, loadArmWork[k]) / rhoS;
  const Eigen::MatrixXd S = restrict(SFull, unknowns);

  StabilityReport report;
  report.ratio = EI / rhoS;
  if (unknowns.empty()) {  // a single rigid segment, clamped: nothing can bend
    report.threshold = report.sufficientThreshold = 0.0;
    report.margin = std::numeric_limits<double>::infinity();
    report.stable = true;
    return report;
  }
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> generalized(S, T,
                                                                        Eigen::EigenvaluesOnly);
  if (generalized.info() != Eigen::Success)
    throw NumericalFailure("rod '" + rod.name() + "': generalized eigenproblem failed");
  report.muMin = generalized.eigenvalues().minCoeff();
  report.threshold = std::max(0.0, -report.muMin);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> sEig(S, Eigen::EigenvaluesOnly);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> tEig(T, Eigen::EigenvaluesOnly);
  const double lambdaMin = sEig.eigenvalues().minCoeff();
  const double gammaMin = tEig.eigenvalues().minCoeff();
  report.sufficientThreshold = std::max(0.0, -lambdaMin / gammaMin);
  report.margin = report.threshold > 0.0 ? report.ratio / report.threshold
                                         : std::numeric_limits<double>::infinity();
  report.stable = report.ratio > report.threshold;
  return report;
}

InverseStaticsResult applyInverseStatics(Rod& rod, const Vec2& gravity,
                                         const InverseStaticsOptions& options) {
  if (const std::string why = options.validate(); !why.empty()) throw std::invalid_argument(why);
  InverseStaticsResult result;
  result.stability = analyzeStability(rod, gravity, options.loads, options.loadArmWork);
  result.originalStiffness = result.stiffness = rod.material().bendingStiffness;

  // Start from rest at the drawn shape.
  rod.setState(rod.coordinates(), Eigen::VectorXd::Zero(static_cast<Eigen::Index>(rod.size())));

  if (!result.stability.stable) {
    std::ostringstream what;
    what << "rod '" << rod.name() << "': EI/rhoS = " << result.stability.ratio
         << " is below the stability threshold " << result.stability.threshold
         << " (the drawn shape would fall over)";
    if (options.strict) {
      result.message = what.str();
      return result;
    }
    Material material = rod.material();
    material.bendingStiffness =
        options.safety * result.stability.threshold * material.massPerLength;
    rod = rebuilt(rod, material, rod.leftEnd());
    result.stiffness = material.bendingStiffness;
    result.stiffnessRaised = true;
    what << "; EI raised from " << result.originalStiffness << " to " << result.stiffness
         << " N m^2 (" << options.safety << " x threshold)";
    result.message = what.str();
  }

  // Forces at the drawn shape at rest, from the same quadrature the simulator uses, so the
  // equilibrium is exact to rounding inside the dynamics.
  const Eigen::VectorXd gravityForce = externalForceAtRest(rod, gravity, options.loads);
  const auto m = static_cast<Eigen::Index>(rod.coordinateCount());
  const Eigen::MatrixXd& K = rod.stiffness();
  const Eigen::VectorXd drawn = rod.coordinates().head(m);
  Eigen::VectorXd delta;  // K^-1 f_g over the curvatures
  if (m > 0) {
    const Eigen::MatrixXd Kc = K.topLeftCorner(m, m);
    delta = rod.model() == RodModel::SuperClothoid
                ? solveTridiagonal(Kc, gravityForce.head(m))
                : Eigen::VectorXd(Kc.diagonal().cwiseInverse().cwiseProduct(gravityForce.head(m)));
    rod.setRestCoordinates(drawn - delta);
  }
  if (rod.hasRootSpring()) {
    // -k (theta_d - theta_clamp) + f_theta = 0: shift the clamp angle by -f_theta / k.
    result.rootAngleShift = -gravityForce[m] / rod.rootStiffness();
    LeftEnd end = rod.leftEnd();
    const double clamp = rod.prescribedValue(rod.angleIndex(), 0.0);
    if (end.angle.mode == EndMode::Driven) {
      end.angle.motion = shifted(end.angle.motion, result.rootAngleShift);
    } else {
      end.angle.mode = EndMode::Driven;
      end.angle.motion = Motion::constant(clamp + result.rootAngleShift);
    }
    rod = rebuilt(rod, rod.material(), end);
  }

  // Check: the total generalized force on the unknowns vanishes at the drawn shape.
  const Eigen::VectorXd total =
      rod.elasticForce(0.0) + externalForceAtRest(rod, gravity, options.loads);
  double residual = 0.0, scale = 0.0;
  for (const Eigen::Index i : staticUnknowns(rod)) {
    residual = std::max(residual, std::abs(total[i]));
    scale = std::max(scale, std::abs(gravityForce[i]));
  }
  result.relativeResidual = scale > 0.0 ? residual / scale : residual;
  result.ok = true;
  if (result.message.empty())
    result.message = "rod '" + rod.name() +
                     "': stands as drawn (EI/rhoS = " + std::to_string(result.stability.ratio) +
                     ", threshold " + std::to_string(result.stability.threshold) + ")";
  return result;
}

}  // namespace sc::physics
