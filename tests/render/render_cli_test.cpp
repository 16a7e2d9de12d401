// `superclothoid render` and `superclothoid plot` from the command line.
#include <unistd.h>

#include <filesystem>

#include <gtest/gtest.h>

#include "cli_support.h"
#include "superclothoid/render/image.h"

namespace sc {
using namespace sc::render;
namespace {

namespace fs = std::filesystem;
const std::string kSwing =
    std::string(SUPERCLOTHOID_SOURCE_DIR) + "/samples/trajectories/swing.json";

fs::path fresh(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("sc_rcli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

TEST(RenderCli, BundledTrajectoryRendersWithBothBackends) {
  for (const char* backend : {"cairo", "gl"}) {
    const fs::path dir = fresh(backend);
    const auto r = test::runTool("render " + kSwing + " -o " + dir.string() + " --backend " +
                                 backend + " --fps 10 --width 320 --height 180 --quiet");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;  // no progress bar when stderr is not a terminal
    EXPECT_NE(r.out.find("\"frames\": 21"), std::string::npos) << r.out;  // 2 s at 10 fps
    const Image img = readPng(dir / "frame_0021.png");
    EXPECT_EQ(img.width, 320);
    EXPECT_EQ(img.height, 180);
    EXPECT_FALSE(fs::exists(dir / "frame_0022.png"));
    fs::remove_all(dir);
  }
}

TEST(RenderCli, BadInputExitsWithTwo) {
  const fs::path dir = fresh("bad");
  fs::create_directories(dir);
  {
    std::ofstream(dir / "broken.json")
        << R"({"scene": {}, "frames": [{"t": 0, "rods": [{"points": 3}]}]})";
  }
  auto r =
      test::runTool("render " + (dir / "broken.json").string() + " -o " + (dir / "out").string());
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("broken.json: $.frames[0].rods[0].points"), std::string::npos) << r.err;

  {
    std::ofstream(dir / "bg.json")
        << R"({"scene": {"render": {"background": "missing.png"}}, "frames": [{"t": 0, "rods": []}]})";
  }
  r = test::runTool("render " + (dir / "bg.json").string() + " -o " + (dir / "out").string());
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("missing.png"), std::string::npos) << r.err;

  { std::ofstream(dir / "file") << "x"; }
  r = test::runTool("render " + kSwing + " -o " + (dir / "file" / "sub").string());
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("output folder"), std::string::npos) << r.err;

  r = test::runTool("render " + kSwing + " -o " + (dir / "out").string() + " --overlay hair");
  EXPECT_EQ(r.exitCode, 2);
  fs::remove_all(dir);
}

TEST(RenderCli, VideoWhenFfmpegIsPresent) {
  if (std::system("command -v ffmpeg >/dev/null 2>&1") != 0) GTEST_SKIP() << "no ffmpeg";
  const fs::path dir = fresh("video");
  const auto r =
      test::runTool("render " + kSwing + " -o " + dir.string() +
                    " --fps 5 --width 200 --height 113 -q --video " + (dir / "swing.mp4").string());
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_GT(fs::file_size(dir / "swing.mp4"), 1000u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sc

namespace sc {
using namespace sc::render;
namespace {

TEST(PlotCli, DrawsACurvesFile) {
  const fs::path dir = fresh("plot");
  fs::create_directories(dir);
  const std::string curves = std::string(SUPERCLOTHOID_SOURCE_DIR) + "/samples/curves/spiral.json";
  auto r = test::runTool("plot " + curves + " -o " + (dir / "fit.png").string() +
                         " --width 600 --height 400");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const Image img = readPng(dir / "fit.png");
  EXPECT_EQ(img.width, 600);
  EXPECT_EQ(img.height, 400);
  r = test::runTool("plot " + curves + " -o " + (dir / "fit.tiff").string());
  EXPECT_EQ(r.exitCode, 2);
  r = test::runTool("plot " + (dir / "missing.json").string());
  EXPECT_EQ(r.exitCode, 2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sc
