// `superclothoid fit`: bundled sketches fit, the curves file reads back, bad input exits 2.
#include <algorithm>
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

// Issue 19: values past the limits (limits.h) are bad input, exit 2 with one line naming the
// file, the JSON path or SVG element, and the value written readably. The curves-file cases
// hung `eval` before (its bounding box swept every quarter turn); the 1e308 stroke was dropped
// with exit 0.
TEST(FitCommand, ValuesPastTheLimitsExitTwoNamingThePlace) {
  const auto dir = std::filesystem::temp_directory_path();
  struct Case {
    const char* file;
    const char* command;
    const char* text;
    const char* expected;  // in the one line on stderr
  };
  const Case cases[] = {
      {"sc_kappa.json", "eval",
       R"({"curves": [{"model": "clothoid", "r0": [0, 0], "theta0": 0, "lengths": [1],
           "kappa": [1e10, 1e10]}]})",
       "$.curves[0].kappa[0]: element 0 (length 1) turns by 1e10 rad"},
      {"sc_theta.json", "eval",
       R"({"curves": [{"model": "clothoid", "r0": [0, 0], "theta0": 1e308, "lengths": [1],
           "kappa": [0, 0]}]})",
       "$.curves[0].theta0: expected |theta0| <= 1e6 rad"},
      {"sc_lengths.json", "eval",
       R"({"curves": [{"model": "arcs", "r0": [0, 0], "theta0": 0, "lengths": [1e308],
           "kappa": [1]}]})",
       "$.curves[0].lengths[0]: expected an element length <= 1e12"},
      {"sc_straight.json", "eval",
       R"({"curves": [{"model": "clothoid", "r0": [0, 0], "theta0": 1e17, "lengths": [1],
           "kappa": [0, 0]}]})",
       "got 1e17"},
      {"sc_far.json", "fit", R"({"strokes": [{"points": [[0, 0], [10, 5], [1e308, 0]]}]})",
       "$.strokes[0].points[2]: the point (1e308, 0) lies beyond the coordinate limit"},
      {"sc_nomoveto.svg", "fit", R"(<svg><path id="p" d="L 10 10 20 0"/></svg>)",
       "path 'p' (line 1) attribute d: path data must start with a moveto"},
  };
  for (const Case& c : cases) {
    const auto file = dir / c.file;
    std::ofstream(file) << c.text;
    const auto r = test::runTool(std::string(c.command) + " " + file.string());
    EXPECT_EQ(r.exitCode, 2) << c.file << ": " << r.err;
    EXPECT_NE(r.err.find(file.string() + ": "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;  // one line
    EXPECT_LT(r.err.size(), 400u) << r.err;                               // no 309-digit numbers
    std::filesystem::remove(file);
  }
}

}  // namespace
}  // namespace sc
