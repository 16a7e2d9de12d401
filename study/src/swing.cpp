#include "superclothoid/study/swing.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

#include "superclothoid/physics/world.h"

namespace sc::study {
using namespace sc::geometry;
using namespace sc::physics;
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("SwingStudyOptions: ") + what);
}

void validate(const SwingStudyOptions& o) {
  require(!o.elements.empty(), "elements is empty");
  for (int n : o.elements) require(n >= 1, "elements must be >= 1");
  require(o.referenceElements >= 1 && o.referenceCheckElements >= 1,
          "referenceElements and referenceCheckElements must be >= 1");
  require(o.dt > 0.0 && std::isfinite(o.dt), "dt must be > 0");
  require(o.scenario.duration > 0.0 && o.scenario.frameInterval > 0.0,
          "scenario.duration and scenario.frameInterval must be > 0");
  require(o.scenario.frameCount() >= 1, "scenario.duration is shorter than one frame");
  require(o.scenario.samples >= 2, "scenario.samples must be >= 2");
  require(
      o.scenario.gravityNumber > 0.0 && o.scenario.length > 0.0 && o.scenario.massPerLength > 0.0,
      "scenario.gravityNumber, length and massPerLength must be > 0");
  require(o.repeatsBelow >= 1, "repeatsBelow must be >= 1");
}

// A compared point with the runs it needs.
struct PointJob {
  SwingPoint point;
  SwingRun run;  // the first run: its frames give the error and the tip period
};

struct ReferenceJob {
  SwingVariant variant;
  std::string what;  // "reference", "check-N", "check-dt", "check-2dt"
  int elements;
  double dt;
  SwingRun run;
};

}  // namespace

Material SwingScenario::material() const {
  Material m;
  m.bendingStiffness = bendingStiffness();
  m.massPerLength = massPerLength;
  m.internalDamping = internalDamping;
  return m;
}

double SwingScenario::firstModePeriod() const {
  constexpr double kBeta1 = 1.875104;  // first root of cos b cosh b = -1
  const double omega =
      kBeta1 * kBeta1 * std::sqrt(bendingStiffness() / (massPerLength * std::pow(length, 4)));
  return 2.0 * M_PI / omega;
}

