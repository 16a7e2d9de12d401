#include "superclothoid/render/sequence.h"

#include <fcntl.h>
#include <pthread.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <exception>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "superclothoid/geometry/input_error.h"
#include "superclothoid/render/frame_renderer.h"
#include "superclothoid/render/photo.h"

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

namespace {

bool littleEndian() {
  const std::uint32_t one = 1;
  return *reinterpret_cast<const unsigned char*>(&one) == 1;
}

// The tail of an encoder's log, for messages.
std::string logTail(const std::filesystem::path& log) {
  std::ifstream in(log);
  std::ostringstream s;
  s << in.rdbuf();
  std::string tail = s.str();
  while (!tail.empty() && (tail.back() == '\n' || tail.back() == ' ')) tail.pop_back();
  if (tail.size() > 600) tail = "..." + tail.substr(tail.size() - 600);
  return tail;
}

// An H.264 container (the frames go to the encoder as yuv420p).
bool isH264(const std::filesystem::path& output) {
  const std::string ext = output.extension().string();
  return ext == ".mp4" || ext == ".mov" || ext == ".mkv";
}

// The output options of ffmpeg for a video file, or "" for an unknown extension.
std::string encoderOutputOptions(const std::filesystem::path& output) {
  const std::string ext = output.extension().string();
  if (isH264(output)) {
    // H.264 in yuv420p (plays everywhere) needs even width and height: pad by one pixel.
    // The frames come as yuv420p of even size (toYuv420: BT.709, limited range, tagged so).
    // x264's fastest preset, tuned for flat areas and sharp edges (line art, a photo's still
    // background): 4x less encoder CPU than veryfast at CRF 20, with a higher PSNR against the
    // frames (62 against 53 dB on the flowers demo) and files ~5x larger (docs/PERFORMANCE.md).
    return std::string(
               "-c:v libx264 -pix_fmt yuv420p -preset ultrafast -tune animation -crf 20 "
               "-colorspace bt709 -color_primaries bt709 -color_trc bt709 -color_range tv ") +
           (ext == ".mp4"   ? "-movflags +faststart -f mp4 "
            : ext == ".mov" ? "-f mov "
                            : "-f matroska ");
  }
  if (ext == ".gif")
    return "-vf 'split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse=dither=bayer' "
           "-f gif ";
  return "";
}

// Removes what an earlier run left in `dir` that this one will not overwrite: frames past
// `total` or of formats not written now, and temporary files (a killed run's).
void removeStale(const std::filesystem::path& dir, int total, const RenderOptions& options) {
  std::error_code ec;
  std::vector<std::filesystem::path> stale;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    auto endsWith = [&](const char* suffix) { return name.ends_with(suffix); };
    if (endsWith(".mp4.tmp") || endsWith(".mov.tmp") || endsWith(".mkv.tmp") ||
        endsWith(".gif.tmp") || endsWith(".ffmpeg.log") || endsWith(".json.partial") ||
        (name.starts_with("frame_") && endsWith(".tmp"))) {
      stale.push_back(it->path());
      continue;
    }
    // frame_NNNN.ext: four or more digits.
    if (!name.starts_with("frame_")) continue;
    const std::size_t dot = name.find('.', 6);
    if (dot == std::string::npos || dot < 10) continue;
    const std::string digits = name.substr(6, dot - 6);
    if (!std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
      continue;
    const std::string ext = name.substr(dot + 1);
    const bool written = (ext == "png" && options.png) || (ext == "svg" && options.svg) ||
                         (ext == "pdf" && options.pdf);
    if (ext != "png" && ext != "svg" && ext != "pdf") continue;
    const long number = digits.size() > 9 ? std::numeric_limits<long>::max() : std::stol(digits);
    if (!written || number > total || number < 1) stale.push_back(it->path());
  }
  for (const std::filesystem::path& p : stale) std::filesystem::remove(p, ec);
}

// Frames to the encoder in order, from whichever worker finishes them: a reorder buffer with
// a bounded window (workers wait when they run too far ahead), written by one thread.
class VideoPipe {
 public:
  // Frames of width x height px: for H.264 as toYuv420 makes them (the sides rounded up to
  // even), else 4-byte pixels (BGRA from Cairo's surface, `bgra`, or RGBA from GL).
  VideoPipe(const RenderOptions& options, const std::filesystem::path& output, int width,
            int height, double fps, bool bgra)
      : output_(output),
        temp_(videoTempFile(output)),
        log_(output.string() + ".ffmpeg.log"),
        yuv_(isH264(output)) {
    std::ostringstream cmd;
    cmd << shellQuote(options.ffmpeg) << " -y -loglevel error -f rawvideo -pix_fmt ";
    if (yuv_) cmd << "yuv420p -s " << width + (width & 1) << "x" << height + (height & 1);
    else
      cmd << (bgra ? (littleEndian() ? "bgra" : "argb") : "rgba") << " -s " << width << "x"
          << height;
    cmd << " -framerate " << fps << " -i - " << encoderOutputOptions(output)
        << shellQuote(temp_.string()) << " 2>" << shellQuote(log_.string());
    // The encoder's stdin is our pipe; a broken pipe (the encoder died) must be an error
    // here, not a SIGPIPE that kills the process: blocked in the writer thread only.
    pipe_ = ::popen(cmd.str().c_str(), "w");
    if (!pipe_)
      throw std::runtime_error("cannot start " + options.ffmpeg + " for " + output.string());
#ifdef F_SETPIPE_SZ
    // A pipe as large as a frame, else as the system allows (/proc/sys/fs/pipe-max-size, 1 MiB
    // by default): the default 64 KiB took a 1.7 MB frame in 27 writes, each a switch between
    // the writer and the encoder (docs/performance/render.md). Best effort: a smaller pipe only
    // costs time.
    const std::size_t frameBytes =
        yuv_ ? static_cast<std::size_t>(width + (width & 1)) * (height + (height & 1)) * 3 / 2
             : static_cast<std::size_t>(width) * height * 4;
    const int fd = ::fileno(pipe_);
    if (::fcntl(fd, F_SETPIPE_SZ, static_cast<int>(std::min<std::size_t>(frameBytes, 1 << 26))) < 0)
      ::fcntl(fd, F_SETPIPE_SZ, 1 << 20);
#endif
    writer_ = std::thread([this] { writeLoop(); });
  }
  // Whether frames are pushed as yuv420p (toYuv420) rather than 4-byte pixels.
  bool yuv() const { return yuv_; }
  // A frame buffer written before (its size kept, so that filling it neither allocates nor
  // clears), or an empty one.
  std::vector<std::uint8_t> take() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (spare_.empty()) return {};
    std::vector<std::uint8_t> buffer = std::move(spare_.back());
    spare_.pop_back();
    return buffer;
  }
  VideoPipe(const VideoPipe&) = delete;
  VideoPipe& operator=(const VideoPipe&) = delete;
  ~VideoPipe() {
    if (writer_.joinable()) finish(false);
  }

