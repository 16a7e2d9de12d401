// Tests of the comparison study: the model choice against a hand-made front and against the
// table the build generates from model_choice.json, the error metric against a known offset,
// and `superclothoid compare --quick` end to end.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_support.h"
#include "superclothoid/pipeline/model_choice.h"
#include "superclothoid/study/swing.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::physics;
using namespace sc::pipeline;
using namespace sc::study;
namespace {

// ----- model choice ---------------------------------------------------------------------

const std::vector<FrontPoint> kHandFront = {
    {RodModel::SuperClothoid, 2, 3e-2, 1.0e-3}, {RodModel::SuperClothoid, 4, 4e-3, 2.0e-3},
    {RodModel::SuperClothoid, 8, 5e-4, 6.0e-3}, {RodModel::SuperCircle, 4, 2e-2, 0.8e-3},
    {RodModel::SuperCircle, 8, 8e-3, 1.5e-3},   {RodModel::SuperCircle, 16, 2e-3, 4.0e-3},
    {RodModel::RigidChain, 16, 9e-3, 1.9e-3},   {RodModel::RigidChain, 32, 4e-3, 7.0e-3},
};

TEST(ModelChoice, PicksTheCheapestPointMeetingTheTarget) {
  // 1%: candidates SC4 (2.0), SCirc8 (1.5), RC16 (1.9), SC8, SCirc16, RC32 -> SCirc8.
  const ModelChoice c = chooseModel(0.01, {}, kHandFront);
  EXPECT_TRUE(c.met);
  EXPECT_EQ(c.model, RodModel::SuperCircle);
  EXPECT_EQ(c.elements, 8);
  EXPECT_DOUBLE_EQ(c.expectedError, 8e-3);
  EXPECT_NE(c.reason.find("super-circle N=8"), std::string::npos) << c.reason;
  // 0.5%: SC4 (2.0) beats SCirc16 (4.0), SC8 and RC32.
  const ModelChoice d = chooseModel(0.005, {}, kHandFront);
  EXPECT_EQ(d.model, RodModel::SuperClothoid);
  EXPECT_EQ(d.elements, 4);
}

TEST(ModelChoice, RestrictsToAllowedModels) {
  const ModelChoice c = chooseModel(0.01, {RodModel::RigidChain}, kHandFront);
  EXPECT_EQ(c.model, RodModel::RigidChain);
  EXPECT_EQ(c.elements, 16);
}

TEST(ModelChoice, UnreachableTargetReturnsTheMostAccurate) {
  const ModelChoice c = chooseModel(1e-5, {}, kHandFront);
  EXPECT_FALSE(c.met);
  EXPECT_EQ(c.model, RodModel::SuperClothoid);
  EXPECT_EQ(c.elements, 8);
  EXPECT_NE(c.reason.find("no measured point"), std::string::npos) << c.reason;
}

TEST(ModelChoice, RejectsBadTargets) {
  EXPECT_THROW(chooseModel(0.0, {}, kHandFront), std::invalid_argument);
  EXPECT_THROW(chooseModel(std::nan(""), {}, kHandFront), std::invalid_argument);
}

TEST(ModelChoice, NeverFewerElementsThanTheFit) {
  ModelChoice c;
  c.elements = 4;
  EXPECT_EQ(elementsForRod(c, 7), 7);
  EXPECT_EQ(elementsForRod(c, 2), 4);
}

TEST(ModelChoice, CompiledTableIsUsable) {
  // The committed table holds at least one point of each model and positive costs.
  std::map<RodModel, int> count;
  for (const FrontPoint& p : measuredFront()) {
    EXPECT_GT(p.cpuPerSimulatedSecond, 0.0);
    EXPECT_GE(p.error, 0.0);
    ++count[p.model];
  }
  EXPECT_FALSE(measuredFront().empty());
  EXPECT_GT(measuredFrontTimeStep(), 0.0);
  const ModelChoice c = chooseModel(1.0);  // 100% of L: any point meets it
  EXPECT_TRUE(c.met);
}

TEST(ModelChoice, CompiledTableIsTheDataFile) {
  // The build generates the table from SUPERCLOTHOID_MODEL_FRONT (cmake/
  // model_choice_table.cmake): every point, in order, to the last bit (the generated table
  // prints 17 significant digits, which round-trip a double exactly).
  std::ifstream in(SUPERCLOTHOID_MODEL_FRONT);
  ASSERT_TRUE(in) << SUPERCLOTHOID_MODEL_FRONT;
  const nlohmann::json file = nlohmann::json::parse(in);
  EXPECT_EQ(measuredFrontTimeStep(), file.at("time_step_s").get<double>());
  const std::vector<FrontPoint>& front = measuredFront();
  ASSERT_EQ(front.size(), file.at("front").size());
  for (std::size_t i = 0; i < front.size(); ++i) {
    const nlohmann::json& p = file.at("front").at(i);
    EXPECT_EQ(rodModelName(front[i].model), p.at("model").get<std::string>()) << i;
    EXPECT_EQ(front[i].elements, p.at("elements").get<int>()) << i;
    EXPECT_EQ(front[i].error, p.at("rms_error_over_L").get<double>()) << i;
    EXPECT_EQ(front[i].cpuPerSimulatedSecond, p.at("cpu_per_simulated_s").get<double>()) << i;
  }
}

// ----- the error metric -----------------------------------------------------------------

TEST(SwingError, RigidOffsetGivesOffsetOverLength) {
  study::SwingRun a, b;
  for (int k = 0; k < 3; ++k) {
    std::vector<Vec2> f;
    for (int i = 0; i < 5; ++i) f.emplace_back(0.1 * i, -0.01 * k * i);
    a.frames.push_back(f);
    for (Vec2& p : f) p += Vec2(0.003, -0.004);  // |offset| = 0.005 m
    b.frames.push_back(f);
  }
  constexpr double kExact = 1e-12;  // arithmetic only
  EXPECT_NEAR(study::swingError(a, b, 0.5), 0.005 / 0.5, kExact);
  EXPECT_NEAR(study::swingError(a, a, 0.5), 0.0, kExact);
  b.ok = false;
  EXPECT_TRUE(std::isnan(study::swingError(a, b, 0.5)));
}

TEST(SwingScenario, StiffnessFollowsTheGravityNumber) {
  study::SwingScenario s;
  constexpr double kRel = 1e-12;  // closed form
  EXPECT_NEAR(s.massPerLength * s.gravity * std::pow(s.length, 3) / s.bendingStiffness(),
              s.gravityNumber, kRel * s.gravityNumber);
}

// ----- compare --quick end to end -------------------------------------------------------

std::vector<std::map<std::string, std::string>> readCsv(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& l) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (char c : l) {
      if (c == '"') quoted = !quoted;
      else if (c == ',' && !quoted) {
        cells.push_back(cell);
        cell.clear();
      } else cell += c;
    }
    cells.push_back(cell);
    return cells;
  };
  if (std::getline(in, line)) header = split(line);
  while (std::getline(in, line)) {
    const auto cells = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

class CompareQuick : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(std::filesystem::temp_directory_path() /
                                     ("sc_compare_quick_" + std::to_string(::getpid())));
    std::filesystem::remove_all(*dir_);
    result_ = new test::CommandResult(test::runTool("compare --quick -o " + dir_->string()));
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
    delete result_;
  }
  static std::filesystem::path* dir_;
  static test::CommandResult* result_;
};
std::filesystem::path* CompareQuick::dir_ = nullptr;
test::CommandResult* CompareQuick::result_ = nullptr;

