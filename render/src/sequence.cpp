#include "superclothoid/render/sequence.h"

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "superclothoid/geometry/input_error.h"
#include "superclothoid/render/frame_renderer.h"

namespace sc::render {
using namespace sc::geometry;
namespace {

std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  return out + "'";
}

}  // namespace

std::vector<double> outputTimes(const Trajectory& trajectory, const RenderOptions& options) {
  std::vector<double> times;
  if (!options.fps) {
    for (const TrajectoryFrame& f : trajectory.frames) times.push_back(f.t);
    return times;
  }
  const double fps = *options.fps;
  const double start = trajectory.frames.front().t;
  constexpr double kRoundoff = 1e-9;  // duration * fps = 120.0000000001 still gives 121 frames
  const long count =
      static_cast<long>(std::floor((trajectory.duration() - start) * fps + kRoundoff)) + 1;
  for (long i = 0; i < std::max(1L, count); ++i) times.push_back(start + i / fps);
  return times;
}

std::string frameFileName(int index, const std::string& extension) {
  char name[64];
  std::snprintf(name, sizeof name, "frame_%04d.%s", index + 1, extension.c_str());
  return name;
}

SequenceResult renderSequence(const Trajectory& trajectory, const RenderOptions& options,
                              const std::filesystem::path& outputDir,
                              const RenderProgress& progress) {
  if (const std::string why = options.validate(); !why.empty())
    throw InputError("render options", "", why);
  const auto started = std::chrono::steady_clock::now();
  std::error_code ec;
  std::filesystem::create_directories(outputDir, ec);
  if (ec || !std::filesystem::is_directory(outputDir))
    throw InputError(
        outputDir.string(), "",
        "cannot create the output folder: " + (ec ? ec.message() : std::string("not a folder")));
  if (::access(outputDir.c_str(), W_OK | X_OK) != 0)
    throw InputError(outputDir.string(), "", "the output folder is not writable");

  std::shared_ptr<const Image> picture;
  if (options.background) picture = std::make_shared<Image>(readPng(*options.background));
  else if (trajectory.scene.background)
    picture = std::make_shared<Image>(readPng(*trajectory.scene.background));

  const CanvasMapping mapping = canvasMapping(trajectory, options);
  const std::vector<double> times = outputTimes(trajectory, options);
  const int total = static_cast<int>(times.size());
  unsigned threads = options.threads > 0 ? static_cast<unsigned>(options.threads)
                                         : std::max(1u, std::thread::hardware_concurrency());
  threads = std::min<unsigned>(threads, static_cast<unsigned>(total));

  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;  // progress and the first error
  int done = 0;
  std::exception_ptr error;
  auto worker = [&] {
    try {
      // One renderer per thread: OSMesa contexts are current per thread.
      std::unique_ptr<FrameRenderer> renderer;
      CairoRenderer cairo;
      if (options.png && options.backend != RenderBackend::Cairo)
        renderer = makeRenderer(options.backend);
      for (int i = next++; i < total && !failed; i = next++) {
        const TrajectoryFrame frame = trajectory.at(times[i]);
        const FrameDrawing drawing =
            buildFrameDrawing(trajectory, frame, mapping, options, picture);
        if (options.png && options.backend == RenderBackend::Cairo)
          cairo.renderPng(drawing, outputDir / frameFileName(i, "png"), options.pngCompression);
        else if (options.png)
          writePng(outputDir / frameFileName(i, "png"), renderer->render(drawing),
                   options.pngCompression);
        if (options.svg) cairo.renderSvg(drawing, outputDir / frameFileName(i, "svg"));
        if (options.pdf) cairo.renderPdf(drawing, outputDir / frameFileName(i, "pdf"));
        std::lock_guard<std::mutex> lock(mutex);
        ++done;
        if (progress) progress(done, total);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
      failed = true;
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  // Frames left over from an earlier, longer render into the same folder would otherwise be
  // picked up by ffmpeg's frame_%04d.png sequence: remove the run of numbers after ours.
  for (const char* ext : {"png", "svg", "pdf"})
    for (int i = total; std::filesystem::remove(outputDir / frameFileName(i, ext), ec); ++i) {
    }

  SequenceResult result;
  result.frames = total;
  result.width = mapping.width;
  result.height = mapping.height;
  result.fps = options.fps ? *options.fps : trajectory.scene.fps;
  result.firstFrame = outputDir / frameFileName(0, options.png   ? "png"
                                                   : options.svg ? "svg"
                                                                 : "pdf");
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

bool ffmpegAvailable() { return std::system("command -v ffmpeg >/dev/null 2>&1") == 0; }

VideoStatus encodeVideo(const std::filesystem::path& framesDir, double fps,
                        const std::filesystem::path& output) {
  VideoStatus status;
  if (!ffmpegAvailable()) {
    status.message = "ffmpeg is not installed (or not on PATH): cannot write " + output.string() +
                     "; the PNG frames are in " + framesDir.string() +
                     " (install ffmpeg, e.g. apt-get install ffmpeg)";
    return status;
  }
  if (!(fps > 0.0)) {
    status.message = "the frame rate must be > 0";
    return status;
  }
  if (!std::filesystem::exists(framesDir / frameFileName(0, "png"))) {
    status.message = "no frames to encode: " + (framesDir / frameFileName(0, "png")).string() +
                     " does not exist";
    return status;
  }
  const std::string ext = output.extension().string();
  const std::string input = shellQuote((framesDir / "frame_%04d.png").string());
  std::ostringstream cmd;
  cmd << "ffmpeg -y -loglevel error -framerate " << fps << " -i " << input << " ";
  if (ext == ".mp4" || ext == ".mov" || ext == ".mkv") {
    // H.264 in yuv420p (plays everywhere) needs even width and height: pad by one pixel.
    cmd << "-vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2:color=white' -c:v libx264 -pix_fmt yuv420p "
           "-preset veryfast -crf 20 -movflags +faststart ";
  } else if (ext == ".gif") {
    cmd << "-vf 'split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse=dither=bayer' ";
  } else {
    status.message = "unknown video format \"" + ext + "\" (expected .mp4 or .gif)";
    return status;
  }
  const std::filesystem::path log = output.string() + ".ffmpeg.log";
  cmd << shellQuote(output.string()) << " </dev/null 2>" << shellQuote(log.string());
  const int rc = std::system(cmd.str().c_str());
  std::string tail;
  {
    std::ifstream in(log);
    std::ostringstream s;
    s << in.rdbuf();
    tail = s.str();
    if (tail.size() > 600) tail = "..." + tail.substr(tail.size() - 600);
  }
  std::error_code ec;
  std::filesystem::remove(log, ec);
  const int code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  if (code != 0 || !std::filesystem::exists(output)) {
    status.message = "ffmpeg failed (exit code " + std::to_string(code) + ") writing " +
                     output.string() + (tail.empty() ? "" : ": " + tail);
    return status;
  }
  status.ok = true;
  status.message = "wrote " + output.string();
  return status;
}

}  // namespace sc::render