  // Blocks while `index` is more than kWindow frames ahead of the encoder.
  void waitForTurn(int index) {
    std::unique_lock<std::mutex> lock(mutex_);
    room_.wait(lock, [&] { return index < written_ + kWindow || failed_ || closing_; });
  }
  void push(int index, std::vector<std::uint8_t> pixels) {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_.emplace(index, std::move(pixels));
    ready_.notify_all();
  }
  bool failed() {
    std::lock_guard<std::mutex> lock(mutex_);
    return failed_;
  }
  // Closes the pipe, waits for the encoder; on success renames the temporary file onto the
  // output. Throws std::runtime_error naming the encoder's exit code and last lines.
  void finish(bool commit) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closing_ = true;
      if (!commit) expected_ = written_;
      ready_.notify_all();
      room_.notify_all();
    }
    writer_.join();
    const int rc = ::pclose(pipe_);
    pipe_ = nullptr;
    const int code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    const std::string tail = logTail(log_);
    std::error_code ec;
    std::filesystem::remove(log_, ec);
    if (!commit) {
      std::filesystem::remove(temp_, ec);
      return;
    }
    if (failed_ || code != 0 || !std::filesystem::is_regular_file(temp_, ec)) {
      std::filesystem::remove(temp_, ec);
      throw std::runtime_error("video: the encoder failed (exit code " + std::to_string(code) +
                               ") writing " + output_.string() + (tail.empty() ? "" : ": " + tail) +
                               "; the previous video, if any, is left as it was");
    }
    std::filesystem::rename(temp_, output_, ec);
    if (ec) {
      std::filesystem::remove(temp_, ec);
      throw std::runtime_error("video: cannot rename the encoded file onto " + output_.string());
    }
  }
  void expect(int frames) {
    std::lock_guard<std::mutex> lock(mutex_);
    expected_ = frames;
  }
  // Stops waiting for frames that will not come (a worker failed).
  void abort() {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
    expected_ = written_;
    ready_.notify_all();
    room_.notify_all();
  }

 private:
  static constexpr int kWindow = 8;  // frames held at most ahead of the encoder (memory)

  void writeLoop() {
    sigset_t block, old;
    sigemptyset(&block);
    sigaddset(&block, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &block, &old);
    const int fd = ::fileno(pipe_);
    for (;;) {
      std::vector<std::uint8_t> pixels;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        ready_.wait(lock, [&] {
          return pending_.count(written_) || (closing_ && written_ >= expected_) || failed_;
        });
        if (failed_ || !pending_.count(written_)) break;
        pixels = std::move(pending_[written_]);
        pending_.erase(written_);
      }
      std::size_t off = 0;
      bool ok = true;
      while (off < pixels.size()) {
        const ssize_t n = ::write(fd, pixels.data() + off, pixels.size() - off);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
          ok = false;
          break;
        }
        off += static_cast<std::size_t>(n);
      }
      std::lock_guard<std::mutex> lock(mutex_);
      if (!ok) {
        failed_ = true;
        room_.notify_all();
        break;
      }
      ++written_;
      spare_.push_back(std::move(pixels));
      room_.notify_all();
    }
    // A SIGPIPE raised by a write above is pending on this thread: take it before unblocking.
    const timespec zero{0, 0};
    while (sigtimedwait(&block, nullptr, &zero) > 0) {
    }
    pthread_sigmask(SIG_SETMASK, &old, nullptr);
  }

  std::filesystem::path output_, temp_, log_;
  bool yuv_ = false;
  FILE* pipe_ = nullptr;
  std::thread writer_;
  std::mutex mutex_;
  std::condition_variable ready_, room_;
  std::map<int, std::vector<std::uint8_t>> pending_;
  std::vector<std::vector<std::uint8_t>> spare_;  // written buffers, for take()
  int written_ = 0;
  int expected_ = std::numeric_limits<int>::max();
  bool failed_ = false, closing_ = false;
};

}  // namespace

