// `superclothoid animate SKETCH|SCENE -o DIR`: the whole pipeline (fit -> rods -> inverse
// statics -> simulate -> render -> video). Prints one line per stage on stdout.
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>

#include "command.h"
#include "superclothoid/pipeline/animate.h"
#include "support/checks.h"
#include "support/progress.h"

namespace sc::app {
using namespace sc::geometry;
using namespace sc::physics;
using namespace sc::render;
using namespace sc::pipeline;
namespace {

using pipeline::AnimateOptions;
using pipeline::AnimateResult;
using pipeline::StageReport;

struct AnimateCommandOptions {
  AnimateOptions pipeline;
  double duration = 0.0;
  double fps = 0.0;
  bool noGust = false;
  bool noVideo = false;
  bool noFrames = false;
  bool quiet = false;
  bool verbose = false;
  std::string integrator;  // "" = the scene's
};

int runAnimateCommand(AnimateCommandOptions& o) {
  if (o.duration > 0) o.pipeline.duration = o.duration;
  if (o.fps > 0) o.pipeline.fps = o.fps;
  o.pipeline.gust = !o.noGust;
  o.pipeline.video = !o.noVideo;
  o.pipeline.frames = !o.noFrames;
  if (!o.integrator.empty()) o.pipeline.integrator = *parseIntegrator(o.integrator);
  ProgressBar simulateBar("simulate", !o.quiet);
  o.pipeline.simulateProgress = [&](double t, double duration) {
    simulateBar.update(static_cast<int>(std::lround(1000.0 * t / duration)), 1000);
  };
  ProgressBar bar("render", !o.quiet);
  const AnimateResult result = pipeline::runAnimate(
      o.pipeline,
      [&](const StageReport& stage) {
        std::cout << std::left << std::setw(9) << stage.stage << std::right << std::fixed
                  << std::setprecision(3) << std::setw(8) << stage.seconds << " s  "
                  << stage.summary << std::defaultfloat << std::endl;
      },
      [&](int done, int total) {
        simulateBar.finish();
        bar.update(done, total);
      });
  for (const std::string& note : result.notes) std::cout << "note: " << note << "\n";
  if (o.verbose)
    for (const std::string& line : result.details) std::cout << "detail: " << line << "\n";
  double total = 0.0;
  for (const StageReport& s : result.stages) total += s.seconds;
  std::cout << "total    " << std::fixed << std::setprecision(3) << std::setw(8) << total << " s  "
            << result.frames << " frames in " << o.pipeline.outputDir.string()
            << (result.video.empty() ? "" : ", video " + result.video.string()) << "\n";
  if (!result.complete) {
    simulateBar.finish();
    std::cerr << "superclothoid animate: " << o.pipeline.input.string()
              << ": the run is incomplete: " << result.stopped << " (the " << result.frames
              << " frames it reached are in " << o.pipeline.outputDir.string()
              << ", marked by INCOMPLETE)\n";
    return kExitFailure;
  }
  return kExitOk;
}

const CommandRegistration kAnimate{
    "animate", "The whole pipeline: a sketch (SVG/JSON) or scene becomes frames and a video", 50,
    [](CLI::App& sub) -> CommandRun {
      auto o = std::make_shared<AnimateCommandOptions>();
      sub.add_option("input", o->pipeline.input,
                     "Sketch (.svg, .json), scene (.json), or photograph (.png, .jpg) with --trace")
          ->required()
          ->check(CLI::ExistingFile);
      sub.add_option("-o,--output", o->pipeline.outputDir, "Output folder (frames, video)")
          ->required();
      sub.add_option("--trace", o->pipeline.trace,
                     "With a photograph as input: the SVG of the strokes traced over it")
          ->check(CLI::ExistingFile);
      sub.add_option("--tolerance", o->pipeline.tolerance, "Fit tolerance, px")
          ->capture_default_str()
          ->check(positive())
          ->group("Fit");
      sub.add_option("--accuracy", o->pipeline.accuracy,
                     "Target RMS error / L: picks the cheapest model and element count that "
                     "meets it on the measured front (docs/results/RESULTS.md)")
          ->check(positive())
          ->group("Fit");
      sub.add_option("--duration", o->duration, "Simulated seconds (default: scene, 4)")
          ->check(numberIn(0.0, limits::kMaxDuration, true))
          ->group("Simulation");
      sub.add_option("--fps", o->fps, "Frames per second (default: scene, 30)")
          ->check(numberIn(0.0, limits::kMaxFrameRate, true))
          ->group("Simulation");
      sub.add_flag("--no-gust", o->noGust, "No default gust for bare sketches")
          ->group("Simulation");
      sub.add_option("--gust", o->pipeline.gustStrength, "Gust strength, x weight per length")
          ->capture_default_str()
          ->check(nonNegative())
          ->group("Simulation");
      sub.add_flag("--strict", o->pipeline.strict,
                   "Stop when a material cannot hold the drawing, instead of raising EI")
          ->group("Simulation");
      sub.add_option("--safety", o->pipeline.safety, "EI = safety x threshold when raised")
          ->capture_default_str()
          ->check(numberIn(1.0001, 1000.0))
          ->group("Simulation");
      sub.add_option("--samples", o->pipeline.samples,
                     "Points per rod per frame in trajectory.json")
          ->capture_default_str()
          ->check(numberIn(2, 100000))
          ->group("Simulation");
      sub.add_option("--backend", o->pipeline.backend, "cairo or gl")
          ->capture_default_str()
          ->check(CLI::IsMember({"cairo", "gl"}))
          ->group("Render");
      sub.add_option("--width", o->pipeline.width,
                     "Canvas width, px (default: a drawing's long side 1280 px)")
          ->check(numberIn(1, physics::RunLimits{}.imageSide))
          ->group("Render");
      sub.add_option("--height", o->pipeline.height, "Canvas height, px")
          ->check(numberIn(1, physics::RunLimits{}.imageSide))
          ->group("Render");
      sub.add_flag("--no-video", o->noVideo, "Frames only, no animation.mp4")->group("Render");
      sub.add_flag("--no-frames", o->noFrames,
                   "animation.mp4 only, no frame_NNNN.png (encoded from memory either way)")
          ->group("Render");
      sub.add_flag("--quiet,-q", o->quiet, "No progress bar")->group("Render");
      sub.add_option("--world-height", o->pipeline.worldHeight,
                     "Height of the drawing's page in the world, m (default 0.5)")
          ->check(numberIn(0.0, limits::kMaxCoordinate, true))
          ->group("Simulation");
      sub.add_flag("--verbose,-v", o->verbose, "Also print the exact numbers behind the notes");
      sub.add_option("--integrator", o->integrator,
                     "Override the scene's integrator: implicit-midpoint (the default) or "
                     "semi-implicit")
          ->check(CLI::IsMember({"implicit-midpoint", "midpoint", "semi-implicit"}))
          ->group("Simulation");
      addRunLimitOptions(sub, o->pipeline.limits, o->pipeline.timeLimit);
      return [o] { return runAnimateCommand(*o); };
    }};

}  // namespace
}  // namespace sc::app
