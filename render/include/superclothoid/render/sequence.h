#pragma once
// A trajectory to a folder of frames (frame_0001.png, ...), rendered in parallel, and the
// frames to a video through the ffmpeg command.

#include <filesystem>
#include <functional>
#include <string>

#include "superclothoid/render/render_options.h"
#include "superclothoid/render/trajectory.h"

namespace sc::render {
using namespace sc::geometry;

// Called from worker threads (serialised): frames finished so far, and the total.
using RenderProgress = std::function<void(int done, int total)>;

struct SequenceResult {
  int frames = 0;  // frames written
  int width = 0, height = 0;
  double fps = 0.0;      // of the written frames
  double seconds = 0.0;  // wall time
  std::filesystem::path firstFrame;
};

// Output times: with options.fps, t_i = i / fps for i = 0 .. floor(duration * fps) (frames
// interpolated); otherwise every recorded frame. Frame i (0-based) is frame_%04d of i + 1.
std::vector<double> outputTimes(const Trajectory& trajectory, const RenderOptions& options);
std::string frameFileName(int index, const std::string& extension);  // 0 -> frame_0001.ext

// Validates options; creates outputDir. Frames numbered after the last one written (left by
// an earlier, longer render) are removed, so a video never picks them up. InputError when the folder cannot be created or
// written, or the background is missing; other failures throw std::runtime_error.
SequenceResult renderSequence(const Trajectory& trajectory, const RenderOptions& options,
                              const std::filesystem::path& outputDir,
                              const RenderProgress& progress = {});

struct VideoStatus {
  bool ok = false;
  std::string message;  // what went wrong (ffmpeg missing, its exit code and last lines)
  explicit operator bool() const { return ok; }
};
// True when an `ffmpeg` executable is on PATH.
bool ffmpegAvailable();
// frames_dir/frame_%04d.png -> output (.mp4: H.264 yuv420p, even size; .gif: palette).
VideoStatus encodeVideo(const std::filesystem::path& framesDir, double fps,
                        const std::filesystem::path& output);

}  // namespace sc::render
