// `superclothoid compare -o DIR [--quick]`: the command line of the comparison study (speed
// against accuracy of the three rod models, stability maps, clothoids against arcs), which
// lives in study/ (superclothoid/study/compare.h) and writes every chart (PNG and SVG), every
// CSV, model_choice.json and RESULTS.md into DIR.
#include <unistd.h>

#include <iostream>
#include <memory>

#include "command.h"
#include "superclothoid/study/compare.h"
#include "support/checks.h"

namespace sc::app {
using namespace sc::geometry;
using namespace sc::physics;
using namespace sc::study;
namespace {

struct CompareCliOptions {
  std::string output;
  bool quick = false;
  int threads = 2;
  std::string sketches = "samples/sketches";
};

int runCompareCommand(const CompareCliOptions& o, const std::string& commandLine) {
  study::CompareOptions options;
  options.output = o.output;
  options.quick = o.quick;
  options.threads = o.threads;
  options.sketchDir = o.sketches;
  options.commandLine = commandLine;
  const bool terminal = ::isatty(STDERR_FILENO) != 0;
  options.progress = [terminal](const std::string& line) {
    if (terminal) std::cerr << "compare: " << line << "\n";
  };
  study::runCompare(options);
  std::cout << (std::filesystem::path(o.output) / "RESULTS.md").string() << "\n";
  return kExitOk;
}

const CommandRegistration kCompare{
    "compare",
    "Comparison study: error vs N and CPU time for the three rod models, stability maps, "
    "segments of clothoid/arc/polyline fits; writes charts, CSV and RESULTS.md",
    80, [](CLI::App& sub) -> CommandRun {
      auto options = std::make_shared<CompareCliOptions>();
      sub.add_option("-o,--output", options->output, "Output directory (created)")->required();
      sub.add_flag("--quick", options->quick,
                   "Reduced grids (about a minute): for tests and smoke runs, not for publishing");
      sub.add_option("--threads,-j", options->threads,
                     "Independent runs in parallel (each timed on its own thread)")
          ->capture_default_str()
          ->check(numberIn(1, 64));
      sub.add_option("--sketches", options->sketches,
                     "Directory of bundled sketches (.json/.svg) for the fit counts")
          ->capture_default_str();
      return [options] {
        std::string line = "superclothoid compare -o " + options->output;
        if (options->quick) line += " --quick";
        return runCompareCommand(*options, line);
      };
    }};

}  // namespace
}  // namespace sc::app