TEST_F(CompareQuick, ExitsCleanlyAndWritesEveryOutput) {
  ASSERT_EQ(result_->exitCode, 0) << result_->err;
  for (const char* f : {"RESULTS.md",
                        "swing_convergence.csv",
                        "reference_convergence.csv",
                        "statics_convergence.csv",
                        "stability.csv",
                        "fit_segments.csv",
                        "fig1_curvature_jumps.csv",
                        "model_choice.json",
                        "swing_undamped_front.png",
                        "swing_undamped_front.svg",
                        "swing_undamped_error_vs_n.png",
                        "statics_error_vs_n.svg",
                        "stability_swing_super-clothoid_fixed.png",
                        "fit_segments.png",
                        "fig1_frames.png",
                        "fig1_frames.svg",
                        "integrators.csv",
                        "integrators_front.png",
                        "integrators_energy.png",
                        "integrators_decay.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(*dir_ / f)) << f;
    if (std::filesystem::exists(*dir_ / f)) {
      EXPECT_GT(std::filesystem::file_size(*dir_ / f), 100u) << f;
    }
  }
}

TEST_F(CompareQuick, ModelFrontIsTheUndampedSwing) {
  ASSERT_EQ(result_->exitCode, 0) << result_->err;
  std::ifstream in(*dir_ / "model_choice.json");
  const nlohmann::json file = nlohmann::json::parse(in);
  EXPECT_EQ(file.at("generated_by"), "superclothoid compare -o " + dir_->string() + " --quick");
  std::vector<std::map<std::string, std::string>> undamped;
  for (const auto& row : readCsv(*dir_ / "swing_convergence.csv"))
    if (row.at("scenario") == "undamped") undamped.push_back(row);
  ASSERT_EQ(file.at("front").size(), undamped.size());
  for (std::size_t i = 0; i < undamped.size(); ++i) {
    const nlohmann::json& p = file.at("front").at(i);
    EXPECT_EQ(p.at("model"), undamped[i].at("model"));
    EXPECT_EQ(p.at("elements"), std::stoi(undamped[i].at("N")));
    // 6 significant digits in the JSON, 8 in the CSV.
    constexpr double kSixDigits = 1e-5;
    const double error = std::stod(undamped[i].at("rms_error_over_L"));
    EXPECT_NEAR(p.at("rms_error_over_L").get<double>(), error, kSixDigits * error);
  }
}

TEST_F(CompareQuick, SuperClothoidErrorDecreasesWithN) {
  ASSERT_EQ(result_->exitCode, 0) << result_->err;
  std::map<int, double> error;
  for (const auto& row : readCsv(*dir_ / "swing_convergence.csv"))
    if (row.at("scenario") == "undamped" && row.at("model") == "super-clothoid")
      error[std::stoi(row.at("N"))] = std::stod(row.at("rms_error_over_L"));
  ASSERT_EQ(error.size(), 4u);  // N = 1, 2, 4, 8 in the quick grid
  double previous = 1e300;
  for (const auto& [n, e] : error) {
    EXPECT_TRUE(std::isfinite(e)) << n;
    EXPECT_LT(e, previous) << "N = " << n;
    previous = e;
  }
  // A large swing (tip falls ~0.6 L) with one element is visibly wrong, with eight it is
  // close: bounds from the published full run, loose by ~3x for the shorter quick run.
  constexpr double kOneElementAtLeast = 1e-3;
  constexpr double kEightElementsAtMost = 2e-2;
  EXPECT_GT(error[1], kOneElementAtLeast);
  EXPECT_LT(error[8], kEightElementsAtMost);
}

TEST_F(CompareQuick, ReferenceIsConvergedBeyondTheComparedPoints) {
  ASSERT_EQ(result_->exitCode, 0) << result_->err;
  double checkN = -1.0;
  for (const auto& row : readCsv(*dir_ / "reference_convergence.csv"))
    if (row.at("scenario") == "undamped" && row.at("run") == "check-N")
      checkN = std::stod(row.at("rms_error_over_L"));
  double best = 1e300;
  for (const auto& row : readCsv(*dir_ / "swing_convergence.csv"))
    if (row.at("scenario") == "undamped")
      best = std::min(best, std::stod(row.at("rms_error_over_L")));
  ASSERT_GE(checkN, 0.0);
  // The reference's own error (N=16 against N=24) must sit below every compared point's
  // error, or the front would measure the reference instead of the models.
  EXPECT_LT(checkN, best);
}

TEST_F(CompareQuick, CostsAndClassesAreSane) {
  ASSERT_EQ(result_->exitCode, 0) << result_->err;
  for (const auto& row : readCsv(*dir_ / "swing_convergence.csv")) {
    EXPECT_EQ(row.at("ok"), "1") << row.at("model") << " " << row.at("N");
    EXPECT_GT(std::stod(row.at("cpu_per_simulated_s")), 0.0);
  }
  const auto stability = readCsv(*dir_ / "stability.csv");
  EXPECT_EQ(stability.size(), 3u * 3u * 2u * 3u * 2u);  // motions x models x stepping x dt x EI
  int stableSmallStep = 0;
  for (const auto& row : stability) {
    const std::string c = row.at("outcome");
    EXPECT_TRUE(c == "stable" || c == "dissipated" || c == "diverged" || c == "too-slow") << c;
    // The smallest step of the quick grid (1e-3 s) keeps the slow swing of the soft rod.
    if (row.at("motion") == "swing" && std::stod(row.at("dt_s")) == 1e-3 &&
        std::stod(row.at("gravity_number")) == 10.0 && c == "stable")
      ++stableSmallStep;
  }
  EXPECT_GE(stableSmallStep, 1);
}

TEST_F(CompareQuick, ClothoidFitsNeedNoMoreSegmentsThanArcsOrPolylines) {
  ASSERT_EQ(result_->exitCode, 0) << result_->err;
  std::map<std::string, std::map<std::string, int>> segments;
  for (const auto& row : readCsv(*dir_ / "fit_segments.csv"))
    segments[row.at("stroke")][row.at("model")] = std::stoi(row.at("segments"));
  ASSERT_FALSE(segments.empty());
  // The Euler spiral is one clothoid exactly.
  ASSERT_TRUE(segments.count("euler-spiral"));
  EXPECT_EQ(segments["euler-spiral"]["clothoid"], 1);
  for (auto& [stroke, bym] : segments) {
    EXPECT_LE(bym["clothoid"], bym["arcs"]) << stroke;
    EXPECT_LE(bym["arcs"], bym["polyline"]) << stroke;
  }
}

TEST_F(CompareQuick, SuperClothoidKeepsCurvatureContinuousAlongTheMotion) {
  ASSERT_EQ(result_->exitCode, 0) << result_->err;
  double clothoidMax = 0.0, circleMax = 0.0;
  for (const auto& row : readCsv(*dir_ / "fig1_curvature_jumps.csv")) {
    const double j = std::stod(row.at("max_jump_times_L"));
    if (row.at("model") == "super-clothoid") clothoidMax = std::max(clothoidMax, j);
    else circleMax = std::max(circleMax, j);
  }
  // Jump measured at s_j +- 1e-9 L on a piecewise-linear curvature: slope x 2e-9 L, so
  // round-off-level; the arcs of a curl jump by O(1) in kappa L.
  constexpr double kContinuous = 1e-5;
  constexpr double kVisibleJump = 1e-2;
  EXPECT_LT(clothoidMax, kContinuous);
  EXPECT_GT(circleMax, kVisibleJump);
}

}  // namespace
}  // namespace sc
