#include "support/study_swing.h"

#include <cmath>
#include <exception>
#include <limits>

#include "superclothoid/physics/statics.h"
#include "superclothoid/physics/world.h"
#include "support/study_common.h"

namespace sc::study {

Material SwingScenario::material() const {
  Material m;
  m.bendingStiffness = bendingStiffness();
  m.massPerLength = massPerLength;
  m.internalDamping = internalDamping;
  return m;
}

double SwingScenario::firstModePeriod() const {
  constexpr double kBeta1 = 1.875104;  // first root of cos b cosh b = -1
  const double omega = kBeta1 * kBeta1 *
                       std::sqrt(bendingStiffness() / (massPerLength * std::pow(length, 4)));
  return 2.0 * M_PI / omega;
}

SwingRun runSwing(const SwingScenario& scenario, RodModel model, int elements, double dt,
                  const QuadratureRule& rule) {
  SwingRun run;
  run.model = model;
  run.elements = elements;
  run.dt = dt;
  World world(Vec2(0.0, -scenario.gravity));
  world.addRod(makeCantilever(model, elements, scenario.length, scenario.material(), rule));
  world.options().maxStep = dt;
  world.options().adaptive = false;
  const int frames = static_cast<int>(std::lround(scenario.duration / scenario.frameInterval));
  run.frames.reserve(frames);
  try {
    for (int k = 1; k <= frames; ++k) {
      const double start = threadCpuSeconds();
      world.advanceTo(k * scenario.frameInterval);
      run.cpuSeconds += threadCpuSeconds() - start;
      const Rod& rod = world.rod(0);
      run.frames.push_back(rod.sample(static_cast<std::size_t>(scenario.samples)));
      const RodDynamics e = world.evaluate(0);
      run.totalEnergy.push_back(e.kineticEnergy + e.elasticEnergy + e.gravityEnergy);
      for (const Vec2& p : run.frames.back()) {
        if (!std::isfinite(p.x()) || !std::isfinite(p.y())) {
          run.ok = false;
          run.message = "NaN position at t = " + std::to_string(k * scenario.frameInterval);
          break;
        }
      }
      if (!run.ok) break;
    }
  } catch (const std::exception& e) {
    run.ok = false;
    run.message = e.what();
  }
  run.steps = world.stats().steps;
  return run;
}

double swingError(const SwingRun& run, const SwingRun& reference, double length) {
  if (!run.ok || !reference.ok || run.frames.size() != reference.frames.size())
    return std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t k = 0; k < run.frames.size(); ++k) {
    const auto& a = run.frames[k];
    const auto& b = reference.frames[k];
    for (std::size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]).squaredNorm();
    count += a.size();
  }
  return std::sqrt(sum / double(count)) / length;
}

StaticsRun runHeavyCantilever(const SwingScenario& scenario, RodModel model, int elements) {
  StaticsRun run;
  run.model = model;
  run.elements = elements;
  Rod rod = makeCantilever(model, elements, scenario.length, scenario.material());
  const double start = threadCpuSeconds();
  StaticsOptions options;
  options.maxIterations = 200;
  try {
    const StaticsResult result = solveStatics(rod, Vec2(0.0, -scenario.gravity), 0.0, options);
    run.converged = result.converged;
    run.message = result.message;
    run.iterations = result.iterations;
  } catch (const std::exception& e) {
    run.converged = false;
    run.message = e.what();
  }
  run.cpuSeconds = threadCpuSeconds() - start;
  run.shape = rod.sample(static_cast<std::size_t>(scenario.samples));
  return run;
}

}  // namespace sc::study