int SwingScenario::frameCount() const {
  return static_cast<int>(std::lround(duration / frameInterval));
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
  const int frames = scenario.frameCount();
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
  if (!run.ok || !reference.ok || run.frames.size() != reference.frames.size()) return kNaN;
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

double tipPeriod(const SwingRun& run, double frameInterval) {
  if (!run.ok || run.frames.size() < 3) return kNaN;
  std::vector<double> height;
  for (const auto& frame : run.frames) height.push_back(frame.back().y());
  double mean = 0.0;
  for (double y : height) mean += y;
  mean /= double(height.size());
  std::vector<double> crossings;  // s
  for (std::size_t k = 1; k < height.size(); ++k) {
    const double a = height[k - 1] - mean, b = height[k] - mean;
    if (a < 0.0 && b >= 0.0) {
      const double tA = double(k) * frameInterval;  // frame k-1 is at t = k frameInterval
      crossings.push_back(tA + frameInterval * (-a) / (b - a));
    }
  }
  if (crossings.size() < 2) return kNaN;
  return (crossings.back() - crossings.front()) / double(crossings.size() - 1);
}

const char* swingVariantName(SwingVariant variant) {
  return variant == SwingVariant::Damped ? "damped" : "undamped";
}

SwingScenario SwingStudyOptions::variant(SwingVariant v) const {
  SwingScenario s = scenario;
  s.internalDamping = v == SwingVariant::Damped ? dampedInternalDamping : 0.0;
  return s;
}

const SwingPoint* SwingStudy::find(SwingVariant variant, RodModel model, int elements) const {
  for (const SwingPoint& p : points)
    if (p.variant == variant && p.model == model && p.elements == elements) return &p;
  return nullptr;
}

double SwingStudy::cpuPerSimulatedSecond(const SwingPoint& p) const {
  return p.medianCpu / options.scenario.duration;
}

SwingStudy runSwingStudy(const SwingStudyOptions& options, const Progress& progress) {
  validate(options);
  const SwingVariant variants[] = {SwingVariant::Undamped, SwingVariant::Damped};
  std::vector<PointJob> points;
  for (SwingVariant v : variants)
    for (RodModel m : allModels())
      for (int n : options.elements)
        if (n >= minimumElements(m)) {
          PointJob job;
          job.point.variant = v;
          job.point.model = m;
          job.point.elements = n;
          job.point.dt = options.dt;
          points.push_back(std::move(job));
        }
  // References: the super-clothoid at high N; checks at lower N and at half and twice the step.
  std::vector<ReferenceJob> refs;
  for (SwingVariant v : variants) {
    refs.push_back({v, "reference", options.referenceElements, options.dt, {}});
    refs.push_back({v, "check-N", options.referenceCheckElements, options.dt, {}});
  }
  refs.push_back(
      {SwingVariant::Undamped, "check-dt", options.referenceElements, 0.5 * options.dt, {}});
  refs.push_back(
      {SwingVariant::Undamped, "check-2dt", options.referenceElements, 2.0 * options.dt, {}});
  if (progress)
    progress("swinging cantilever: " + std::to_string(points.size()) + " runs + " +
             std::to_string(refs.size()) + " reference runs");

  std::vector<std::function<void()>> jobs;
  for (ReferenceJob& r : refs)
    jobs.push_back([&r, &options] {
      r.run = runSwing(options.variant(r.variant), RodModel::SuperClothoid, r.elements, r.dt);
    });
  // Expensive first, for a balanced schedule.
  std::vector<PointJob*> order;
  for (PointJob& p : points) order.push_back(&p);
  std::stable_sort(order.begin(), order.end(), [](const PointJob* a, const PointJob* b) {
    return a->point.elements > b->point.elements;
  });
  for (PointJob* job : order)
    jobs.push_back([job, &options] {
      SwingPoint& p = job->point;
      const SwingScenario scenario = options.variant(p.variant);
      job->run = runSwing(scenario, p.model, p.elements, p.dt);
      std::vector<double> cpu{job->run.cpuSeconds};
      if (job->run.ok && job->run.cpuSeconds < options.repeatCpuBelow)
        for (int r = 1; r < options.repeatsBelow; ++r)
          cpu.push_back(runSwing(scenario, p.model, p.elements, p.dt).cpuSeconds);
      p.repeats = static_cast<int>(cpu.size());
      p.medianCpu = median(cpu);
      p.steps = job->run.steps;
      p.ok = job->run.ok;
      p.message = job->run.message;
      p.tipPeriod = tipPeriod(job->run, scenario.frameInterval);
    });
  runParallel(jobs, options.threads);

  auto reference = [&](SwingVariant v) -> const SwingRun& {
    for (const ReferenceJob& r : refs)
      if (r.variant == v && r.what == "reference") return r.run;
    throw std::logic_error("runSwingStudy: missing reference");
  };
  const double length = options.scenario.length;
  SwingStudy study;
  study.options = options;
  for (const ReferenceJob& r : refs) {
    if (r.what == "reference") continue;
    study.checks.push_back(
        {r.variant, r.what, r.elements, r.dt, swingError(r.run, reference(r.variant), length)});
  }
  for (PointJob& job : points) {
    job.point.error = swingError(job.run, reference(job.point.variant), length);
    study.points.push_back(std::move(job.point));
  }
  return study;
}

const SwingPoint* fewestElementsWithin(const SwingStudy& study, SwingVariant variant,
                                       RodModel model, double target) {
  const SwingPoint* best = nullptr;
  for (const SwingPoint& p : study.points)
    if (p.variant == variant && p.model == model && std::isfinite(p.error) && p.error <= target &&
        (!best || p.elements < best->elements))
      best = &p;
  return best;
}

const SwingPoint* cheapestWithin(const SwingStudy& study, SwingVariant variant, double target) {
  const SwingPoint* best = nullptr;
  for (const SwingPoint& p : study.points)
    if (p.variant == variant && std::isfinite(p.error) && p.error <= target &&
        (!best || p.medianCpu < best->medianCpu))
      best = &p;
  return best;
}

}  // namespace sc::study
