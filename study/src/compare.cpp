#include "superclothoid/study/compare.h"

#include <chrono>
#include <ctime>

#include "superclothoid/study/charts.h"
#include "superclothoid/study/format.h"
#include "superclothoid/study/report.h"
#include "superclothoid/study/study.h"
#include "superclothoid/study/tables.h"

namespace sc::study {
using namespace sc::geometry;
using namespace sc::fitting;
using namespace sc::physics;

void runCompare(const CompareOptions& options) {
  const auto wallStart = std::chrono::steady_clock::now();
  const double processCpuStart = double(std::clock()) / CLOCKS_PER_SEC;
  auto say = [&](const std::string& s) {
    if (options.progress) options.progress(s);
  };
  std::filesystem::create_directories(options.output);
  const StudyOptions plan = options.quick ? quickStudyOptions(options.threads)
                                          : fullStudyOptions(options.sketchDir, options.threads);
  StudyResults results = runStudy(plan, options.progress);
  results.run.commandLine = options.commandLine;
  results.run.quick = options.quick;
  results.run.threads = options.threads;

  say("tables and charts");
  writeTables(results, options.output);
  writeCharts(results, options.output);

  say("RESULTS.md");
  results.run.wallSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
  results.run.cpuSeconds = double(std::clock()) / CLOCKS_PER_SEC - processCpuStart;
  writeResults(results, options.output);
  say("done in " + fixed(results.run.wallSeconds, 0) + " s");
}

}  // namespace sc::study
