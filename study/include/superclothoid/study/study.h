#pragma once
// The whole comparison study as data: the options of every section's runner, the grids of
// the published run and of `compare --quick`, and the results of one run.
//
//   StudyOptions options = quickStudyOptions(2);
//   StudyResults results = runStudy(options);   // numbers only: no files, no prose
//   std::string markdown = renderResults(results);  // report.h

#include <filesystem>
#include <string>

#include "superclothoid/study/common.h"
#include "superclothoid/study/fig1.h"
#include "superclothoid/study/fits.h"
#include "superclothoid/study/integrators.h"
#include "superclothoid/study/stability.h"
#include "superclothoid/study/statics.h"
#include "superclothoid/study/swing.h"

namespace sc::study {
using namespace sc::geometry;
using namespace sc::fitting;
using namespace sc::physics;

struct StudyOptions {
  SwingStudyOptions swing;
  StaticsStudyOptions statics;
  StabilityStudyOptions stability;
  IntegratorStudyOptions integrators;
  FitStudyOptions fits;
  Fig1StudyOptions fig1;
};

// The published grids (docs/results): sketches for the fit counts and the Fig. 1 stroke from
// sketchDir; `threads` independent runs in parallel.
StudyOptions fullStudyOptions(const std::filesystem::path& sketchDir, int threads);
// Reduced grids for tests and smoke runs (N = 1, 2, 4, 8, 0.5 s swings, three steps and two
// stiffnesses, three synthetic strokes): seconds, not the published numbers.
StudyOptions quickStudyOptions(int threads);

// How the run was made, as RESULTS.md reports it.
struct RunInfo {
  std::string commandLine;  // e.g. "superclothoid compare -o docs/results"
  bool quick = false;       // the reduced grids
  int threads = 2;
  double wallSeconds = 0.0;  // of the whole command
  double cpuSeconds = 0.0;   // process CPU of the whole command
};

struct StudyResults {
  RunInfo run;
  SwingStudy swing;
  StaticsStudy statics;
  StabilityStudy stability;
  IntegratorStudy integrators;
  FitStudy fits;
  Fig1Study fig1;
};

// Every runner in turn (swing, statics, stability, integrators, fits, Fig. 1); `run` is left default.
StudyResults runStudy(const StudyOptions& options, const Progress& progress = {});

}  // namespace sc::study
