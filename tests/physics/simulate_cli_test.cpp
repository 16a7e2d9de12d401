// The `superclothoid simulate` command: exit codes, summary, no partial output.
#include <unistd.h>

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
