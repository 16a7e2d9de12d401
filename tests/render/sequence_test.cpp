// Frame sequences: count and names for a duration and fps, PNG size, parallel rendering,
// SVG/PDF frames, video through ffmpeg when present.
#include "superclothoid/render/sequence.h"

#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>

#include "render_test_support.h"
#include "superclothoid/geometry/input_error.h"
#include "superclothoid/geometry/json_view.h"
#include "superclothoid/render/image.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::render;
namespace {

// A rod swinging for `duration` seconds, recorded at 10 frames per second.
Trajectory swinging(double duration) {
  Trajectory tr;
  tr.source = "<test>";
  tr.scene.width = 161;  // odd on purpose: MP4 needs an even size
  tr.scene.height = 121;
  tr.scene.duration = duration;
  tr.scene.fps = 10;
  const int frames = static_cast<int>(std::lround(duration * 10)) + 1;
  for (int i = 0; i < frames; ++i) {
    const double t = i / 10.0;
    const AngleBasisCurve c(CurveModel::Clothoid, {0.08, 0.01}, M_PI / 2, {0.05, 0.05},
                            {0.0, 5.0 * std::sin(3 * t), 10.0 * std::sin(3 * t)});
    TrajectoryFrame f;
    f.t = t;
    RodState rod;
    rod.points = c.sample(20);
    rod.curve = c;
    f.rods.push_back(rod);
    tr.frames.push_back(f);
  }
  return tr;
}

TEST(Sequence, OutputTimesFollowDurationAndFps) {
  const Trajectory tr = swinging(2.0);
  RenderOptions options;
  EXPECT_EQ(outputTimes(tr, options).size(), 21u);  // the recorded frames
  options.fps = 24;
  const auto times = outputTimes(tr, options);
  ASSERT_EQ(times.size(), 49u);  // 0, 1/24, ..., 2 s
  EXPECT_DOUBLE_EQ(times.back(), 2.0);
  options.fps = 7;  // 2 s * 7 = 14 intervals
  EXPECT_EQ(outputTimes(tr, options).size(), 15u);
  EXPECT_EQ(frameFileName(0, "png"), "frame_0001.png");
  EXPECT_EQ(frameFileName(122, "svg"), "frame_0123.svg");
}

TEST(Sequence, WritesNamedFramesOfTheRequestedSizeInParallel) {
  const Trajectory tr = swinging(1.0);
  const auto dir = test::freshDir("seq");
  RenderOptions options;
  options.fps = 15;  // 1 s -> 16 frames
  options.width = 320;
  options.height = 200;
  options.threads = 2;
  options.svg = true;
  int calls = 0, last = 0;
  const SequenceResult r = renderSequence(tr, options, dir, [&](int done, int total) {
    ++calls;
    EXPECT_EQ(total, 16);
    EXPECT_EQ(done, last + 1);  // serialised, increasing
    last = done;
  });
  EXPECT_EQ(r.frames, 16);
  EXPECT_EQ(calls, 16);
  for (int i = 0; i < 16; ++i) {
    EXPECT_TRUE(std::filesystem::exists(dir / frameFileName(i, "png"))) << i;
    EXPECT_TRUE(std::filesystem::exists(dir / frameFileName(i, "svg"))) << i;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "frame_0017.png"));
  // A shorter render into the same folder leaves no stale frames behind.
  options.fps = 5;  // 1 s -> 6 frames
  options.svg = false;
  EXPECT_EQ(renderSequence(tr, options, dir).frames, 6);
  EXPECT_TRUE(std::filesystem::exists(dir / "frame_0006.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "frame_0007.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "frame_0016.svg"));
  const Image first = readPng(dir / "frame_0001.png");
  EXPECT_EQ(first.width, 320);
  EXPECT_EQ(first.height, 200);
  // The canvas 161 x 121 is scaled by min(320/161, 200/121) and centred: the rod's root at
  // world (0.08, 0.01) lands at ((80 * s) + (320 - 161 s) / 2, 200 - 10 s - ...) -> inked.
  const double s = std::min(320.0 / 161.0, 200.0 / 121.0);
  const double x = 80.0 * s + (320.0 - 161.0 * s) / 2.0;
  const double y = (121.0 - 10.0) * s + (200.0 - 121.0 * s) / 2.0 - 3.0;  // 3 px up the rod
  EXPECT_TRUE(test::inked(first, static_cast<int>(x), static_cast<int>(y)));
  std::filesystem::remove_all(dir);
}

