// The `superclothoid simulate` command: exit codes, summary, no partial output.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_support.h"

namespace sc {
namespace {

TEST(SimulateCommand, WritesTrajectoryAndSummary) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("sc_sim_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto out = dir / "t.json";
  const auto r = test::runTool(std::string("simulate ") + SUPERCLOTHOID_SOURCE_DIR +
                               "/samples/cantilever/scene.json -o " + out.string() +
                               " --duration 0.1 --samples 5");
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("steps"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(test::slurp(out));
  EXPECT_EQ(j["frames"].size(), 4u);  // 0, 1/30, 2/30, 0.1
  EXPECT_EQ(j["frames"][0]["rods"][0]["points"].size(), 5u);
  std::filesystem::remove_all(dir);
}

TEST(SimulateCommand, IntegratorOverride) {
  // --integrator picks the scheme: the undamped heavy swing keeps its energy with the
  // default (implicit midpoint) and loses most of it semi-implicitly at 1/60 s (issue 15:
  // 0.1% against 93% over 5 s; here 1 s, where the semi-implicit scheme loses > 20%).
  const auto dir =
      std::filesystem::temp_directory_path() / ("sc_simint_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto scene = dir / "swing.json";
  std::ofstream(scene) << R"({"duration": 1, "dt": 0.016666666666666666, "adaptive": false,
    "rods": [{"points": [[0, 0], [0.4, 0]], "elements": 4, "rest": "straight",
      "material": {"EI": 0.00125568, "rhoS": 0.02}}]})";
  auto lostFraction = [&](const std::string& integrator) {
    const auto out = dir / (integrator + ".json");
    const auto r = test::runTool("simulate " + scene.string() + " -o " + out.string() +
                                 (integrator.empty() ? "" : " --integrator " + integrator));
    EXPECT_EQ(r.exitCode, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(test::slurp(out));
    double e0 = 0.0, worst = 0.0;
    for (const auto& f : j["frames"]) {
      const auto& e = f["rods"][0]["energy"];
      const double total =
          e["kinetic"].get<double>() + e["elastic"].get<double>() + e["gravity"].get<double>();
      if (&f == &j["frames"][0]) e0 = total;
      worst = std::max(worst, std::abs(total - e0));
    }
    // The swing's energy scale E0 - E_eq = 5.75e-3 J (solveStatics; integrator_test.cpp).
    return worst / 5.75e-3;
  };
  EXPECT_LT(lostFraction(""), 0.02);
  EXPECT_GT(lostFraction("semi-implicit"), 0.2);
  EXPECT_EQ(test::runTool("simulate " + scene.string() + " -o " + (dir / "x.json").string() +
                          " --integrator rk4")
                .exitCode,
            2);
  std::filesystem::remove_all(dir);
}

TEST(SimulateCommand, BadSceneExitsTwoWithoutPartialOutput) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("sc_simbad_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto scene = dir / "bad.json";
  std::ofstream(scene) << R"({"rods": [{"points": [[0, 0], [1, 0]], "material": {"EI": -1}}]})";
  const auto out = dir / "t.json";
  const auto r = test::runTool("simulate " + scene.string() + " -o " + out.string());
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("$.rods[0].material.EI"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  std::ofstream(scene) << R"({"rods": [{"points": [[0, 0], [1, 0]], "model": "rubber"}]})";
  EXPECT_EQ(test::runTool("simulate " + scene.string() + " -o " + out.string()).exitCode, 2);
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(
      test::runTool("simulate " + (dir / "missing.json").string() + " -o " + out.string()).exitCode,
      2);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sc
