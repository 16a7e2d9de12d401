#include "superclothoid/study/integrators.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <string>

#include "superclothoid/physics/statics.h"

namespace sc::study {
using namespace sc::geometry;
using namespace sc::physics;

const std::vector<Integrator>& allIntegrators() {
  static const std::vector<Integrator> all = {Integrator::SemiImplicit, Integrator::Midpoint};
  return all;
}

const FrontPoint* IntegratorStudy::find(Integrator integrator, double dt) const {
  for (const FrontPoint& p : front)
    if (p.integrator == integrator && p.dt == dt) return &p;
  return nullptr;
}

const DecayPoint* IntegratorStudy::findDecay(Integrator integrator, double dt, bool damped) const {
  for (const DecayPoint& p : decay)
    if (p.integrator == integrator && p.dt == dt && p.damped == damped) return &p;
  return nullptr;
}

namespace {

constexpr double kG = 9.81;
// Euler-Bernoulli cantilever: beta_1 L.
constexpr double kBeta1 = 1.875104068711961;

void validate(const IntegratorStudyOptions& o) {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("IntegratorStudyOptions: ") + what);
  };
  require(o.elements >= 1, "elements must be >= 1");
  require(o.length > 0 && o.massPerLength > 0 && o.gravityNumber > 0,
          "length, massPerLength and gravityNumber must be > 0");
  require(!o.steps.empty(), "steps must not be empty");
  require(o.frameInterval > 0 && o.duration >= o.frameInterval,
          "duration must be >= frameInterval > 0");
  for (double dt : o.steps) {
    require(dt > 0 && dt <= o.frameInterval, "steps must be in (0, frameInterval]");
    const double per = o.frameInterval / dt;
    require(std::abs(per - std::round(per)) < 1e-9 * per, "steps must divide frameInterval");
  }
  require(
      o.referenceStep > 0 && o.referenceStep < *std::min_element(o.steps.begin(), o.steps.end()),
      "referenceStep must be below every step");
  require(o.samples >= 2 && o.repeats >= 1, "samples must be >= 2 and repeats >= 1");
  require(o.energyStep > 0 && o.energyDuration > 0 && o.decayDuration > 0,
          "energyStep, energyDuration and decayDuration must be > 0");
  require(o.dampingRatio > 0, "dampingRatio must be > 0");
}

double stiffness(const IntegratorStudyOptions& o) {
  return o.massPerLength * kG * std::pow(o.length, 3) / o.gravityNumber;
}

double omegaOne(const IntegratorStudyOptions& o) {
  return kBeta1 * kBeta1 * std::sqrt(stiffness(o) / (o.massPerLength * std::pow(o.length, 4)));
}

Rod heavyCantilever(const IntegratorStudyOptions& o, double damping = 0.0) {
  Material mat;
  mat.bendingStiffness = stiffness(o);
  mat.massPerLength = o.massPerLength;
  mat.internalDamping = damping;
  return makeCantilever(RodModel::SuperClothoid, o.elements, o.length, mat);
}

World worldOf(Rod rod, Integrator integrator, double dt, double g) {
  World w(Vec2(0.0, -g));
  w.addRod(std::move(rod));
  w.options().integrator = integrator;
  w.options().maxStep = dt;
  w.options().adaptive = false;
  return w;
}

// The swing released from horizontal: the sampled centreline at every frame, and the CPU time.
struct SwingRun {
  std::vector<std::vector<Vec2>> frames;
  double cpu = 0.0;
  WorldStats stats;
};

SwingRun swing(const IntegratorStudyOptions& o, Integrator integrator, double dt) {
  World w = worldOf(heavyCantilever(o), integrator, dt, kG);
  SwingRun run;
  const int frames = static_cast<int>(std::lround(o.duration / o.frameInterval));
  const double start = threadCpuSeconds();
  for (int k = 1; k <= frames; ++k) {
    w.advanceTo(k * o.frameInterval);
    run.frames.push_back(w.rod(0).sample(static_cast<std::size_t>(o.samples)));
  }
  run.cpu = threadCpuSeconds() - start;
  run.stats = w.stats();
  return run;
}

double framesError(const SwingRun& a, const SwingRun& b, double length) {
  double sum = 0.0;
  for (std::size_t k = 0; k < a.frames.size(); ++k) {
    const double d = rmsPointDistance(a.frames[k], b.frames[k]);
    sum += d * d;
  }
  return std::sqrt(sum / double(a.frames.size())) / length;
}

