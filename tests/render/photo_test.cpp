// Photographs with moving parts (render/photo.h; docs/DESIGN.md, 10, photographs): frame 1 is the photo,
// everything away from the ribbons is the photo in every frame, a part's pixels move with it,
// the harmonic fill reproduces a harmonic image; the video is encoded from memory, atomically,
// and a re-render removes what a killed run left.
#include "superclothoid/render/photo.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "superclothoid/geometry/input_error.h"
#include "superclothoid/render/frame_renderer.h"
#include "superclothoid/render/sequence.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::render;
namespace {

constexpr int kPhotoW = 200, kPhotoH = 150;  // px, the synthetic photo and the scene's page
constexpr double kPpm = 1000.0;              // px per metre
constexpr double kWidth = 6.0;               // px, the traced part's painted width
const Vec2 kRoot(40.0, 75.0);                // px on the page: the part's root
constexpr double kLength = 120.0;            // px

// A known pattern: smooth stripes along x and y (period 16 and 22 px) in three channels, so
// bilinear interpolation of it is accurate to a fraction of a level.
Image pattern() {
  Image im(kPhotoW, kPhotoH);
  for (int y = 0; y < kPhotoH; ++y)
    for (int x = 0; x < kPhotoW; ++x) {
      std::uint8_t* p = im.pixel(x, y);
      const double u = x + 0.5, v = y + 0.5;
      p[0] = static_cast<std::uint8_t>(std::lround(128 + 100 * std::sin(2 * M_PI * u / 16)));
      p[1] = static_cast<std::uint8_t>(std::lround(128 + 100 * std::cos(2 * M_PI * v / 22)));
      p[2] = static_cast<std::uint8_t>(std::lround(128 + 60 * std::sin(2 * M_PI * (u + v) / 30)));
      p[3] = 255;
    }
  return im;
}

// The photo bilinearly at a continuous photo position (pixel (i, j) covers [i, i+1)).
std::array<double, 3> bilinear(const Image& im, const Vec2& p) {
  const double x = std::clamp(p.x() - 0.5, 0.0, im.width - 1.0);
  const double y = std::clamp(p.y() - 0.5, 0.0, im.height - 1.0);
  const int x0 = std::min(static_cast<int>(x), im.width - 2);
  const int y0 = std::min(static_cast<int>(y), im.height - 2);
  const double fx = x - x0, fy = y - y0;
  std::array<double, 3> out{};
  for (int c = 0; c < 3; ++c)
    out[c] = (1 - fx) * (1 - fy) * im.pixel(x0, y0)[c] + fx * (1 - fy) * im.pixel(x0 + 1, y0)[c] +
             (1 - fx) * fy * im.pixel(x0, y0 + 1)[c] + fx * fy * im.pixel(x0 + 1, y0 + 1)[c];
  return out;
}

// Page px (y down) -> world metres.
Vec2 world(const Vec2& px) { return {px.x() / kPpm, (kPhotoH - px.y()) / kPpm}; }

// Frame 0: the part straight along +x from the root; frame 1: turned by `turn` (rad, counter-
// clockwise on the page) about the root, rigidly.
Trajectory photoTrajectory(double turn, bool withPart = true) {
  Trajectory tr;
  tr.source = "<photo test>";
  tr.scene.pixelsPerMeter = kPpm;
  tr.scene.width = kPhotoW;
  tr.scene.height = kPhotoH;
  tr.scene.fps = 1.0;
  tr.scene.duration = 1.0;
  auto layer = std::make_shared<PhotoLayer>();
  layer->photo = std::make_shared<Image>(pattern());
  layer->min = {0.0, 0.0};
  layer->max = {kPhotoW, kPhotoH};
  if (withPart) layer->parts.push_back({"part", kWidth});
  tr.scene.photo = layer;
  RodStyle style;
  style.name = "part";
  tr.scene.rods.push_back(style);
  for (int k = 0; k < 2; ++k) {
    TrajectoryFrame f;
    f.t = k;
    RodState rod;
    rod.name = "part";
    const double a = k == 0 ? 0.0 : turn;
    for (int i = 0; i <= 40; ++i) {
      const double s = kLength * i / 40;
      rod.points.push_back(world(kRoot + s * Vec2(std::cos(a), -std::sin(a))));
    }
    f.rods.push_back(rod);
    tr.frames.push_back(f);
  }
  return tr;
}

// Frame k of the trajectory drawn as renderSequence draws it, at `scale` x the page.
Image renderFrame(const Trajectory& tr, int k, double scale, bool gl = false) {
  RenderOptions options;
  options.width = static_cast<int>(kPhotoW * scale);
  options.height = static_cast<int>(kPhotoH * scale);
  const CanvasMapping mapping = canvasMapping(tr, options);
  const auto prepared = preparePhoto(*tr.scene.photo, tr, tr.frames.front(), mapping);
  FrameDrawing d = buildFrameDrawing(tr, tr.frames[k], mapping, options, nullptr);
  d.picture = prepared->background;
  d.pictureMin = prepared->canvasMin;
  d.pictureMax = prepared->canvasMax;
  addPhotoMeshes(d, *prepared, tr.frames[k], mapping);
  if (gl) return GlRenderer().render(d);
  CairoRenderer cairo;
  return cairo.render(d);
}

// The photo alone at the output size, drawn the same way (the reference "photo at output size").
Image plainPhoto(double scale, bool gl = false) {
  const Trajectory tr = photoTrajectory(0.0);
  FrameDrawing d;
  d.width = static_cast<int>(kPhotoW * scale);
  d.height = static_cast<int>(kPhotoH * scale);
  d.picture = tr.scene.photo->photo;
  d.pictureMin = {0.0, 0.0};
  d.pictureMax = {d.width, d.height};
  if (gl) return GlRenderer().render(d);
  CairoRenderer cairo;
  return cairo.render(d);
}

// Distance from p to the segment [a, b].
double segmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

constexpr double kMinPsnr = 40.0;  // dB, issue 17's bar for "equals the photo"

TEST(Photo, FrameOneEqualsThePhotoAtOutputSize) {
  for (const double scale : {1.0, 2.0, 3.2}) {
    const Trajectory tr = photoTrajectory(0.3);
    const Image frame = renderFrame(tr, 0, scale);
    const Image photo = plainPhoto(scale);
    const double db = psnr(photo, frame);
    EXPECT_GE(db, kMinPsnr) << "scale " << scale;
    // The measured value, for the report (gtest's XML output; issue 17's closing note).
    ::testing::Test::RecordProperty("psnr_db_scale_" + std::to_string(scale), std::to_string(db));
    // And within the ribbon alone (where the matting and the mesh act): the same bar.
    std::vector<std::uint8_t> ribbon(static_cast<std::size_t>(frame.width) * frame.height, 0);
    for (int y = 0; y < frame.height; ++y)
      for (int x = 0; x < frame.width; ++x) {
        const Vec2 page = Vec2(x + 0.5, y + 0.5) / scale;
        if (segmentDistance(page, kRoot, kRoot + Vec2(kLength, 0.0)) < kWidth)
          ribbon[static_cast<std::size_t>(y) * frame.width + x] = 1;
      }
    EXPECT_GE(psnr(photo, frame, &ribbon), kMinPsnr) << "scale " << scale;
  }
}

// The GL back end draws the same meshes (textured triangles, premultiplied blending).
TEST(Photo, GlFrameOneIsThePhotoAndThePartMoves) {
  const Trajectory tr = photoTrajectory(0.4);
  constexpr double kScale = 2.0;
  const Image photo = plainPhoto(kScale, true);
  EXPECT_GE(psnr(photo, renderFrame(tr, 0, kScale, true)), kMinPsnr);
  // Moved: against Cairo's frame of the same drawing, the two back ends agree (bilinear
  // lookups at 8-bit precision in both; 4x multisampled triangle edges in GL).
  const Image gl = renderFrame(tr, 1, kScale, true);
  const Image cairo = renderFrame(tr, 1, kScale, false);
  constexpr double kBackEnds = 35.0;  // dB: edges of the ribbon differ by a fraction of a pixel
  EXPECT_GE(psnr(cairo, gl), kBackEnds);
  EXPECT_LT(psnr(photo, gl), 35.0);  // and it did move
}

TEST(Photo, AwayFromTheRibbonsEveryFrameIsThePhoto) {
  constexpr double kTurn = 0.4;  // rad
  const Trajectory tr = photoTrajectory(kTurn);
  constexpr double kScale = 2.0;
  const Image frame = renderFrame(tr, 1, kScale);
  const Image photo = plainPhoto(kScale);
  // Outside both ribbons (rest and moved: half width 3 px + fall-off 3 px, caps as long)
  // plus a 2 px margin for bilinear footprints, in page px.
  constexpr double kAway = kWidth / 2 + 3.0 + 3.0 + 2.0;
  const Vec2 tip0 = kRoot + Vec2(kLength, 0.0);
  const Vec2 tip1 = kRoot + kLength * Vec2(std::cos(kTurn), -std::sin(kTurn));
  std::vector<std::uint8_t> away(static_cast<std::size_t>(frame.width) * frame.height, 0);
  std::size_t count = 0;
  for (int y = 0; y < frame.height; ++y)
    for (int x = 0; x < frame.width; ++x) {
      const Vec2 page = Vec2(x + 0.5, y + 0.5) / kScale;
      if (segmentDistance(page, kRoot, tip0) > kAway && segmentDistance(page, kRoot, tip1) > kAway)
        away[static_cast<std::size_t>(y) * frame.width + x] = 1, ++count;
    }
  ASSERT_GT(count, away.size() / 2);
  EXPECT_GE(psnr(photo, frame, &away), kMinPsnr);
  ::testing::Test::RecordProperty("psnr_db_away", std::to_string(psnr(photo, frame, &away)));
  // The part did move: where it was, the frame is no longer the photo (the hole is filled).
  std::vector<std::uint8_t> rest(away.size(), 0);
  for (int y = 0; y < frame.height; ++y)
    for (int x = 0; x < frame.width; ++x) {
      const Vec2 page = Vec2(x + 0.5, y + 0.5) / kScale;
      if (segmentDistance(page, kRoot + Vec2(40.0, 0.0), tip0) < kWidth / 2)
        rest[static_cast<std::size_t>(y) * frame.width + x] = 1;
    }
  EXPECT_LT(psnr(photo, frame, &rest), 30.0);
}

TEST(Photo, PixelsMoveWithThePart) {
  constexpr double kTurn = 0.5;  // rad, counter-clockwise on the page
  const Trajectory tr = photoTrajectory(kTurn);
  const Image photo = pattern();
  for (const double scale : {1.0, 2.5}) {
    const Image frame = renderFrame(tr, 1, scale);
    // Every output pixel whose centre lies within the painted core of the moved part (alpha
    // 1 there, so the texture is the photo itself): turned back about the root, it must show
    // the photo at that rest point.
    const double c = std::cos(kTurn), sn = std::sin(kTurn);
    double worst = 0.0, sum = 0.0;
    std::size_t count = 0;
    for (int y = 0; y < frame.height; ++y)
      for (int x = 0; x < frame.width; ++x) {
        const Vec2 page = Vec2(x + 0.5, y + 0.5) / scale;
        const Vec2 d = page - kRoot;  // turned back about the root (the part went to -turn, y down)
        const Vec2 local(d.x() * c - d.y() * sn, d.x() * sn + d.y() * c);
        // Inside the core, one output pixel away from its edge and from the root and tip.
        const double margin = 1.0 / scale + 0.5;
        if (!(local.x() > 2.0 && local.x() < kLength - 2.0 &&
              std::abs(local.y()) < kWidth / 2 - margin))
          continue;
        const Vec2 restPage = kRoot + local;
        const auto expected = bilinear(photo, restPage);
        const std::uint8_t* got = frame.pixel(x, y);
        for (int ch = 0; ch < 3; ++ch) {
          const double e = std::abs(got[ch] - expected[ch]);
          worst = std::max(worst, e);
          sum += e;
          ++count;
        }
      }
    ASSERT_GT(count, 300u);
    // Interpolation error: Cairo's bilinear weights are 8-bit fixed point (pixman), the
    // texture 8-bit premultiplied, against an exact bilinear reference: measured max 3, mean
    // 0.5 levels; the pattern changes by up to 40 levels per px, so a pixel misplaced by 1 px
    // would show as tens of levels.
    constexpr double kWorst = 6.0, kMean = 1.5;  // levels of 255
    EXPECT_LE(worst, kWorst) << "scale " << scale;
    EXPECT_LE(sum / count, kMean) << "scale " << scale;
    ::testing::Test::RecordProperty("levels_worst_mean_scale_" + std::to_string(scale),
                                    std::to_string(worst) + " " + std::to_string(sum / count));
  }
}

TEST(Photo, HarmonicFillReproducesAHarmonicImage) {
  // A linear ramp is harmonic and the 5-point Laplacian of it is exactly zero, so the fill of
  // any hole not touching the border is the ramp itself (up to rounding to 8 bits).
  Image im(64, 48);
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      std::uint8_t* p = im.pixel(x, y);
      p[0] = static_cast<std::uint8_t>(2 * x + y);
      p[1] = static_cast<std::uint8_t>(200 - 3 * y);
      p[2] = static_cast<std::uint8_t>(x + 2 * y);
      p[3] = 255;
    }
  std::vector<std::uint8_t> hole(static_cast<std::size_t>(im.width) * im.height, 0);
  Image damaged = im;
  for (int y = 10; y < 38; ++y)
    for (int x = 5; x < 60; ++x)
      if ((x - 32) * (x - 32) / 4 + (y - 24) * (y - 24) < 150) {
        hole[static_cast<std::size_t>(y) * im.width + x] = 1;
        damaged.pixel(x, y)[0] = damaged.pixel(x, y)[1] = damaged.pixel(x, y)[2] = 0;
      }
  const Image filled = inpaintHarmonic(damaged, hole);
  int worst = 0;
  for (std::size_t i = 0; i < hole.size(); ++i)
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, std::abs(filled.rgba[4 * i + c] - im.rgba[4 * i + c]));
  constexpr int kRounding = 1;  // the solve is exact; the result is rounded to 8 bits
  EXPECT_LE(worst, kRounding);
}