std::filesystem::path videoTempFile(const std::filesystem::path& output) {
  return output.string() + ".tmp";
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
  // A photo with moving parts: its filled background replaces the picture (photo.h).
  std::shared_ptr<const PreparedPhoto> photo;
  if (trajectory.scene.photo)
    photo = preparePhoto(*trajectory.scene.photo, trajectory, trajectory.frames.front(), mapping);
  const std::vector<double> times = outputTimes(trajectory, options);
  const int total = static_cast<int>(times.size());
  removeStale(outputDir, total, options);
  unsigned threads = options.threads > 0 ? static_cast<unsigned>(options.threads)
                                         : std::max(1u, std::thread::hardware_concurrency());
  threads = std::min<unsigned>(threads, static_cast<unsigned>(total));
  const double fps = options.fps ? *options.fps : trajectory.scene.fps;

  std::unique_ptr<VideoPipe> video;
  if (options.video)
    video = std::make_unique<VideoPipe>(options, *options.video, mapping.width, mapping.height, fps,
                                        options.backend == RenderBackend::Cairo);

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
      const bool raster = options.png || video;
      if (raster && options.backend != RenderBackend::Cairo)
        renderer = makeRenderer(options.backend);
      for (int i = next++; i < total && !failed; i = next++) {
        if (video) {
          video->waitForTurn(i);
          if (video->failed()) break;
        }
        const TrajectoryFrame frame = trajectory.at(times[i]);
        FrameDrawing drawing = buildFrameDrawing(trajectory, frame, mapping, options, picture);
        if (photo) {
          drawing.picture = photo->background;
          drawing.pictureMin = photo->canvasMin;
          drawing.pictureMax = photo->canvasMax;
          addPhotoMeshes(drawing, *photo, frame, mapping);
        }
        const std::filesystem::path png = outputDir / frameFileName(i, "png");
        std::vector<std::uint8_t> pixels = video ? video->take() : std::vector<std::uint8_t>();
        if (options.backend == RenderBackend::Cairo) {
          if (raster)
            cairo.renderTo(drawing, options.png ? &png : nullptr, options.pngCompression,
                           video ? &pixels : nullptr, video && video->yuv());
        } else if (raster) {
          Image image = renderer->render(drawing);
          if (options.png) writePng(png, image, options.pngCompression);
          if (video && video->yuv())
            toYuv420(image.rgba.data(), 4 * image.width, image.width, image.height, {}, pixels);
          else if (video) pixels = std::move(image.rgba);
        }
        if (video) video->push(i, std::move(pixels));
        if (options.svg) cairo.renderSvg(drawing, outputDir / frameFileName(i, "svg"));
        if (options.pdf) cairo.renderPdf(drawing, outputDir / frameFileName(i, "pdf"));
        std::lock_guard<std::mutex> lock(mutex);
        ++done;
        if (progress) progress(done, total);
      }
    } catch (...) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
      if (video) video->abort();  // workers waiting for their turn must not wait for this frame
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (error) {
    if (video) video->finish(false);
    std::rethrow_exception(error);
  }

  SequenceResult result;
  if (video) {
    const auto tail = std::chrono::steady_clock::now();  // encoding left after the last frame
    video->expect(total);
    video->finish(true);  // throws when the encoder failed; the previous video stays
    result.video = *options.video;
    result.videoSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - tail).count();
  }
  result.frames = total;
  result.width = mapping.width;
  result.height = mapping.height;
  result.fps = fps;
  if (options.png || options.svg || options.pdf)
    result.firstFrame = outputDir / frameFileName(0, options.png   ? "png"
                                                     : options.svg ? "svg"
                                                                   : "pdf");
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