// Mode 1 without gravity from the shape of a uniform load (curvature ~ (L - s)^2, ~99% mode 1),
// tip deflection 1e-3 L: the least-squares slope of ln |tip peaks| (parabolic peaks).
double decayRate(const IntegratorStudyOptions& o, Integrator integrator, double dt,
                 double damping) {
  Rod rod = heavyCantilever(o, damping);
  Eigen::VectorXd q = rod.coordinates();
  const std::vector<double>& s = rod.nodeAbscissae();
  const double L = o.length;
  const double k = 1e-3 * L / (0.25 * std::pow(L, 4));
  for (std::size_t j = 0; j < rod.coordinateCount(); ++j)
    q[static_cast<Eigen::Index>(j)] = k * std::pow(L - s[j], 2);
  rod.setState(q, rod.velocities());
  World w = worldOf(std::move(rod), integrator, dt, 0.0);
  std::vector<double> peaks, times;
  double prev = w.rod(0).position(L).y(), prevPrev = prev, tPrev = 0.0;
  const int steps = static_cast<int>(std::lround(o.decayDuration / dt));
  for (int i = 1; i <= steps; ++i) {
    w.advanceTo(i * dt);
    const double y = w.rod(0).position(L).y();
    if (i >= 2 && std::abs(prev) >= std::abs(prevPrev) && std::abs(prev) > std::abs(y)) {
      const double a = std::abs(prevPrev), b = std::abs(prev), c = std::abs(y);
      const double den = a - 2 * b + c;
      const double x = den != 0.0 ? 0.5 * (a - c) / den : 0.0;
      peaks.push_back(b - 0.25 * (a - c) * x);
      times.push_back(tPrev + x * dt);
    }
    prevPrev = prev;
    prev = y;
    tPrev = w.time();
  }
  if (peaks.size() < 3) return std::nan("");
  double st = 0, sy = 0, stt = 0, sty = 0;
  const double n = double(peaks.size());
  for (std::size_t i = 0; i < peaks.size(); ++i) {
    const double ly = std::log(peaks[i]);
    st += times[i];
    sy += ly;
    stt += times[i] * times[i];
    sty += times[i] * ly;
  }
  return -(n * sty - st * sy) / (n * stt - st * st);
}

EnergyTrace energyTrace(const IntegratorStudyOptions& o, Integrator integrator) {
  Rod rest = heavyCantilever(o);
  const StaticsResult eq = solveStatics(rest, Vec2(0.0, -kG));
  World w = worldOf(heavyCantilever(o), integrator, o.energyStep, kG);
  auto energy = [&] {
    const RodDynamics d = w.evaluate(0);
    return d.kineticEnergy + d.elasticEnergy + d.gravityEnergy;
  };
  const double e0 = energy();
  const double scale = e0 - eq.potential;
  EnergyTrace trace;
  trace.integrator = integrator;
  trace.t.push_back(0.0);
  trace.energy.push_back(1.0);
  const int steps = static_cast<int>(std::lround(o.energyDuration / o.energyStep));
  for (int i = 1; i <= steps; ++i) {
    w.advanceTo(i * o.energyStep);
    trace.t.push_back(w.time());
    trace.energy.push_back((energy() - eq.potential) / scale);
  }
  return trace;
}

}  // namespace

IntegratorStudy runIntegratorStudy(const IntegratorStudyOptions& options,
                                   const Progress& progress) {
  validate(options);
  IntegratorStudy study;
  study.options = options;
  const double omega = omegaOne(options);
  const double mu = 2.0 * options.dampingRatio / omega;
  study.setRate = 0.5 * mu * omega * omega;
  if (progress)
    progress("integrators: reference swing at " + std::to_string(options.referenceStep) + " s");

  SwingRun reference, check;
  std::vector<std::function<void()>> jobs;
  jobs.push_back([&] { reference = swing(options, Integrator::Midpoint, options.referenceStep); });
  jobs.push_back(
      [&] { check = swing(options, Integrator::Midpoint, 2.0 * options.referenceStep); });
  runParallel(jobs, options.threads);
  study.referenceCheck = framesError(check, reference, options.length);

  if (progress) progress("integrators: front, energy and decay runs");
  jobs.clear();
  for (Integrator integrator : allIntegrators())
    for (double dt : options.steps) {
      study.front.push_back({integrator, dt});
      for (bool damped : {false, true}) study.decay.push_back({integrator, dt, damped});
    }
  for (FrontPoint& p : study.front)
    jobs.push_back([&p, &options, &reference] {
      std::vector<double> cpu;
      for (int r = 0; r < options.repeats; ++r) {
        const SwingRun run = swing(options, p.integrator, p.dt);
        cpu.push_back(run.cpu / options.duration);
        if (r == 0) {
          p.error = framesError(run, reference, options.length);
          p.newtonIterations = run.stats.newtonIterations;
          p.fallbacks = run.stats.semiImplicitFallbacks;
        }
      }
      p.cpuPerSecond = median(cpu);
    });
  for (DecayPoint& p : study.decay)
    jobs.push_back([&p, &options, mu] {
      p.rate = decayRate(options, p.integrator, p.dt, p.damped ? mu : 0.0);
    });
  study.energy.resize(allIntegrators().size());
  for (std::size_t i = 0; i < allIntegrators().size(); ++i)
    jobs.push_back(
        [i, &study, &options] { study.energy[i] = energyTrace(options, allIntegrators()[i]); });
  runParallel(jobs, options.threads);
  return study;
}

}  // namespace sc::study
