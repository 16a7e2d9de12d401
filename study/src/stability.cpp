#include "superclothoid/study/stability.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <stdexcept>

#include "superclothoid/physics/world.h"

namespace sc::study {
using namespace sc::geometry;
using namespace sc::physics;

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

void validate(const StabilityStudyOptions& o) {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("StabilityStudyOptions: ") + what);
  };
  require(!o.motions.empty() && !o.models.empty(), "motions and models must not be empty");
  require(!o.steps.empty() && !o.gravityNumbers.empty(),
          "steps and gravityNumbers must not be empty");
  for (double dt : o.steps) require(dt > 0.0 && std::isfinite(dt), "steps must be > 0");
  for (double g : o.gravityNumbers)
    require(g > 0.0 && std::isfinite(g), "gravityNumbers must be > 0");
  for (RodModel m : o.models)
    require(o.elements >= minimumElements(m), "elements is below a model's minimum");
  require(o.duration > 0.0 && o.cpuBudget > 0.0, "duration and cpuBudget must be > 0");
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
  world.options().integrator = setup.integrator;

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

StabilityStudy runStabilityStudy(const StabilityStudyOptions& options, const Progress& progress) {
  validate(options);
  std::vector<StabilityCase> cases;
  for (StabilityMotion motion : options.motions)
    for (RodModel m : options.models)
      for (bool adaptive : {false, true})
        for (double dt : options.steps)
          for (double gn : options.gravityNumbers) {
            StabilityCase c;
            c.motion = motion;
            c.model = m;
            c.adaptive = adaptive;
            c.elements = options.elements;
            c.dt = dt;
            c.gravityNumber = gn;
            c.duration = options.duration;
            c.cpuBudget = options.cpuBudget;
            cases.push_back(c);
          }
  if (progress) progress("stability maps: " + std::to_string(cases.size()) + " runs");
  StabilityStudy study;
  study.options = options;
  study.results.resize(cases.size());
  // Small steps first (the long runs), for a balanced schedule.
  std::vector<std::size_t> order(cases.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cases[a].dt < cases[b].dt; });
  std::vector<std::function<void()>> jobs;
  for (std::size_t i : order)
    jobs.push_back([i, &cases, &study] { study.results[i] = runStability(cases[i]); });
  runParallel(jobs, options.threads);
  return study;
}

OutcomeCounts countOutcomes(const StabilityStudy& study, StabilityMotion motion, RodModel model,
                            bool adaptive, double dt) {
  OutcomeCounts c;
  for (const StabilityResult& r : study.results) {
    if (r.setup.motion != motion || r.setup.model != model || r.setup.adaptive != adaptive ||
        r.setup.dt != dt)
      continue;
    switch (r.outcome) {
      case StabilityClass::Stable: ++c.stable; break;
      case StabilityClass::Dissipated: ++c.dissipated; break;
      case StabilityClass::Diverged: ++c.diverged; break;
      case StabilityClass::TooSlow: ++c.tooSlow; break;
    }
  }
  return c;
}

double largestSafeStep(const StabilityStudy& study, StabilityMotion motion, RodModel model,
                       bool adaptive) {
  std::vector<double> steps = study.options.steps;
  std::sort(steps.begin(), steps.end());
  double safe = 0.0;
  for (double dt : steps) {
    const OutcomeCounts c = countOutcomes(study, motion, model, adaptive, dt);
    if (c.diverged + c.tooSlow > 0) break;
    safe = dt;
  }
  return safe;
}

}  // namespace sc::study
