#include "superclothoid/study/tables.h"

#include <cmath>
#include <fstream>
#include <stdexcept>

#include "superclothoid/study/csv.h"
#include "superclothoid/study/format.h"
#include "superclothoid/study/model_front.h"

namespace sc::study {
using namespace sc::geometry;
using namespace sc::fitting;
using namespace sc::physics;
namespace {

std::string name(RodModel m) { return std::string(rodModelName(m)); }
std::string flag(bool b) { return b ? "1" : "0"; }

void writeSwing(const SwingStudy& study, const std::filesystem::path& dir) {
  const std::string reference =
      "super-clothoid N=" + std::to_string(study.options.referenceElements) +
      " dt=" + sci(study.options.dt, 1);
  CsvWriter checks(dir / "reference_convergence.csv",
                   {"scenario", "run", "model", "N", "dt_s", "rms_error_over_L", "compared_to"});
  for (const ReferenceCheck& c : study.checks) {
    checks << std::string(swingVariantName(c.variant)) << c.run << name(RodModel::SuperClothoid)
           << c.elements << c.dt << c.error << reference;
    checks.endRow();
  }
  CsvWriter points(dir / "swing_convergence.csv",
                   {"scenario", "model", "N", "dt_s", "rms_error_over_L", "cpu_s_median",
                    "cpu_per_simulated_s", "repeats", "steps", "ok", "message"});
  for (const SwingPoint& p : study.points) {
    points << std::string(swingVariantName(p.variant)) << name(p.model) << p.elements << p.dt
           << p.error << p.medianCpu << study.cpuPerSimulatedSecond(p) << p.repeats << p.steps
           << flag(p.ok);
    points.quoted(p.message);
    points.endRow();
  }
}

void writeStatics(const StaticsStudy& study, const std::filesystem::path& dir) {
  CsvWriter csv(dir / "statics_convergence.csv", {"model", "N", "rms_error_over_L", "tip_x_m",
                                                  "tip_y_m", "converged", "iterations", "cpu_s"});
  std::vector<const StaticsPoint*> rows{&study.check, &study.reference};
  for (const StaticsPoint& p : study.points) rows.push_back(&p);
  for (const StaticsPoint* p : rows) {
    csv << name(p->model) << p->elements << p->error << p->tip.x() << p->tip.y()
        << flag(p->converged) << p->iterations << p->cpuSeconds;
    csv.endRow();
  }
}

void writeStability(const StabilityStudy& study, const std::filesystem::path& dir) {
  CsvWriter csv(dir / "stability.csv",
                {"motion", "model", "stepping", "N", "dt_s", "gravity_number", "EI_Nm2", "outcome",
                 "max_energy_ratio", "final_energy_ratio", "steps", "retries", "cpu_s", "message"});
  for (const StabilityResult& r : study.results) {
    csv << std::string(stabilityMotionName(r.setup.motion)) << name(r.setup.model)
        << std::string(r.setup.adaptive ? "adaptive" : "fixed") << r.setup.elements << r.setup.dt
        << r.setup.gravityNumber << r.bendingStiffness << std::string(stabilityClassName(r.outcome))
        << r.maxEnergyRatio << r.finalEnergyRatio << r.steps << r.retries << r.cpuSeconds;
    csv.quoted(r.message.substr(0, 120));
    csv.endRow();
  }
}

void writeIntegrators(const IntegratorStudy& study, const std::filesystem::path& dir) {
  CsvWriter csv(dir / "integrators.csv", {"section", "integrator", "dt_s", "damped", "t_s", "value",
                                          "cpu_per_sim_s", "newton_iterations", "fallbacks"});
  for (const FrontPoint& p : study.front) {
    csv << std::string("front_rms_error_over_L") << std::string(integratorName(p.integrator))
        << p.dt << 0 << std::nan("") << p.error << p.cpuPerSecond << p.newtonIterations
        << p.fallbacks;
    csv.endRow();
  }
  for (const DecayPoint& p : study.decay) {
    csv << std::string("decay_rate_per_s") << std::string(integratorName(p.integrator)) << p.dt
        << (p.damped ? 1 : 0) << std::nan("") << p.rate << std::nan("") << 0 << 0;
    csv.endRow();
  }
  for (const EnergyTrace& trace : study.energy)
    for (std::size_t k = 0; k < trace.t.size(); ++k) {
      csv << std::string("swing_energy_fraction") << std::string(integratorName(trace.integrator))
          << study.options.energyStep << 0 << trace.t[k] << trace.energy[k] << std::nan("") << 0
          << 0;
      csv.endRow();
    }
}

void writeFits(const FitStudy& study, const std::filesystem::path& dir) {
  CsvWriter csv(dir / "fit_segments.csv", {"corpus", "stroke", "model", "tolerance_px", "status",
                                           "segments", "rms_px", "max_px", "length_px", "cpu_s"});
  for (const FitCount& f : study.fits) {
    csv << f.corpus << f.stroke << std::string(curveModelName(f.model)) << f.tolerance
        << std::string(fitStatusName(f.status)) << f.segments << f.rmsError << f.maxError
        << f.length << f.cpuSeconds;
    csv.endRow();
  }
}

void writeFig1(const Fig1Study& study, const std::filesystem::path& dir) {
  CsvWriter csv(dir / "fig1_curvature_jumps.csv",
                {"t_s", "model", "elements", "max_jump_times_L", "rms_jump_times_L"});
  for (const Fig1Track* t : {&study.arcs, &study.clothoids})
    for (std::size_t k = 0; k < t->times.size(); ++k) {
      csv << t->times[k] << name(t->rodModel) << t->segments << t->maxJump[k] << t->rmsJump[k];
      csv.endRow();
    }
}

void writeFront(const StudyResults& results, const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / "model_choice.json";
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  out << modelFrontJson(modelFront(results.swing, results.run.commandLine));
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace

void writeTables(const StudyResults& results, const std::filesystem::path& dir) {
  writeSwing(results.swing, dir);
  writeStatics(results.statics, dir);
  writeStability(results.stability, dir);
  writeIntegrators(results.integrators, dir);
  writeFits(results.fits, dir);
  writeFig1(results.fig1, dir);
  writeFront(results, dir);
}

}  // namespace sc::study
