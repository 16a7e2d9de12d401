// Frame 1 of `superclothoid animate drawing.svg` is the drawing (issue 14, docs/DESIGN.md 13):
// for every bundled SVG, against librsvg's picture of the same file at the same size
// (rsvg-convert, Debian's librsvg2-bin, the independent reference rasteriser), at least 95%
// of each picture's ink lies within 2 px of the other's, and the colours agree on the shared
// ink to within 30/255 on average.
#include <cstdlib>
#include <filesystem>
#include <set>

#include <gtest/gtest.h>

#include "cli_support.h"
#include "superclothoid/render/image.h"

namespace sc {
namespace {

namespace fs = std::filesystem;

const fs::path kSamples = fs::path(SUPERCLOTHOID_SOURCE_DIR) / "samples";

// Ink: a pixel farther than 48/255 (in its largest channel) from the page colour; the
// antialiased rim of a 1 px line on white stays above that on both rasterisers.
constexpr int kInkThreshold = 48;
bool inked(const render::Image& img, int x, int y, const std::uint8_t* page) {
  const std::uint8_t* p = img.pixel(x, y);
  int d = 0;
  for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(p[k] - page[k]));
  return d > kInkThreshold;
}

// The share of a's ink that has ink of b within `radius` px (a square neighbourhood).
double inkNear(const render::Image& a, const std::uint8_t* pageA, const render::Image& b,
               const std::uint8_t* pageB, int radius) {
  long inkedCount = 0, near = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      if (!inked(a, x, y, pageA)) continue;
      ++inkedCount;
      bool found = false;
      for (int dy = -radius; dy <= radius && !found; ++dy)
        for (int dx = -radius; dx <= radius && !found; ++dx) {
          const int u = x + dx, v = y + dy;
          found = u >= 0 && v >= 0 && u < b.width && v < b.height && inked(b, u, v, pageB);
        }
      near += found;
    }
  return inkedCount ? static_cast<double>(near) / static_cast<double>(inkedCount) : 1.0;
}

std::vector<fs::path> bundledDrawings() {
  std::set<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(kSamples))
    if (entry.path().extension() == ".svg") files.insert(entry.path());
  return {files.begin(), files.end()};
}

class DrawingPicture : public ::testing::TestWithParam<fs::path> {};

TEST_P(DrawingPicture, FrameOneIsTheDrawingAsLibrsvgDrawsIt) {
  if (std::system("rsvg-convert --version > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "rsvg-convert (librsvg2-bin) is not installed: scripts/setup installs it";
  const fs::path svg = GetParam();
  const fs::path dir =
      fs::path(::testing::TempDir()) /
      ("sc_picture_" + svg.parent_path().filename().string() + "_" + svg.stem().string());
  fs::remove_all(dir);
  const auto run = test::runTool("animate " + svg.string() + " -o " + dir.string() +
                                 " --duration 0.04 --no-gust --no-video -q");
  ASSERT_EQ(run.exitCode, 0) << run.err;
  const render::Image ours = render::readPng(dir / "frame_0001.png");
  // The page colour: the corner of our frame (every bundled drawing leaves its corners empty).
  const std::uint8_t* page = ours.pixel(0, 0);
  char colour[8];
  std::snprintf(colour, sizeof colour, "#%02x%02x%02x", page[0], page[1], page[2]);
  const fs::path refFile = dir / "librsvg.png";
  const std::string command = "rsvg-convert -w " + std::to_string(ours.width) + " -h " +
                              std::to_string(ours.height) + " -b '" + colour + "' -o '" +
                              refFile.string() + "' '" + svg.string() + "'";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const render::Image ref = render::readPng(refFile);
  ASSERT_EQ(ref.width, ours.width);
  ASSERT_EQ(ref.height, ours.height);
  const std::uint8_t* refPage = ref.pixel(0, 0);

  const double oursNearTheirs = inkNear(ours, page, ref, refPage, 2);
  const double theirsNearOurs = inkNear(ref, refPage, ours, page, 2);
  RecordProperty("ours_near_librsvg", std::to_string(oursNearTheirs));
  RecordProperty("librsvg_near_ours", std::to_string(theirsNearOurs));
  EXPECT_GE(oursNearTheirs, 0.95) << svg;
  EXPECT_GE(theirsNearOurs, 0.95) << svg;
  double sum = 0.0;
  long shared = 0;
  for (int y = 0; y < ours.height; ++y)
    for (int x = 0; x < ours.width; ++x)
      if (inked(ours, x, y, page) && inked(ref, x, y, refPage)) {
        for (int k = 0; k < 3; ++k) sum += std::abs(ours.pixel(x, y)[k] - ref.pixel(x, y)[k]);
        ++shared;
      }
  const double mean = shared ? sum / (3.0 * static_cast<double>(shared)) : 0.0;
  RecordProperty("colour_difference", std::to_string(mean));
  EXPECT_LE(mean, 30.0) << svg;
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Bundled, DrawingPicture, ::testing::ValuesIn(bundledDrawings()),
                         [](const ::testing::TestParamInfo<fs::path>& info) {
                           std::string name = info.param.parent_path().filename().string() + "_" +
                                              info.param.stem().string();
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

}  // namespace
}  // namespace sc
