#include "superclothoid/study/statics.h"

#include <exception>
#include <stdexcept>

#include "superclothoid/physics/statics.h"

namespace sc::study {
using namespace sc::geometry;
using namespace sc::physics;
namespace {

void validate(const StaticsStudyOptions& o) {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("StaticsStudyOptions: ") + what);
  };
  require(!o.elements.empty(), "elements is empty");
  for (int n : o.elements) require(n >= 1, "elements must be >= 1");
  require(o.referenceElements >= 1 && o.referenceCheckElements >= 1,
          "referenceElements and referenceCheckElements must be >= 1");
  require(o.scenario.samples >= 2, "scenario.samples must be >= 2");
}

StaticsPoint toPoint(const StaticsRun& run) {
  StaticsPoint p;
  p.model = run.model;
  p.elements = run.elements;
  p.tip = run.shape.back();
  p.converged = run.converged;
  p.iterations = run.iterations;
  p.cpuSeconds = run.cpuSeconds;
  p.message = run.message;
  return p;
}

}  // namespace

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

const StaticsPoint* StaticsStudy::find(RodModel model, int elements) const {
  for (const StaticsPoint& p : points)
    if (p.model == model && p.elements == elements) return &p;
  return nullptr;
}

StaticsStudy runStaticsStudy(const StaticsStudyOptions& options, const Progress& progress) {
  validate(options);
  if (progress) progress("heavy cantilever statics");
  struct Job {
    RodModel model;
    int elements;
    StaticsRun run;
  };
  std::vector<Job> runs;
  runs.push_back({RodModel::SuperClothoid, options.referenceElements, {}});
  runs.push_back({RodModel::SuperClothoid, options.referenceCheckElements, {}});
  for (RodModel m : allModels())
    for (int n : options.elements)
      if (n >= minimumElements(m)) runs.push_back({m, n, {}});
  std::vector<std::function<void()>> jobs;
  for (Job& job : runs)
    jobs.push_back([&job, &options] {
      job.run = runHeavyCantilever(options.scenario, job.model, job.elements);
    });
  runParallel(jobs, options.threads);

  const StaticsRun& reference = runs[0].run;
  auto error = [&](const StaticsRun& r) {
    if (!r.converged || !reference.converged) return std::numeric_limits<double>::quiet_NaN();
    return rmsPointDistance(r.shape, reference.shape) / options.scenario.length;
  };
  StaticsStudy study;
  study.options = options;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    StaticsPoint p = toPoint(runs[i].run);
    p.error = error(runs[i].run);
    if (i == 0) study.reference = p;
    else if (i == 1) study.check = p;
    else study.points.push_back(p);
  }
  return study;
}

}  // namespace sc::study
