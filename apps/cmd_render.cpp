// `superclothoid render TRAJECTORY -o DIR`: a trajectory (as written by simulate) to PNG
// frames DIR/frame_0001.png ..., optionally SVG/PDF frames and a video through ffmpeg.
#include <unistd.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <mutex>

#include <nlohmann/json.hpp>

#include "command.h"
#include "superclothoid/geometry/input_error.h"
#include "superclothoid/io/trajectory_io.h"
#include "superclothoid/render/sequence.h"
#include "superclothoid/render/trajectory.h"
#include "support/checks.h"
#include "support/progress.h"

namespace sc::app {
using namespace sc::geometry;
using namespace sc::physics;
using namespace sc::render;
using namespace sc::io;
namespace {

struct RenderCommandOptions {
  std::string input;
  std::string outputDir;
  std::string backend = "cairo";
  double fps = 0.0;
  std::string video;
  bool svg = false;
  bool pdf = false;
  int width = 0;
  int height = 0;
  bool quiet = false;
  std::string overlays;
  std::string background;
  int threads = 0;
  bool noTaper = false;
};

int runRender(const RenderCommandOptions& o) {
  RenderOptions options;
  const auto backend = parseRenderBackend(o.backend);
  if (!backend)
    throw InputError("--backend", "", "unknown back end \"" + o.backend + "\" (cairo or gl)");
  options.backend = *backend;
  if (o.fps > 0.0) options.fps = o.fps;
  options.svg = o.svg;
  options.pdf = o.pdf;
  options.width = o.width;
  options.height = o.height;
  options.overlays = parseOverlays(o.overlays);
  if (!o.background.empty()) options.background = o.background;
  options.threads = o.threads;
  options.taper = !o.noTaper;
  if (const std::string why = options.validate(); !why.empty())
    throw InputError("render options", "", why);

  const Trajectory trajectory = io::readTrajectoryFile(o.input);
  ProgressBar bar("render", !o.quiet);
  const SequenceResult result = renderSequence(
      trajectory, options, o.outputDir, [&bar](int done, int total) { bar.update(done, total); });

  nlohmann::json summary = {{"frames", result.frames},
                            {"width", result.width},
                            {"height", result.height},
                            {"fps", result.fps},
                            {"backend", std::string(renderBackendName(options.backend))},
                            {"output", o.outputDir},
                            {"first_frame", result.firstFrame.string()},
                            {"seconds", result.seconds}};
  int code = kExitOk;
  if (!o.video.empty()) {
    const VideoStatus video = encodeVideo(o.outputDir, result.fps, o.video);
    if (video) {
      summary["video"] = o.video;
    } else {
      std::cerr << "superclothoid render: video: " << video.message << "\n";
      code = kExitFailure;
    }
  }
  std::cout << summary.dump(2) << "\n";
  return code;
}

const CommandRegistration kRender{
    "render", "Render a trajectory to PNG frames (Cairo or OpenGL), SVG/PDF frames and video", 40,
    [](CLI::App& sub) -> CommandRun {
      auto o = std::make_shared<RenderCommandOptions>();
      sub.add_option("trajectory", o->input, "Trajectory file (JSON, as written by simulate)")
          ->required();
      sub.add_option("-o,--output", o->outputDir, "Folder for frame_0001.png, ...")
          ->required()
          ->group("Output");
      sub.add_option("--video", o->video, "Also encode a video with ffmpeg (.mp4 or .gif)")
          ->group("Output");
      sub.add_flag("--svg", o->svg, "Also write vector frames frame_NNNN.svg")->group("Output");
      sub.add_flag("--pdf", o->pdf, "Also write vector frames frame_NNNN.pdf")->group("Output");
      sub.add_option("--fps", o->fps, "Output frame rate (default: the recorded frames)")
          ->check(positive())
          ->group("Output");
      sub.add_option("--backend", o->backend, "Renderer: cairo or gl (OpenGL via OSMesa)")
          ->capture_default_str()
          ->check(CLI::IsMember({"cairo", "gl"}))
          ->group("Drawing");
      sub.add_option("--width", o->width, "Canvas width in px (default: the sketch's)")
          ->check(numberIn(1, 16384))
          ->group("Drawing");
      sub.add_option("--height", o->height, "Canvas height in px (default: the sketch's)")
          ->check(numberIn(1, 16384))
          ->group("Drawing");
      sub.add_option("--overlay", o->overlays,
                     "Comma-separated overlays: nodes, comb, ghost, contacts (or all)")
          ->group("Drawing");
      sub.add_option("--background", o->background,
                     "PNG under the rods, scaled to the canvas (default: the scene's)")
          ->group("Drawing");
      sub.add_flag("--no-taper", o->noTaper, "Draw rods at a uniform width")->group("Drawing");
      sub.add_option("--threads", o->threads, "Worker threads (0: all cores)")
          ->capture_default_str()
          ->check(nonNegative())
          ->group("Run");
      sub.add_flag("--quiet,-q", o->quiet, "No progress bar")->group("Run");
      return [o] { return runRender(*o); };
    }};

}  // namespace
}  // namespace sc::app