TEST(Photo, CleanPlateOfTheWrongSizeIsRefused) {
  Trajectory tr = photoTrajectory(0.1);
  auto layer = std::make_shared<PhotoLayer>(*tr.scene.photo);
  layer->cleanPlate = std::make_shared<Image>(10, 10);
  tr.scene.photo = layer;
  RenderOptions options;
  EXPECT_THROW(preparePhoto(*layer, tr, tr.frames.front(), canvasMapping(tr, options)), InputError);
}

// ---- the video path (issue 19 item 5) ----------------------------------------------------

std::filesystem::path freshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("sc_photo_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// An encoder that fails: writes a broken file to its last argument, exits 1 (after reading
// its input, or at once: the pipe breaks under the writer).
std::filesystem::path failingEncoder(const std::filesystem::path& dir, bool readInput) {
  const auto script = dir / (readInput ? "fail_late.sh" : "fail_early.sh");
  std::ofstream(script) << "#!/bin/sh\nfor a; do last=$a; done\necho broken > \"$last\"\n"
                        << (readInput ? "cat > /dev/null\n" : "") << "exit 1\n";
  std::filesystem::permissions(script, std::filesystem::perms::owner_all);
  return script;
}

TEST(PhotoVideo, AFailedEncodeLeavesThePreviousVideoAndNoTemporaryFile) {
  const auto dir = freshDir("fail");
  const auto video = dir / "animation.mp4";
  std::ofstream(video) << "the previous good video";
  const Trajectory tr = photoTrajectory(0.2);
  for (const bool readInput : {true, false}) {
    RenderOptions options;
    options.video = video;
    options.png = false;
    options.ffmpeg = failingEncoder(dir, readInput).string();
    options.fps = 12.0;  // 13 frames: more than the encoder's window, so writes block
    EXPECT_THROW(renderSequence(tr, options, dir), std::runtime_error);
    EXPECT_EQ(slurp(video), "the previous good video");
    EXPECT_FALSE(std::filesystem::exists(videoTempFile(video)));
    EXPECT_FALSE(std::filesystem::exists(dir / "animation.mp4.ffmpeg.log"));
  }
  std::filesystem::remove_all(dir);
}

TEST(PhotoVideo, AReRenderRemovesStaleFramesAndTemporaryFiles) {
  const auto dir = freshDir("stale");
  // A killed longer run: frames 1-20 with a gap at 10, an SVG frame, temporaries.
  for (int i = 1; i <= 20; ++i)
    if (i != 10) std::ofstream(dir / frameFileName(i - 1, "png")) << "old";
  std::ofstream(dir / "frame_0015.svg") << "old";
  std::ofstream(dir / "frame_0003.png.tmp") << "old";
  std::ofstream(dir / "animation.mp4.tmp") << "old";
  std::ofstream(dir / "animation.mp4.ffmpeg.log") << "old";
  std::ofstream(dir / "trajectory.json.partial") << "old";
  std::ofstream(dir / "notes.txt") << "the user's";  // not ours: kept
  const Trajectory tr = photoTrajectory(0.2);
  RenderOptions options;
  options.fps = 4.0;  // 5 frames
  const SequenceResult r = renderSequence(tr, options, dir);
  ASSERT_EQ(r.frames, 5);
  std::vector<std::string> left;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    left.push_back(e.path().filename().string());
  std::sort(left.begin(), left.end());
  const std::vector<std::string> expected = {"frame_0001.png", "frame_0002.png", "frame_0003.png",
                                             "frame_0004.png", "frame_0005.png", "notes.txt"};
  EXPECT_EQ(left, expected);
  EXPECT_NE(slurp(dir / "frame_0005.png"), "old");
  std::filesystem::remove_all(dir);
}

TEST(PhotoVideo, FramesArePipedToFfmpegInOrder) {
  if (!ffmpegAvailable() || std::system("command -v ffprobe >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "ffmpeg / ffprobe not installed";
  const auto dir = freshDir("pipe");
  const Trajectory tr = photoTrajectory(0.2);
  RenderOptions options;
  options.fps = 20.0;  // 21 frames
  options.png = false;
  options.threads = 2;
  options.video = dir / "animation.mp4";
  const SequenceResult r = renderSequence(tr, options, dir);
  EXPECT_EQ(r.video, dir / "animation.mp4");
  EXPECT_TRUE(r.firstFrame.empty());
  // The first frame decoded from the MP4 (ffmpeg reads the BT.709 tags) against the same frame
  // rendered to PNG, and against the independent path: ffmpeg's own conversion of that PNG
  // (swscale, BT.709 limited range) through the same x264 options. The piped frames must be
  // as faithful as ffmpeg's own (a wrong matrix or range would cost several dB; this photo's
  // fine colour pattern makes 4:2:0 chroma the main loss in both).
  RenderOptions png;
  png.fps = 20.0;
  const SequenceResult frames = renderSequence(tr, png, dir / "png");
  const std::string first = frames.firstFrame.string();
  const std::string decode = "ffmpeg -v error -y -i '" + (dir / "animation.mp4").string() +
                             "' -frames:v 1 '" + (dir / "decoded.png").string() + "'";
  const std::string reference =
      "ffmpeg -v error -y -i '" + first +
      "' -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2:color=white,scale=out_color_matrix=bt709:out_range="
      "tv,format=yuv420p' -c:v libx264 -preset ultrafast -tune animation -crf 20 -colorspace "
      "bt709 -color_primaries bt709 -color_trc bt709 -color_range tv '" +
      (dir / "reference.mp4").string() + "' && ffmpeg -v error -y -i '" +
      (dir / "reference.mp4").string() + "' '" + (dir / "reference.png").string() + "'";
  ASSERT_EQ(std::system(decode.c_str()), 0);
  ASSERT_EQ(std::system(reference.c_str()), 0);
  const Image rendered = readPng(frames.firstFrame);
  const double piped = psnr(rendered, readPng(dir / "decoded.png"));
  const double own = psnr(rendered, readPng(dir / "reference.png"));
  ::testing::Test::RecordProperty("psnr_db_piped_ffmpeg",
                                  std::to_string(piped) + " " + std::to_string(own));
  constexpr double kSlack = 1.0;  // dB: box against swscale's chroma filter, rounding
  EXPECT_GE(piped, own - kSlack);
  const std::string cmd =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames -of csv=p=0 '" +
      (dir / "animation.mp4").string() + "' > '" + (dir / "count.txt").string() + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(std::stoi(slurp(dir / "count.txt")), 21);
  EXPECT_FALSE(std::filesystem::exists(dir / "frame_0001.png"));
  EXPECT_FALSE(std::filesystem::exists(videoTempFile(dir / "animation.mp4")));
  std::filesystem::remove_all(dir);
}

// The frames piped to H.264 (toYuv420): BT.709 in limited range against the standard's
// formulas in double precision (ITU-R BT.709-6, table 3; digital levels 16-235 and 16-240),
// chroma the mean of each 2 x 2 block, odd sides padded with white, every pixel order alike.
TEST(PhotoVideo, Yuv420IsBt709InLimitedRange) {
  constexpr int w = 5, h = 3;  // odd: padded to 6 x 4
  Image im(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = im.pixel(x, y);
      p[0] = static_cast<std::uint8_t>((37 * x + 91 * y) % 256);
      p[1] = static_cast<std::uint8_t>((151 * x + 13 * y + 40) % 256);
      p[2] = static_cast<std::uint8_t>((11 * x * y + 200) % 256);
      p[3] = 255;
    }
  im.pixel(0, 0)[0] = im.pixel(0, 0)[1] = im.pixel(0, 0)[2] = 255;     // white
  im.pixel(1, 0)[0] = 255, im.pixel(1, 0)[1] = im.pixel(1, 0)[2] = 0;  // red
  auto rgbAt = [&](int x, int y) {
    if (x >= w || y >= h) return std::array<double, 3>{255.0, 255.0, 255.0};  // the padding
    const std::uint8_t* p = im.pixel(x, y);
    return std::array<double, 3>{double(p[0]), double(p[1]), double(p[2])};
  };
  constexpr double kr = 0.2126, kb = 0.0722;
  auto luma = [&](const std::array<double, 3>& c) {
    return (kr * c[0] + (1 - kr - kb) * c[1] + kb * c[2]) / 255.0;
  };
  std::vector<std::uint8_t> out;
  toYuv420(im.rgba.data(), 4 * w, w, h, {}, out);
  ASSERT_EQ(out.size(), 6u * 4u * 3u / 2u);
  // Fixed point within 1/2 level of the exact value, plus the exact value's own rounding.
  constexpr double kLevels = 1.0;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 6; ++x)
      EXPECT_NEAR(out[y * 6 + x], 16.0 + 219.0 * luma(rgbAt(x, y)), kLevels) << x << ", " << y;
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x) {
      std::array<double, 3> mean{0, 0, 0};
      for (int k = 0; k < 4; ++k) {
        const auto c = rgbAt(2 * x + (k & 1), 2 * y + k / 2);
        for (int i = 0; i < 3; ++i) mean[i] += c[i] / 4.0;
      }
      const double yy = luma(mean);
      EXPECT_NEAR(out[24 + y * 3 + x], 128.0 + 224.0 * (mean[2] / 255.0 - yy) / (2 * (1 - kb)),
                  kLevels);
      EXPECT_NEAR(out[30 + y * 3 + x], 128.0 + 224.0 * (mean[0] / 255.0 - yy) / (2 * (1 - kr)),
                  kLevels);
    }
  EXPECT_EQ(out[0], 235);   // white
  EXPECT_EQ(out[1], 63);    // red: 16 + 219 x 0.2126 = 62.6
  EXPECT_EQ(out[5], 235);   // padding column
  EXPECT_EQ(out[23], 235);  // padding row
  // Cairo's order (B, G, R, A) gives the same planes.
  std::vector<std::uint8_t> bgra = im.rgba, again;
  for (std::size_t i = 0; i < bgra.size(); i += 4) std::swap(bgra[i], bgra[i + 2]);
  toYuv420(bgra.data(), 4 * w, w, h, {2, 1, 0}, again);
  EXPECT_EQ(again, out);
}

}  // namespace
}  // namespace sc
