#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_support.h"

namespace sc {
namespace {

using test::runTool;

TEST(Cli, HelpExitsZeroAndListsCommands) {
  const auto r = runTool("--help");
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_NE(r.out.find("eval"), std::string::npos) << r.out;
}

TEST(Cli, VersionPrintsTheVersion) {
  const auto r = runTool("--version");
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_NE(r.out.find("superclothoid " SUPERCLOTHOID_VERSION_STRING), std::string::npos) << r.out;
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(runTool("no-such-command").exitCode, 2);
  EXPECT_EQ(runTool("eval --no-such-option x.json").exitCode, 2);
  EXPECT_EQ(runTool("").exitCode, 2);  // a subcommand is required
  const auto missing = runTool("eval /nonexistent/curves.json");
  EXPECT_EQ(missing.exitCode, 2);
  EXPECT_NE(missing.err.find("/nonexistent/curves.json"), std::string::npos) << missing.err;
}

TEST(Cli, EvalPrintsTheSampleCurve) {
  const auto r = runTool("eval " SUPERCLOTHOID_SOURCE_DIR "/samples/curves/spiral.json -n 3");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_DOUBLE_EQ(j[0]["length"].get<double>(), 600.0);
  // theta(L) = theta0 + sum l (k_e + k_{e+1}) / 2 = 300 (-0.002) + 300 (-0.008) = -3.
  EXPECT_NEAR(j[0]["end_angle"].get<double>(), -3.0, 1e-12);
  EXPECT_EQ(j[0]["samples"].size(), 3u);
  EXPECT_EQ(j[0]["samples"][0][0].get<double>(), 100.0);
}

}  // namespace
}  // namespace sc
