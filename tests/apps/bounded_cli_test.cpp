// Bounded and honest (docs/DESIGN.md, Errors and failures): each case the adversarial sweep
// found ends with its exit code and a one-line message naming the file, the key and the limit.
// The limits make these cases fast: each is refused before any work, or stops at a bound.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_support.h"

namespace sc {
namespace {

using nlohmann::json;
using test::runTool;

// The sample cantilever, 0.2 s: a valid scene each case spoils in one place.
json baseScene() {
  return json::parse(R"({
    "gravity": [0, -9.81], "duration": 0.2, "dt": 0.002, "fps": 30,
    "rods": [{"name": "cantilever", "points": [[0.2, 1.0], [1.2, 1.0]],
              "model": "super-clothoid", "elements": 5,
              "material": {"EI": 0.0981, "rhoS": 0.1, "damping": 0.01},
              "rest": "straight"}]})");
}

class BoundedCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("sc_bounded_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const json& scene, const std::string& name = "scene.json") {
    const auto file = dir_ / name;
    std::ofstream(file) << scene.dump();
    return file.string();
  }
  // Runs `simulate` on the spoilt scene; expects exit 2 and every fragment in one line.
  void expectRefused(const json& scene, std::initializer_list<std::string> fragments,
                     const std::string& extra = "") {
    const std::string file = write(scene);
    const auto r = runTool("simulate " + file + " -q -o " + (dir_ / "t.json").string() + extra);
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
    for (const std::string& f : fragments) EXPECT_NE(r.err.find(f), std::string::npos) << r.err;
    // Nothing is written for a refused run.
    EXPECT_FALSE(std::filesystem::exists(dir_ / "t.json"));
  }
  std::filesystem::path dir_;
};

TEST_F(BoundedCli, HugeMagnitudesAreRefusedByKey) {
  json s = baseScene();
  s["rods"][0]["points"][1][0] = 1e308;
  expectRefused(s, {"scene.json", "$.rods[0].points[1]", "1e308", "1e6 m"});
  s = baseScene();
  s["rods"][0]["material"]["rhoS"] = 1e308;
  expectRefused(s, {"$.rods[0].material.rhoS", "(0, 1e6] kg/m", "got 1e308"});
  s = baseScene();
  s["gravity"] = {0, -1e308};
  expectRefused(s, {"$.gravity", "10000 m/s^2"});
  s = baseScene();
  s["ground"] = {{"y", 1e308}};
  expectRefused(s, {"$.ground.y", "[-1e6, 1e6] m"});
  s = baseScene();
  s["rods"][0]["left_end"] = {
      {"position", {{"sine", {{"amplitude", {0.01, 0}}, {"frequency", 1e9}}}}},
      {"angle", "clamped"}};
  expectRefused(s, {"$.rods[0].left_end.position.sine.frequency", "10000] Hz"});
}

TEST_F(BoundedCli, ADriveTheStepCannotFollowIsRefused) {
  json s = baseScene();  // dt = 0.002 s follows at most 1 / (2 dt) = 250 Hz
  s["rods"][0]["left_end"] = {
      {"position", {{"sine", {{"amplitude", {0.01, 0}}, {"frequency", 1000}}}}},
      {"angle", "clamped"}};
  expectRefused(s, {"$.rods[0].left_end", "1000 Hz", "dt <= 0.0005 s"});
}

TEST_F(BoundedCli, AmbiguousOrIncompleteRodsAreRefused) {
  json s = baseScene();
  s["rods"][0]["curve"] = {{"r0", {0, 0}}, {"theta0", 0}, {"lengths", {0.1}}, {"kappa", {0, 0}}};
  expectRefused(s, {"$.rods[0].points", "not both \"curve\" and \"points\""});
  s = baseScene();
  s["rods"][0].erase("material");
  expectRefused(s, {"$.rods[0]", "\"material\""});
  s = baseScene();  // the rod is 1 m long
  s["forces"] = {{{"rod", "cantilever"}, {"s", 5}, {"force", {0, -1}}}};
  expectRefused(s, {"$.forces[0].s", "[0, 1] m", "got 5"});
}