TEST(Sequence, GlBackendWritesTheSameFrames) {
  const Trajectory tr = swinging(0.3);
  const auto dir = test::freshDir("seqgl");
  RenderOptions options;
  options.backend = RenderBackend::Gl;
  options.threads = 2;  // one OSMesa context per thread
  options.pdf = true;   // vector frames always come from Cairo's PDF surface
  const SequenceResult r = renderSequence(tr, options, dir);
  EXPECT_EQ(r.frames, 4);
  std::ifstream pdf(dir / "frame_0004.pdf");
  std::string magic(5, ' ');
  pdf.read(magic.data(), 5);
  EXPECT_EQ(magic, "%PDF-");
  const Image img = readPng(dir / "frame_0004.png");
  EXPECT_EQ(img.width, 161);
  EXPECT_EQ(img.height, 121);
  std::filesystem::remove_all(dir);
}

TEST(Sequence, UnwritableFolderIsAnInputError) {
  const Trajectory tr = swinging(0.1);
  const auto file = test::freshDir("notadir");
  writeFileAtomically(file, "x");
  EXPECT_THROW(renderSequence(tr, RenderOptions{}, file / "sub"), InputError);
  std::filesystem::remove(file);
  RenderOptions options;
  options.background = "/no/such/picture.png";
  EXPECT_THROW(renderSequence(tr, options, test::freshDir("bg")), InputError);
}

TEST(Video, EncodesMp4AndGifWhenFfmpegIsPresent) {
  if (!ffmpegAvailable()) {
    const VideoStatus s = encodeVideo("/tmp", 10, "/tmp/x.mp4");
    EXPECT_FALSE(s.ok);
    EXPECT_NE(s.message.find("ffmpeg"), std::string::npos);
    GTEST_SKIP() << "ffmpeg not installed";
  }
  const Trajectory tr = swinging(0.5);
  const auto dir = test::freshDir("video");
  renderSequence(tr, RenderOptions{}, dir);
  const VideoStatus mp4 = encodeVideo(dir, 10, dir / "out.mp4");
  ASSERT_TRUE(mp4.ok) << mp4.message;
  EXPECT_GT(std::filesystem::file_size(dir / "out.mp4"), 1000u);
  // The odd canvas (161 x 121) was padded to an even size for yuv420p.
  const std::string probe =
      "ffprobe -v error -select_streams v:0 -show_entries "
      "stream=width,height,pix_fmt,nb_frames -of csv=p=0 " +
      (dir / "out.mp4").string() + " > " + (dir / "probe.txt").string();
  if (std::system(probe.c_str()) == 0) {
    std::ifstream in(dir / "probe.txt");
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "162,122,yuv420p,6");
  }
  const VideoStatus gif = encodeVideo(dir, 10, dir / "out.gif");
  ASSERT_TRUE(gif.ok) << gif.message;
  EXPECT_GT(std::filesystem::file_size(dir / "out.gif"), 100u);
  const VideoStatus bad = encodeVideo(dir, 10, dir / "out.avi");
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.message.find(".avi"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sc

namespace sc {
using namespace sc::geometry;
using namespace sc::render;
namespace {

TEST(Background, PictureIsScaledUnderTheRodsInBothBackends) {
  // A 4 x 2 picture: left half red, right half blue, stretched over a 160 x 80 canvas.
  Image pic(4, 2);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x) {
      std::uint8_t* p = pic.pixel(x, y);
      p[0] = x < 2 ? 255 : 0;
      p[2] = x < 2 ? 0 : 255;
      p[3] = 255;
    }
  const auto dir = test::freshDir("bgpic");
  std::filesystem::create_directories(dir);
  writePng(dir / "bg.png", pic);
  const AngleBasisCurve bar(CurveModel::Clothoid, {0.02, 0.04}, 0.0, {0.12}, {0.0, 0.0});
  Trajectory tr = test::singleFrame({bar}, 160, 80, 6.0, true);
  tr.scene.background = dir / "bg.png";
  for (RenderBackend backend : {RenderBackend::Cairo, RenderBackend::Gl}) {
    RenderOptions options;
    options.backend = backend;
    options.threads = 1;
    renderSequence(tr, options, dir / "out");
    const Image img = readPng(dir / "out" / "frame_0001.png");
    // Away from the rod (y = 40 px) and from the red/blue seam (x = 80): the picture's colours
    // within the bilinear filter's blend (a few units of 255).
    constexpr int kFilterTol = 8;
    EXPECT_NEAR(img.pixel(20, 10)[0], 255, kFilterTol) << renderBackendName(backend);
    EXPECT_NEAR(img.pixel(20, 10)[2], 0, kFilterTol);
    EXPECT_NEAR(img.pixel(140, 70)[0], 0, kFilterTol);
    EXPECT_NEAR(img.pixel(140, 70)[2], 255, kFilterTol);
    // On the rod: black ink over the picture.
    EXPECT_LT(img.pixel(60, 40)[0], 40);
    EXPECT_LT(img.pixel(60, 40)[2], 40);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sc
