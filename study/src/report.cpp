#include "superclothoid/study/report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>

#include "superclothoid/study/format.h"

namespace sc::study {
using namespace sc::geometry;
using namespace sc::fitting;
using namespace sc::physics;

// Embedded from study/templates/RESULTS.md.in by study/cmake/embed_text.cmake.
extern const std::string_view kResultsTemplate;

std::string_view resultsTemplate() { return kResultsTemplate; }

namespace {

using std::to_string;

// The targets of the "elements and CPU time" table and of the cost ratios: the table's
// header in the template names them (1% and 0.1%).
constexpr std::array<double, 2> kElementTargets = {1e-2, 1e-3};
// The targets the model-choice section answers for.
constexpr std::array<double, 3> kChoiceTargets = {0.05, 0.01, 0.001};

std::string name(RodModel m) { return std::string(rodModelName(m)); }
const char* stepping(bool adaptive) { return adaptive ? "adaptive" : "fixed"; }

void addRun(TemplateValues& v, const RunInfo& run) {
  v.set("commandLine", run.commandLine);
  v.setFlag("quick", run.quick);
  v.set("wallSeconds", fixed(run.wallSeconds, 0));
  v.set("cpuSeconds", fixed(run.cpuSeconds, 0));
  v.set("threads", to_string(run.threads));
}

void addSwing(TemplateValues& v, const SwingStudy& study) {
  const SwingStudyOptions& o = study.options;
  const SwingScenario& s = o.scenario;
  v.set("swing.length", general(s.length));
  v.set("swing.massPerLength", general(s.massPerLength));
  v.set("swing.bendingStiffness", sci(s.bendingStiffness(), 3));
  v.set("swing.gravityNumber", general(s.gravityNumber));
  v.set("swing.duration", general(s.duration));
  v.set("swing.firstModePeriod", fixed(s.firstModePeriod(), 2));
  v.set("swing.dampedInternalDamping", general(o.dampedInternalDamping));
  v.set("swing.dt", sci(o.dt, 0));
  v.set("swing.referenceElements", to_string(o.referenceElements));
  v.set("swing.frames", to_string(s.frameCount()));
  v.set("swing.frameInterval", general(s.frameInterval));
  v.set("swing.samples", to_string(s.samples));
  v.set("swing.repeatsBelow", to_string(o.repeatsBelow));
  v.set("swing.repeatCpuBelow", general(o.repeatCpuBelow));
  v.set("swing.largestElements", to_string(o.elements.back()));
  auto cpu = [&](const SwingPoint& p) { return milliseconds(study.cpuPerSimulatedSecond(p)); };

  v.setList("referenceChecks");
  for (const ReferenceCheck& c : study.checks)
    v.addItem("referenceChecks")
        .set("scenario", swingVariantName(c.variant))
        .set("run", c.run)
        .set("elements", to_string(c.elements))
        .set("dt", sci(c.dt, 1))
        .set("error", percent(c.error));

  v.setList("swingRows");
  for (RodModel m : allModels())
    for (int n : o.elements) {
      const SwingPoint* u = study.find(SwingVariant::Undamped, m, n);
      const SwingPoint* d = study.find(SwingVariant::Damped, m, n);
      if (!u) continue;
      v.addItem("swingRows")
          .set("model", name(m))
          .set("elements", to_string(n))
          .set("undampedError", percent(u->error))
          .set("dampedError", d ? percent(d->error) : "n/a")
          .set("cpu", cpu(*u));
    }

  v.setList("elementsForTarget");
  for (SwingVariant variant : {SwingVariant::Undamped, SwingVariant::Damped})
    for (RodModel m : allModels()) {
      TemplateValues& row = v.addItem("elementsForTarget");
      row.set("model", name(m)).set("scenario", swingVariantName(variant));
      for (double target : kElementTargets) {
        const SwingPoint* best = fewestElementsWithin(study, variant, m, target);
        TemplateValues& cell = row.addItem("targets").setFlag("reached", best != nullptr);
        cell.set("elements", best ? to_string(best->elements) : "");
        cell.set("cpu", best ? cpu(*best) : "");
      }
    }

  v.setList("costRatios");
  for (double target : kElementTargets) {
    const SwingPoint* clothoid =
        fewestElementsWithin(study, SwingVariant::Undamped, RodModel::SuperClothoid, target);
    for (RodModel m : {RodModel::SuperCircle, RodModel::RigidChain}) {
      const SwingPoint* other = fewestElementsWithin(study, SwingVariant::Undamped, m, target);
      if (!clothoid || !other) continue;
      v.addItem("costRatios")
          .set("target", percent(target))
          .set("model", name(m))
          .set("elements", to_string(other->elements))
          .set("ratio",
               fixed(study.cpuPerSimulatedSecond(*other) / study.cpuPerSimulatedSecond(*clothoid),
                     2))
          .set("clothoidElements", to_string(clothoid->elements));
    }
  }

  // Fig. 7 of the paper: 4 super-clothoid, 8 super-circle and 20 rigid-chain elements look
  // alike; 20 is bracketed by 16 and 24 on the grid.
  v.setList("fig7");
  for (auto [m, n] : std::vector<std::pair<RodModel, int>>{{RodModel::SuperClothoid, 4},
                                                           {RodModel::SuperCircle, 8},
                                                           {RodModel::RigidChain, 16},
                                                           {RodModel::RigidChain, 24}})
    if (const SwingPoint* p = study.find(SwingVariant::Undamped, m, n))
      v.addItem("fig7")
          .set("model", name(m))
          .set("elements", to_string(n))
          .set("error", percent(p->error))
          .set("cpu", cpu(*p));

  v.setList("perStep");
  const SwingPoint* a = study.find(SwingVariant::Undamped, RodModel::SuperClothoid, 8);
  const SwingPoint* b = study.find(SwingVariant::Undamped, RodModel::SuperCircle, 8);
  const SwingPoint* c = study.find(SwingVariant::Undamped, RodModel::RigidChain, 8);
  auto perStep = [](const SwingPoint& p) { return milliseconds(p.medianCpu / p.steps); };
  if (a && b && c)
    v.addItem("perStep")
        .set("clothoid", perStep(*a))
        .set("circle", perStep(*b))
        .set("chain", perStep(*c));
}

void addStatics(TemplateValues& v, const StaticsStudy& study) {
  v.set("statics.referenceElements", to_string(study.options.referenceElements));
  v.set("statics.checkElements", to_string(study.options.referenceCheckElements));
  v.set("statics.checkError", percent(study.check.error));
  v.set("statics.tipX", fixed(study.reference.tip.x(), 4));
  v.set("statics.tipY", fixed(study.reference.tip.y(), 4));
  v.setList("staticsColumns");
  for (int n : study.options.elements) v.addItem("staticsColumns").set("elements", to_string(n));
  v.setList("staticsRows");
  for (RodModel m : allModels()) {
    TemplateValues& row = v.addItem("staticsRows").set("model", name(m));
    row.setList("cells");
    for (int n : study.options.elements) {
      const StaticsPoint* p = study.find(m, n);
      row.addItem("cells")
          .setFlag("measured", p != nullptr)
          .setFlag("converged", p && p->converged)
          .set("error", p ? percent(p->error) : "");
    }
  }
}

void addStability(TemplateValues& v, const StabilityStudy& study) {
  const StabilityStudyOptions& o = study.options;
  v.set("stability.elements", to_string(o.elements));
  v.set("stability.runs", to_string(study.results.size()));
  v.set("stability.duration", general(o.duration));
  v.set("stability.firstGravityNumber", general(o.gravityNumbers.front()));
  v.set("stability.lastGravityNumber", general(o.gravityNumbers.back()));
  v.set("stability.cpuBudget", general(o.cpuBudget));
  v.set("stability.stiffnesses", to_string(o.gravityNumbers.size()));
  v.setList("motions");
  for (StabilityMotion motion : o.motions)
    v.addItem("motions").set("motion", stabilityMotionName(motion));

  v.setList("safeSteps");
  for (RodModel m : o.models)
    for (bool adaptive : {false, true}) {
      TemplateValues& row =
          v.addItem("safeSteps").set("model", name(m)).set("stepping", stepping(adaptive));
      row.setList("cells");
      for (StabilityMotion motion : o.motions) {
        const double safe = largestSafeStep(study, motion, m, adaptive);
        row.addItem("cells").setFlag("safe", safe > 0.0).set("step", general(safe));
      }
    }

  std::vector<double> steps = o.steps;
  std::sort(steps.begin(), steps.end());
  v.setList("outcomeTables");
  for (StabilityMotion motion : o.motions) {
    TemplateValues& table = v.addItem("outcomeTables").set("motion", stabilityMotionName(motion));
    for (double dt : steps) table.addItem("steps").set("step", general(dt));
    table.setList("rows");
    for (RodModel m : o.models)
      for (bool adaptive : {false, true}) {
        TemplateValues& row =
            table.addItem("rows").set("model", name(m)).set("stepping", stepping(adaptive));
        for (double dt : steps) {
          const OutcomeCounts c = countOutcomes(study, motion, m, adaptive, dt);
          row.addItem("cells")
              .set("stable", to_string(c.stable))
              .set("dissipated", to_string(c.dissipated))
              .set("diverged", to_string(c.diverged))
              .set("tooSlow", c.tooSlow ? to_string(c.tooSlow) : "");
        }
      }
  }

  v.setList("stabilityMaps");
  for (StabilityMotion motion : o.motions)
    for (bool adaptive : {false, true})
      for (RodModel m : o.models)
        v.addItem("stabilityMaps")
            .set("motion", stabilityMotionName(motion))
            .set("model", modelKey(m))
            .set("stepping", stepping(adaptive));
}

void addFits(TemplateValues& v, const FitStudy& study) {
  const FitStudyOptions& o = study.options;
  v.set("fits.strokes", to_string(study.strokes.size()));
  v.setFlag("fits.bundled", o.includeBundled);
  v.set("fits.sketchDir", o.sketchDir.string());
  v.set("fits.bundledStrokes", to_string(study.bundledStrokes));
  v.set("fits.maxSegments", to_string(o.maxSegments));
  v.setFlag("fits.anySkipped", !study.skipped.empty());
  v.setList("fits.skipped");
  for (const std::string& s : study.skipped) v.addItem("fits.skipped").set("sketch", s);

  const std::vector<CurveModel>& models = fitModels();
  std::map<double, std::array<double, 3>> totals;
  std::map<double, std::array<int, 3>> missed;
  v.setList("fitRows");
  for (std::size_t i = 0; i < study.strokes.size(); ++i)
    for (double tol : o.tolerances) {
      TemplateValues& row = v.addItem("fitRows")
                                .set("corpus", study.strokes[i].corpus)
                                .set("stroke", study.strokes[i].name)
                                .set("tolerance", general(tol));
      row.setList("cells");
      for (std::size_t k = 0; k < models.size(); ++k) {
        const FitCount* f = study.find(i, tol, models[k]);
        if (!f) continue;
        row.addItem("cells")
            .set("segments", to_string(f->segments))
            .setFlag("failed", f->status == FitStatus::Skipped)
            .setFlag("missed", f->status != FitStatus::Ok && f->status != FitStatus::Skipped);
        totals[tol][k] += f->segments;
        if (f->status != FitStatus::Ok) missed[tol][k]++;
      }
    }
  v.setList("fitTotals");
  for (const auto& [tol, t] : totals) {
    const std::array<int, 3>& m = missed[tol];
    v.addItem("fitTotals")
        .set("tolerance", general(tol))
        .set("clothoid", general(t[0]))
        .set("arcs", general(t[1]))
        .set("polyline", general(t[2]))
        .setFlag("haveClothoids", t[0] > 0)
        .set("arcsOverClothoids", fixed(t[1] / t[0], 2))
        .set("polylinesOverClothoids", fixed(t[2] / t[0], 2))
        .setFlag("anyMissed", m[0] + m[1] + m[2] > 0)
        .set("clothoidMissed", to_string(m[0]))
        .set("arcsMissed", to_string(m[1]))
        .set("polylineMissed", to_string(m[2]));
  }
}

void addFig1(TemplateValues& v, const Fig1Study& study) {
  const Fig1Options& o = study.options.simulation;
  v.set("fig1.corpus", study.stroke.corpus);
  v.set("fig1.stroke", study.stroke.name);
  v.set("fig1.tolerance", general(o.tolerance));
  v.set("fig1.arcsSegments", to_string(study.arcs.segments));
  v.set("fig1.arcsRms", fixed(study.arcs.fitRms, 2));
  v.set("fig1.clothoidsSegments", to_string(study.clothoids.segments));
  v.set("fig1.clothoidsRms", fixed(study.clothoids.fitRms, 2));
  v.set("fig1.pixelsPerMeter", general(o.pixelsPerMeter));
  v.set("fig1.gravityNumber", general(o.gravityNumber));
  v.set("fig1.internalDamping", general(o.internalDamping));
  v.set("fig1.dt", sci(o.dt, 0));
  v.set("fig1.duration", general(o.duration));
  v.setList("fig1.tracks");
  for (const Fig1Track* t : {&study.arcs, &study.clothoids}) {
    double largest = 0.0, mean = 0.0;
    for (double j : t->maxJump) {
      largest = std::max(largest, j);
      mean += j;
    }
    if (!t->maxJump.empty()) mean /= double(t->maxJump.size());
    v.addItem("fig1.tracks")
        .set("model", name(t->rodModel))
        .set("segments", to_string(t->segments))
        .set("largestJump", sci(largest, 2))
        .set("meanLargestJump", sci(mean, 2))
        .setFlag("ok", t->ok)
        .set("message", t->message);
  }
}

void addIntegrators(TemplateValues& v, const IntegratorStudy& study) {
  const IntegratorStudyOptions& o = study.options;
  v.set("integrators.elements", to_string(o.elements));
  v.set("integrators.gravityNumber", general(o.gravityNumber));
  v.set("integrators.duration", general(o.duration));
  v.set("integrators.frameInterval", general(o.frameInterval));
  v.set("integrators.referenceStep", sci(o.referenceStep, 0));
  v.set("integrators.referenceCheck", sci(study.referenceCheck, 1));
  v.set("integrators.repeats", to_string(o.repeats));
  v.set("integrators.energyStep", sci(o.energyStep, 3));
  v.set("integrators.energyDuration", general(o.energyDuration));
  v.set("integrators.dampingRatio", percent(o.dampingRatio));
  v.set("integrators.decayDuration", general(o.decayDuration));
  v.set("integrators.setRate", fixed(study.setRate, 4));
  v.setList("integratorEnergy");
  for (const EnergyTrace& trace : study.energy) {
    double worst = 0.0;
    for (double e : trace.energy) worst = std::max(worst, std::abs(e - 1.0));
    v.addItem("integratorEnergy")
        .set("integrator", std::string(integratorName(trace.integrator)))
        .set("worst", percent(worst))
        .set("final", percent(trace.energy.back()));
  }
  v.setList("integratorRows");
  for (double dt : o.steps) {
    TemplateValues& row = v.addItem("integratorRows").set("dt", sci(dt, 3));
    row.setList("cells");
    for (Integrator i : allIntegrators()) {
      const FrontPoint* p = study.find(i, dt);
      const DecayPoint* damped = study.findDecay(i, dt, true);
      const DecayPoint* undamped = study.findDecay(i, dt, false);
      row.addItem("cells")
          .set("error", p ? sci(p->error, 2) : "n/a")
          .set("cpu", p ? milliseconds(p->cpuPerSecond) : "n/a")
          .set("damped", damped ? fixed(damped->rate, 4) : "n/a")
          .set("undamped", undamped ? fixed(undamped->rate, 4) : "n/a");
    }
    const FrontPoint* mid = study.find(Integrator::Midpoint, dt);
    const long long steps = static_cast<long long>(std::lround(o.duration / dt));
    row.set("newton",
            mid ? fixed(double(mid->newtonIterations) / double(std::max(1LL, steps)), 2) : "n/a");
    row.set("fallbacks", mid ? to_string(mid->fallbacks) : "n/a");
  }
}

// The model choice on this run's front (the compiled table may be older): the cheapest
// undamped point within each target, as chooseModel picks.
void addChoices(TemplateValues& v, const SwingStudy& study) {
  v.setList("choices");
  for (double target : kChoiceTargets) {
    const SwingPoint* best = cheapestWithin(study, SwingVariant::Undamped, target);
    v.addItem("choices")
        .set("target", percent(target))
        .setFlag("reached", best != nullptr)
        .set("model", best ? name(best->model) : "")
        .set("elements", best ? to_string(best->elements) : "")
        .set("error", best ? percent(best->error) : "")
        .set("cpu", best ? milliseconds(study.cpuPerSimulatedSecond(*best)) : "");
  }
}

}  // namespace

TemplateValues resultsValues(const StudyResults& results) {
  TemplateValues v;
  addRun(v, results.run);
  addSwing(v, results.swing);
  addStatics(v, results.statics);
  addStability(v, results.stability);
  addIntegrators(v, results.integrators);
  addFits(v, results.fits);
  addFig1(v, results.fig1);
  addChoices(v, results.swing);
  return v;
}

std::string renderResults(const StudyResults& results, std::string_view templateText) {
  return renderTemplate(templateText, resultsValues(results), "RESULTS.md.in");
}

void writeResults(const StudyResults& results, const std::filesystem::path& dir) {
  const std::string text = renderResults(results);
  const std::filesystem::path file = dir / "RESULTS.md";
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  out << text;
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace sc::study
