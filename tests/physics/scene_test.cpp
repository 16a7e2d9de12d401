// Scenes: parsing with errors that name file and JSON path, building worlds, the trajectory,
// (the command itself: simulate_cli_test.cpp).
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "superclothoid/physics/scene.h"

namespace sc {
namespace {

const char* kScene = R"({
  "gravity": [0, -9.81], "duration": 0.2, "dt": 0.002, "fps": 20, "pixels_per_meter": 500,
  "width": 640, "height": 480, "ground": {"y": 0.0, "friction": 0.3},
  "render": {"background": "#ffffff"},
  "rods": [
    {"name": "stem", "curve": {"r0": [0, 0], "theta0": 1.5708, "lengths": [0.1, 0.1], "kappa": [0, 2, 0]},
     "model": "super-clothoid", "elements": 2,
     "material": {"EI": 0.001, "rhoS": 0.01, "damping": 0.01, "air": 0.0},
     "rest": "as-drawn", "left_end": {"position": "clamped", "angle": "clamped"}, "color": "#00ff00"},
    {"name": "line", "points": [[0.5, 0.5], [0.6, 0.52], [0.7, 0.5]], "model": "super-circle", "elements": 3,
     "left_end": {"position": {"sine": {"amplitude": [0.01, 0], "frequency": 2}}, "angle": "free"}},
    {"name": "chain", "points": [[1, 1], [1.2, 1.0]], "model": "rigid-chain", "elements": 4,
     "left_end": {"position": "clamped", "angle": {"keyframes": [[0, 0], [0.2, 0.3]], "smooth": true}}}
  ],
  "forces": [{"type": "point", "rod": "stem", "s": 0.2, "force": [0.01, 0], "from": 0, "to": 0.05},
             {"type": "gust", "rod": "line", "force": [0.02, 0], "from": 0.05, "to": 0.1}]
})";

TEST(Scene, ParsesEveryFieldWithUnits) {
  const auto doc = JsonView::parseString(kScene, "scene.json");
  const SceneDef scene = parseScene(doc.root());
  ASSERT_EQ(scene.rods.size(), 3u);
  EXPECT_DOUBLE_EQ(scene.pixelsPerMeter, 500.0);
  EXPECT_DOUBLE_EQ(*scene.groundY, 0.0);
  EXPECT_EQ(scene.rods[0].model, RodModel::SuperClothoid);
  ASSERT_TRUE(scene.rods[0].curve.has_value());
  EXPECT_DOUBLE_EQ(scene.rods[0].material.damping, 0.01);
  EXPECT_EQ(scene.rods[1].leftEnd.x.mode, EndMode::Driven);
  EXPECT_EQ(scene.rods[1].leftEnd.y.mode, EndMode::Driven);
  EXPECT_EQ(scene.rods[1].leftEnd.angle.mode, EndMode::Free);
  EXPECT_DOUBLE_EQ(scene.rods[1].leftEnd.x.motion.value(0.125), 0.5 + 0.01);
  EXPECT_EQ(scene.rods[2].leftEnd.angle.mode, EndMode::Driven);
  ASSERT_EQ(scene.forces.size(), 2u);
  EXPECT_EQ(scene.forces[1].kind, ForceDef::Kind::Gust);
}

TEST(Scene, PolylineApproximationKeepsLengthAndEnds) {
  // A quarter circle of radius 1 as a fine polyline: uniform elements with curvatures from
  // the turning angles reproduce it closely (not a fit: ~1e-4 at 8 elements).
  std::vector<Vec2> pts;
  for (int i = 0; i <= 400; ++i) {
    const double a = 0.5 * M_PI * i / 400.0;
    pts.emplace_back(std::cos(a), std::sin(a));
  }
  for (RodModel model : {RodModel::SuperClothoid, RodModel::SuperCircle, RodModel::RigidChain}) {
    const AngleBasisCurve c = approximatePolyline(pts, model, 8);
    // Clothoid and arcs keep the polyline's length; the chain's chords are shorter by
    // L (turn per element)^2 / 24 = 1.6e-3; the 400-chord input is itself 1.0e-6 short.
    EXPECT_NEAR(c.length(), 0.5 * M_PI, model == RodModel::RigidChain ? 3e-3 : 2e-6)
        << rodModelName(model);
    const double endError = (c.position(c.length()) - Vec2(0, 1)).norm();
    std::printf("%s: end error %.2e\n", std::string(rodModelName(model)).c_str(), endError);
    EXPECT_LT(endError, 5e-3) << rodModelName(model);
  }
}

TEST(Scene, SimulatesAndRecordsFrames) {
  const auto doc = JsonView::parseString(kScene, "scene.json");
  const SceneDef scene = parseScene(doc.root());
  TrajectoryOptions options;
  options.samples = 7;
  const SimulationRecord rec = simulateScene(scene, options);
  const nlohmann::json j = rec.toJson();
  ASSERT_EQ(j["frames"].size(), 5u);  // t = 0, 0.05, ..., 0.2
  EXPECT_DOUBLE_EQ(j["frames"][4]["t"].get<double>(), 0.2);
  EXPECT_EQ(j["frames"][0]["rods"][0]["points"].size(), 7u);
  EXPECT_EQ(j["frames"][0]["rods"][0]["q"].size(), 6u);  // 3 curvatures + theta0, x0, y0
  EXPECT_TRUE(j["frames"][2]["rods"][1]["energy"].contains("kinetic"));
  EXPECT_EQ(j["scene"]["render"]["background"], "#ffffff");
  EXPECT_EQ(j["scene"]["rods"][0]["color"], "#00ff00");
  EXPECT_EQ(j["scene"]["rods"][2]["model"], "rigid-chain");
  EXPECT_GT(j["stats"]["steps"].get<long long>(), 0);
  // The first frame is the drawn shape: the stem starts at r0 = (0, 0) pointing up.
  EXPECT_NEAR(j["frames"][0]["rods"][0]["points"][0][1].get<double>(), 0.0, 1e-15);
  // The clamped stem base never moves.
  EXPECT_NEAR(j["frames"][4]["rods"][0]["points"][0][0].get<double>(), 0.0, 1e-15);
}

// Replace `from` by `to` in the sample scene and expect an InputError naming `where`.
void expectError(const std::string& from, const std::string& to, const std::string& where) {
  std::string text = kScene;
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  try {
    const auto doc = JsonView::parseString(text, "bad.json");
    parseScene(doc.root());
    FAIL() << "expected an InputError for " << to;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << e.what();
  }
}

TEST(Scene, BadInputNamesFileAndJsonPath) {
  expectError("\"EI\": 0.001", "\"EI\": -1", "$.rods[0].material.EI");
  expectError("\"rhoS\": 0.01", "\"rhoS\": \"heavy\"", "$.rods[0].material.rhoS");
  expectError("\"model\": \"super-circle\"", "\"model\": \"spline\"", "$.rods[1].model");
  expectError("[[1, 1], [1.2, 1.0]]", "[[1, 1], [1, 1]]", "$.rods[2]");
  expectError("\"rod\": \"line\"", "\"rod\": \"nope\"", "$.forces[1].rod");
  expectError("\"duration\": 0.2", "\"duration\": -3", "$.duration");
  expectError("\"angle\": \"free\"", "\"angle\": \"loose\"", "$.rods[1].left_end.angle");
  expectError("\"elements\": 4", "\"elements\": 0", "$.rods[2].elements");
  expectError("\"rest\": \"as-drawn\"", "\"rest\": \"bent\"", "$.rods[0].rest");
}

}  // namespace
}  // namespace sc
