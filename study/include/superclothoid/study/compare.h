#pragma once
// The whole comparison study behind `superclothoid compare`: runs every section and writes
// every CSV, every chart (PNG and SVG), model_choice.json and RESULTS.md into one directory.

#include <filesystem>
#include <string>

#include "superclothoid/study/common.h"

namespace sc::study {
using namespace sc::geometry;
using namespace sc::physics;

struct CompareOptions {
  std::filesystem::path output;     // created if missing
  bool quick = false;               // reduced grids (quickStudyOptions): seconds
  int threads = 2;                  // independent runs in parallel; timings are per thread
  std::filesystem::path sketchDir;  // bundled sketches (skipped when missing)
  std::string commandLine;          // recorded in RESULTS.md and model_choice.json
  Progress progress;                // may be empty
};

// Throws std::invalid_argument for bad options, std::runtime_error when an output cannot be
// written.
void runCompare(const CompareOptions& options);

}  // namespace sc::study
