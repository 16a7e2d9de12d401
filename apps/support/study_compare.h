#pragma once
// The whole comparison study behind `superclothoid compare` (issue 8): runs the swinging and
// static cantilevers, the stability maps and the fit counts, and writes every CSV, every chart
// (PNG and SVG), RESULTS.md and the model-choice table into one directory.

#include <filesystem>
#include <functional>
#include <string>

namespace sc::study {

struct CompareOptions {
  std::filesystem::path output;      // created if missing
  bool quick = false;                // reduced grids (tests, smoke runs): ~1 min
  int threads = 2;                   // independent runs in parallel; timings are per thread
  std::filesystem::path sketchDir;   // bundled sketches (skipped when missing)
  std::string commandLine;           // recorded in RESULTS.md
  std::function<void(const std::string&)> progress;  // may be empty
};

// Throws std::runtime_error when an output cannot be written.
void runCompare(const CompareOptions& options);

}  // namespace sc::study
