// `superclothoid simulate SCENE.json -o trajectory.json`: simulate a scene (docs/FORMATS.md)
// and write the trajectory (frames of sampled rod points, q and energies).
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

#include "command.h"
#include "superclothoid/geometry/json_view.h"
#include "superclothoid/io/scene_io.h"
#include "superclothoid/io/trajectory_io.h"
#include "superclothoid/physics/scene.h"
#include "superclothoid/pipeline/animate.h"
#include "support/checks.h"
#include "support/progress.h"

namespace sc::app {
using namespace sc::geometry;
using namespace sc::physics;
using namespace sc::render;
using namespace sc::io;
using namespace sc::pipeline;
namespace {

struct SimulateOptions {
  std::string scene;
  std::string output = "trajectory.json";
  std::optional<double> duration;
  std::optional<double> dt;
  std::optional<double> fps;
  std::string integrator;  // "" = the scene's
  std::size_t samples = 32;
  bool quiet = false;
  RunLimits limits;
  double timeLimit = 0.0;  // s, 0 = none
};

int runSimulate(const SimulateOptions& options) {
  SceneDef scene = io::loadScene(options.scene);
  if (options.duration) scene.duration = *options.duration;
  if (options.dt) scene.dt = *options.dt;
  if (options.fps) scene.fps = *options.fps;
  if (!options.integrator.empty()) scene.integrator = *parseIntegrator(options.integrator);
  TrajectoryOptions trajectoryOptions;
  trajectoryOptions.samples = options.samples;
  trajectoryOptions.limits = options.limits;
  trajectoryOptions.timeLimit = options.timeLimit;
  trajectoryOptions.keepPartial = true;
  ProgressBar bar("simulate", !options.quiet);
  trajectoryOptions.progress = [&](double t, double duration) {
    bar.update(static_cast<int>(std::lround(1000.0 * t / duration)), 1000);
  };
  const SimulationRecord record = simulateScene(scene, trajectoryOptions);
  const Trajectory trajectory =
      pipeline::trajectoryOf(scene, record, std::filesystem::path(options.scene).parent_path());
  // The photo's files are named relative to the trajectory's folder (docs/FORMATS.md).
  std::filesystem::path outputDir = std::filesystem::path(options.output).parent_path();
  if (outputDir.empty()) outputDir = ".";
  writeFileAtomically(options.output,
                      io::trajectoryToJson(trajectory, record, outputDir).dump() + "\n");
  if (!options.quiet) {
    bar.finish();
    std::cerr << "simulated " << scene.rods.size() << " rod(s), " << scene.duration
              << " s: " << record.stats.steps << " steps, " << record.stats.retries << " retries, "
              << record.stats.cpuSeconds << " s cpu, " << record.frames.size() << " frames -> "
              << options.output << "\n";
    for (const std::string& note : record.notes) std::cerr << "note: " << note << "\n";
  }
  if (!record.complete) {
    std::cerr << "superclothoid simulate: " << options.scene
              << ": the run is incomplete: " << record.stopped << " (" << options.output
              << " holds the " << record.frames.size()
              << " frames recorded, marked \"complete\": false)\n";
    return kExitFailure;
  }
  return kExitOk;
}

const CommandRegistration kSimulate{
    "simulate", "Simulate a scene of elastic rods and write the trajectory (JSON)", 20,
    [](CLI::App& sub) -> CommandRun {
      auto options = std::make_shared<SimulateOptions>();
      sub.add_option("scene", options->scene, "Scene file (JSON)")->required();
      sub.add_option("-o,--output", options->output, "Trajectory file to write (JSON)")
          ->capture_default_str();
      sub.add_option("--duration", options->duration, "Override the scene duration (s)")
          ->check(numberIn(0.0, limits::kMaxDuration, true));
      sub.add_option("--dt", options->dt, "Override the nominal time step (s)")
          ->check(numberIn(limits::kMinStep, limits::kMaxStep));
      sub.add_option("--fps", options->fps, "Override the output frame rate (frames/s)")
          ->check(numberIn(0.0, limits::kMaxFrameRate, true));
      sub.add_option("--integrator", options->integrator,
                     "Override the scene's integrator: implicit-midpoint (the default) or "
                     "semi-implicit")
          ->check(CLI::IsMember({"implicit-midpoint", "midpoint", "semi-implicit"}));
      sub.add_option("--samples,-k", options->samples, "Points per rod per frame")
          ->capture_default_str()
          ->check(numberIn(2, 100000));
      sub.add_flag("--quiet,-q", options->quiet, "Do not print the summary");
      addRunLimitOptions(sub, options->limits, options->timeLimit);
      return [options] { return runSimulate(*options); };
    }};

}  // namespace
}  // namespace sc::app
