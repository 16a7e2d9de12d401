#include "support/study_stability.h"

#include <cmath>
#include <exception>

#include "superclothoid/physics/world.h"
#include "support/study_common.h"

namespace sc::study {

const char* stabilityClassName(StabilityClass c) {
  switch (c) {
    case StabilityClass::Stable: return "stable";
    case StabilityClass::Dissipated: return "dissipated";
    case StabilityClass::Diverged: return "diverged";
    case StabilityClass::TooSlow: return "too-slow";
  }
  return "?";
}

const char* stabilityMotionName(StabilityMotion m) {
  switch (m) {
    case StabilityMotion::Swing: return "swing";
    case StabilityMotion::Unroll: return "unroll";
    case StabilityMotion::Flick: return "flick";
  }
  return "?";
}

namespace {

// A half circle of length L (curvature pi / L) in the model's basis: exact for the clothoid
// and the arcs; the polyline turns pi in N-1 equal joints.
AngleBasisCurve rolledCurve(RodModel model, int elements, double length) {
  const CurveModel curveModel = toCurveModel(model);
  const double kappa = M_PI / length;
  std::vector<double> lengths(static_cast<std::size_t>(elements), length / elements);
  const std::size_t m = coordinateCount(curveModel, lengths.size());
  std::vector<double> c(m, kappa);
  if (model == RodModel::RigidChain) c.assign(m, M_PI / double(elements));
  return AngleBasisCurve(curveModel, Vec2(0.0, 0.0), 0.0, std::move(lengths), std::move(c));
}

}  // namespace

StabilityResult runStability(const StabilityCase& setup) {
  StabilityResult result;
  result.setup = setup;
  const double g = 9.81;
  Material material;
  material.massPerLength = setup.massPerLength;
  material.bendingStiffness =
      setup.massPerLength * g * std::pow(setup.length, 3) / setup.gravityNumber;
  result.bendingStiffness = material.bendingStiffness;

  World world(Vec2(0.0, -g));
  if (setup.motion == StabilityMotion::Swing) {
    world.addRod(makeCantilever(setup.model, setup.elements, setup.length, material));
  } else if (setup.motion == StabilityMotion::Flick) {
    Rod rod = makeCantilever(setup.model, setup.elements, setup.length, material);
    // Uniform curvature rate kdot: theta-dot(s) = kdot s, exactly in every basis (the
    // rigid chain's joint j turns at kdot times the length between joints).
    const double kdot = 40.0 / setup.length;
    Eigen::VectorXd v = Eigen::VectorXd::Zero(rod.size());
    for (std::size_t j = 0; j < rod.coordinateCount(); ++j)
      v[j] = setup.model == RodModel::RigidChain ? kdot * setup.length / setup.elements : kdot;
    rod.setState(rod.coordinates(), v);
    world.addRod(std::move(rod));
  } else {
    Rod rod(std::string(rodModelName(setup.model)), setup.model,
            rolledCurve(setup.model, setup.elements, setup.length), material);
    rod.setRestCoordinates(Eigen::VectorXd::Zero(rod.coordinateCount()));
    world.addRod(std::move(rod));
  }
  world.options().maxStep = setup.dt;
  world.options().adaptive = setup.adaptive;

  const double floor = 0.5 * setup.massPerLength * g * setup.length * setup.length;
  auto energy = [&] {
    const RodDynamics d = world.evaluate(0);
    return d.kineticEnergy + d.elasticEnergy + d.gravityEnergy + floor;
  };
  const double e0 = energy();
  // Chunks of 0.05 s: a multiple of every step of the grid, so fixed steps are never cut.
  constexpr double kChunk = 0.05;
  const int chunks = static_cast<int>(std::lround(setup.duration / kChunk));
  double maxRatio = 1.0, ratio = 1.0;
  result.outcome = StabilityClass::Stable;
  try {
    for (int k = 1; k <= chunks; ++k) {
      const double start = threadCpuSeconds();
      world.advanceTo(k * kChunk);
      result.cpuSeconds += threadCpuSeconds() - start;
      ratio = energy() / e0;
      if (!std::isfinite(ratio) || ratio > 10.0) {
        result.outcome = StabilityClass::Diverged;
        result.message = std::isfinite(ratio) ? "energy grew 10x" : "NaN";
        maxRatio = std::isfinite(ratio) ? std::max(maxRatio, ratio) : ratio;
        break;
      }
      maxRatio = std::max(maxRatio, ratio);
      if (result.cpuSeconds > setup.cpuBudget) {
        result.outcome = StabilityClass::TooSlow;
        result.message = "CPU budget spent at t = " + std::to_string(k * kChunk);
        break;
      }
    }
  } catch (const std::exception& e) {
    result.outcome = StabilityClass::Diverged;
    result.message = e.what();
  }
  if (result.outcome == StabilityClass::Stable && ratio < 0.5)
    result.outcome = StabilityClass::Dissipated;
  result.maxEnergyRatio = maxRatio;
  result.finalEnergyRatio = ratio;
  result.steps = world.stats().steps;
  result.retries = world.stats().retries;
  return result;
}

}  // namespace sc::study