TEST_F(BoundedCli, RunSizesPastTheLimitsAreRefusedBeforeAnyWork) {
  json s = baseScene();
  s["rods"][0]["elements"] = 100000;
  expectRefused(s, {"$.rods[0].elements", "100000 elements", "limit of 500", "--max-elements"});
  s = baseScene();
  s["duration"] = 100;
  s["fps"] = 10000;  // 1e6 frames
  expectRefused(s, {"1e6 frames", "limit of 100000", "--max-frames"});
  s = baseScene();
  s["duration"] = 1e308;
  expectRefused(s, {"$.duration", "(0, 1e7] s"});
  s = baseScene();
  s["dt"] = 1e-12;
  expectRefused(s, {"$.dt", "[1e-9, 1] s"});
  // The same limits hold for the command line's overrides, which are checked in one line
  // with readable numbers (CLI11's own check wrote the largest double in 300 digits).
  expectRefused(baseScene(), {"--fps", "(0, 10000]", "1e7"}, " --fps 1e7");
  expectRefused(baseScene(), {"steps", "limit of 10000000", "--max-steps"}, " --dt 1e-9");
  const auto tolerance = runTool("fit /nonexistent.svg --tolerance 0");
  EXPECT_EQ(tolerance.exitCode, 2);
  EXPECT_NE(tolerance.err.find("expected a number > 0, got 0"), std::string::npos) << tolerance.err;
  EXPECT_EQ(std::count(tolerance.err.begin(), tolerance.err.end(), '\n'), 1) << tolerance.err;
  EXPECT_EQ(tolerance.err.find("179769"), std::string::npos) << tolerance.err;
}

TEST_F(BoundedCli, RaisingALimitLetsTheRunThrough) {
  json s = baseScene();
  s["rods"][0]["elements"] = 501;
  s["duration"] = 0.004;
  const std::string file = write(s);
  const auto out = (dir_ / "t.json").string();
  EXPECT_EQ(runTool("simulate " + file + " -q -o " + out).exitCode, 2);
  const auto r = runTool("simulate " + file + " -q -o " + out + " --max-elements 501");
  EXPECT_EQ(r.exitCode, 0) << r.err;
}

TEST_F(BoundedCli, AnUnwritableOutputIsBadInputInEveryCommand) {
  const std::string scene = write(baseScene());
  const auto simulate = runTool("simulate " + scene + " -q -o /nonexistent/t.json");
  EXPECT_EQ(simulate.exitCode, 2) << simulate.err;
  EXPECT_NE(simulate.err.find("/nonexistent/t.json"), std::string::npos) << simulate.err;
  const auto trajectory = (dir_ / "t.json").string();
  ASSERT_EQ(runTool("simulate " + scene + " -q -o " + trajectory).exitCode, 0);
  const auto render = runTool("render " + trajectory + " -q -o /proc/no/frames");
  EXPECT_EQ(render.exitCode, 2) << render.err;
  const auto plot = runTool("plot " SUPERCLOTHOID_SOURCE_DIR
                            "/samples/curves/spiral.json -o /nonexistent/plot.png");
  EXPECT_EQ(plot.exitCode, 2) << plot.err;
  EXPECT_NE(plot.err.find("/nonexistent/plot.png"), std::string::npos) << plot.err;
}

// A run that stops at the time limit keeps what it has, says so, and exits 1.
TEST_F(BoundedCli, TheTimeLimitStopsARunWithItsFramesMarkedIncomplete) {
  json s = baseScene();
  s["duration"] = 1e5;  // a day of simulation: far more than the limit allows
  s["dt"] = 0.01;
  s["fps"] = 0.5;
  const std::string file = write(s);
  const auto out = dir_ / "t.json";
  const auto r = runTool("simulate " + file + " -q -o " + out.string() + " --time-limit 0.5");
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find("incomplete"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("time limit"), std::string::npos) << r.err;
  ASSERT_TRUE(std::filesystem::exists(out));
  const json t = json::parse(test::slurp(out));
  EXPECT_FALSE(t["stats"]["complete"].get<bool>());
  EXPECT_NE(t["stats"]["stopped"].get<std::string>().find("time limit"), std::string::npos);
  // Frames are 2 s apart, recorded up to where the run stopped; every value in them finite
  // (nlohmann writes a non-finite double as null, which get<double> refuses).
  ASSERT_GE(t["frames"].size(), 1u);
  const double last = t["frames"].back()["t"].get<double>();
  EXPECT_LT(last, 1e5);
  for (const auto& p : t["frames"].back()["rods"][0]["points"])
    EXPECT_TRUE(std::isfinite(p[0].get<double>()) && std::isfinite(p[1].get<double>()));
}

}  // namespace
}  // namespace sc
