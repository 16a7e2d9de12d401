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
  int frames = 0;  // frames rendered
  int width = 0, height = 0;
  double fps = 0.0;                  // of the written frames
  double seconds = 0.0;              // wall time
  std::filesystem::path firstFrame;  // empty when no frame file was asked for
  std::filesystem::path video;       // the video written (options.video), else empty
  double videoSeconds = 0.0;         // wall time the encoder took after the last frame was rendered
};

// Output times: with options.fps, t_i = i / fps for i = 0 .. floor(duration * fps) (frames
// interpolated); otherwise every recorded frame. Frame i (0-based) is frame_%04d of i + 1.
std::vector<double> outputTimes(const Trajectory& trajectory, const RenderOptions& options);
std::string frameFileName(int index, const std::string& extension);  // 0 -> frame_0001.ext

// Validates options; creates outputDir. Every stale file of an earlier run in that folder is
// removed first: frames this run does not write (numbered past its last, or of a format it
// does not write) and temporary files (frame_*.tmp, *.mp4.tmp, *.gif.tmp, *.ffmpeg.log,
// *.json.partial) a killed run left behind. With options.video the frames are piped to the
// encoder as they are rendered and the video replaces options.video only when complete (a
// failed or killed encode leaves the previous one). InputError when the folder cannot be
// created or written, or the background is missing; other failures (the encoder's among them,
// with its exit code and last lines) throw std::runtime_error.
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
// frames_dir/frame_%04d.png -> output (.mp4: H.264 yuv420p, even size; .gif: palette),
// through a temporary file beside it and a rename.
VideoStatus encodeVideo(const std::filesystem::path& framesDir, double fps,
                        const std::filesystem::path& output, const std::string& ffmpeg = "ffmpeg");
// The temporary file a video is encoded to before the rename: "<output>.tmp".
std::filesystem::path videoTempFile(const std::filesystem::path& output);

}  // namespace sc::render
