// `superclothoid fit`: bundled sketches fit, the curves file reads back, bad input exits 2.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "cli_support.h"
#include "superclothoid/geometry/curves_file.h"

namespace sc {
using namespace sc::geometry;
namespace {

const std::string kSource = SUPERCLOTHOID_SOURCE_DIR;

TEST(FitCommand, FitsABundledSvgAndWritesTheCurvesFile) {
  const auto out = std::filesystem::temp_directory_path() / "sc_fit_flower.json";
  const auto r =
      test::runTool("fit " + kSource + "/samples/sketches/flower.svg -o " + out.string());
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("stem"), std::string::npos);
  EXPECT_NE(r.out.find("rms"), std::string::npos);
  const CurvesDocument doc = readCurvesFile(out);
  EXPECT_EQ(doc.width, 600);
  EXPECT_GE(doc.curves.size(), 10u);
  for (const CurveRecord& c : doc.curves)
    EXPECT_LE(c.rmsError, 1.0) << c.name;  // the default tolerance
  std::filesystem::remove(out);
}

TEST(FitCommand, CompareAndModels) {
  const auto r = test::runTool("fit " + kSource + "/samples/sketches/grass.svg --compare");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("arcs"), std::string::npos);
  const auto p = test::runTool("fit " + kSource +
                               "/samples/sketches/strokes.json --model polyline --segments 3");
  ASSERT_EQ(p.exitCode, 0) << p.err;
  EXPECT_NE(p.out.find("segments   3"), std::string::npos) << p.out;
}

TEST(FitCommand, BadInputExitsTwoWithOneLine) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto bad = dir / "sc_bad_sketch.svg";
  std::ofstream(bad) << "<svg><path d=\"M 0 0 L 1\"/></svg>";
  const auto r = test::runTool("fit " + bad.string());
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("path 'path1' (line 1) attribute d"), std::string::npos) << r.err;
  std::filesystem::remove(bad);
  EXPECT_EQ(test::runTool("fit nothing.txt").exitCode, 2);
  EXPECT_EQ(test::runTool("fit " + kSource + "/samples/sketches/grass.svg --model spline").exitCode,
            2);
}

}  // namespace
}  // namespace sc
