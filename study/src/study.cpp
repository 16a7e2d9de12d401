#include "superclothoid/study/study.h"

namespace sc::study {
using namespace sc::geometry;
using namespace sc::fitting;
using namespace sc::physics;

StudyOptions fullStudyOptions(const std::filesystem::path& sketchDir, int threads) {
  StudyOptions o;  // the defaults are the published grids
  o.fits.sketchDir = sketchDir;
  o.fig1.sketchDir = sketchDir;
  o.swing.threads = o.statics.threads = o.stability.threads = o.integrators.threads =
      o.fits.threads = o.fig1.threads = threads;
  return o;
}

StudyOptions quickStudyOptions(int threads) {
  StudyOptions o = fullStudyOptions({}, threads);
  o.swing.elements = {1, 2, 4, 8};
  o.swing.referenceElements = 24;
  o.swing.referenceCheckElements = 16;
  o.swing.scenario.duration = 0.5;
  o.swing.repeatsBelow = 1;
  o.statics.elements = o.swing.elements;
  o.statics.referenceElements = o.swing.referenceElements;
  o.statics.referenceCheckElements = o.swing.referenceCheckElements;
  o.statics.scenario = o.swing.scenario;
  o.stability.steps = {1e-3, 1e-2, 5e-2};
  o.stability.gravityNumbers = {10.0, 0.1};
  o.stability.elements = 4;
  o.stability.duration = 0.5;
  o.stability.cpuBudget = 1.0;
  o.integrators.steps = {1e-3, 1.0 / 60, 0.05};
  o.integrators.duration = 0.5;
  o.integrators.repeats = 1;
  o.integrators.energyDuration = 1.0;
  o.integrators.decayDuration = 2.5;
  o.fits.tolerances = {1.0};
  o.fits.maxSegments = 24;
  o.fits.includeBundled = false;
  o.fits.maxStrokes = 3;
  o.fig1.simulation.duration = 0.3;
  return o;
}

StudyResults runStudy(const StudyOptions& options, const Progress& progress) {
  StudyResults results;
  results.swing = runSwingStudy(options.swing, progress);
  results.statics = runStaticsStudy(options.statics, progress);
  results.stability = runStabilityStudy(options.stability, progress);
  results.integrators = runIntegratorStudy(options.integrators, progress);
  results.fits = runFitStudy(options.fits, progress);
  results.fig1 = runFig1Study(options.fig1, progress);
  return results;
}

}  // namespace sc::study