bool ffmpegAvailable() { return std::system("command -v ffmpeg >/dev/null 2>&1") == 0; }

VideoStatus encodeVideo(const std::filesystem::path& framesDir, double fps,
                        const std::filesystem::path& output, const std::string& ffmpeg) {
  VideoStatus status;
  if (ffmpeg == "ffmpeg" && !ffmpegAvailable()) {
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
  std::string outputOptions = encoderOutputOptions(output);
  // From PNG files: padded to even sides with white, converted to BT.709 limited range as the
  // piped frames are (toYuv420), so that the tags the options write are true.
  if (isH264(output))
    outputOptions =
        "-vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2:color=white,"
        "scale=out_color_matrix=bt709:out_range=tv' " +
        outputOptions;
  if (outputOptions.empty()) {
    status.message =
        "unknown video format \"" + output.extension().string() + "\" (expected .mp4 or .gif)";
    return status;
  }
  const std::string input = shellQuote((framesDir / "frame_%04d.png").string());
  const std::filesystem::path temp = videoTempFile(output);
  const std::filesystem::path log = output.string() + ".ffmpeg.log";
  std::ostringstream cmd;
  cmd << shellQuote(ffmpeg) << " -y -loglevel error -framerate " << fps << " -i " << input << " "
      << outputOptions << shellQuote(temp.string()) << " </dev/null 2>" << shellQuote(log.string());
  const int rc = std::system(cmd.str().c_str());
  const std::string tail = logTail(log);
  std::error_code ec;
  std::filesystem::remove(log, ec);
  const int code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  if (code != 0 || !std::filesystem::is_regular_file(temp, ec)) {
    std::filesystem::remove(temp, ec);
    status.message = "ffmpeg failed (exit code " + std::to_string(code) + ") writing " +
                     output.string() + (tail.empty() ? "" : ": " + tail);
    return status;
  }
  std::filesystem::rename(temp, output, ec);
  if (ec) {
    std::filesystem::remove(temp, ec);
    status.message = "cannot rename the encoded file onto " + output.string();
    return status;
  }
  status.ok = true;
  status.message = "wrote " + output.string();
  return status;
}

}  // namespace sc::render
