// Scenes: parsing with errors that name file and JSON path, building worlds, the trajectory,
// (the command itself: simulate_cli_test.cpp).
#include "superclothoid/physics/scene.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "superclothoid/io/scene_io.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::physics;
using namespace sc::io;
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
     "material": {"EI": 0.001, "rhoS": 0.01},
     "left_end": {"position": {"sine": {"amplitude": [0.01, 0], "frequency": 2}}, "angle": "free"}},
    {"name": "chain", "points": [[1, 1], [1.2, 1.0]], "model": "rigid-chain", "elements": 4,
     "material": {"EI": 0.001, "rhoS": 0.01},
     "left_end": {"position": "clamped", "angle": {"keyframes": [[0, 0], [0.2, 0.3]], "smooth": true}}}
  ],
  "forces": [{"type": "point", "rod": "stem", "s": 0.2, "force": [0.01, 0], "from": 0, "to": 0.05},
             {"type": "gust", "rod": "line", "force": [0.02, 0], "from": 0.05, "to": 0.1}]
})";

TEST(Scene, ParsesEveryFieldWithUnits) {
  const auto doc = JsonView::parseString(kScene, "scene.json");
  const SceneDef scene = io::parseScene(doc.root());
  ASSERT_EQ(scene.rods.size(), 3u);
  EXPECT_DOUBLE_EQ(scene.pixelsPerMeter, 500.0);
  ASSERT_TRUE(scene.ground.has_value());
  EXPECT_DOUBLE_EQ(scene.ground->y, 0.0);
  EXPECT_DOUBLE_EQ(scene.ground->friction, 0.3);
  EXPECT_EQ(scene.rods[0].model, RodModel::SuperClothoid);
  ASSERT_TRUE(scene.rods[0].curve.has_value());
  EXPECT_DOUBLE_EQ(scene.rods[0].material.internalDamping, 0.01);
  EXPECT_EQ(scene.rods[1].leftEnd.x.end.mode, EndMode::Driven);
  EXPECT_EQ(scene.rods[1].leftEnd.y.end.mode, EndMode::Driven);
  EXPECT_EQ(scene.rods[1].leftEnd.angle.end.mode, EndMode::Free);
  // The sine is centred on the drawn base x = 0.5 once the rod is built: at a quarter period
  // (2 Hz) it is at its crest.
  EXPECT_TRUE(scene.rods[1].leftEnd.x.relativeToDrawn);
  EXPECT_DOUBLE_EQ(buildRod(scene.rods[1]).leftEnd().x.motion.value(0.125), 0.5 + 0.01);
  EXPECT_EQ(scene.rods[2].leftEnd.angle.end.mode, EndMode::Driven);
  ASSERT_EQ(scene.pointForces.size(), 1u);
  ASSERT_EQ(scene.distributedForces.size(), 1u);
  EXPECT_EQ(scene.distributedForces[0].rod, 1u);
  EXPECT_EQ(scene.render.background, "#ffffff");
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
  const SceneDef scene = io::parseScene(doc.root());
  TrajectoryOptions options;
  options.samples = 7;
  const SimulationRecord rec = simulateScene(scene, options);
  ASSERT_EQ(rec.frames.size(), 5u);  // t = 0, 0.05, ..., 0.2
  EXPECT_DOUBLE_EQ(rec.frames[4].t, 0.2);
  EXPECT_EQ(rec.frames[0].rods[0].points.size(), 7u);
  EXPECT_EQ(rec.frames[0].rods[0].q.size(), 6u);  // 3 curvatures + theta0, x0, y0
  // The swinging line has kinetic energy mid-run; the rods are summarised as built.
  EXPECT_GT(rec.frames[2].rods[1].kinetic, 0.0);
  ASSERT_EQ(rec.rods.size(), 3u);
  EXPECT_EQ(rec.rods[2].model, RodModel::RigidChain);
  EXPECT_EQ(rec.rods[2].elements, 4u);
  EXPECT_GT(rec.stats.steps, 0);
  // The first frame is the drawn shape: the stem starts at r0 = (0, 0) pointing up.
  EXPECT_NEAR(rec.frames[0].rods[0].points[0].y(), 0.0, 1e-15);
  // The clamped stem base never moves.
  EXPECT_NEAR(rec.frames[4].rods[0].points[0].x(), 0.0, 1e-15);
}

// Replace `from` by `to` in the sample scene and expect an InputError naming `where`.
void expectError(const std::string& from, const std::string& to, const std::string& where) {
  std::string text = kScene;
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  try {
    const auto doc = JsonView::parseString(text, "bad.json");
    io::parseScene(doc.root());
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

TEST(Scene, UnknownKeysAreErrorsWithTheNearestKnownKey) {
  // A misspelt key is named with its path and the key it most likely meant.
  expectError("\"duration\": 0.2", "\"duraton\": 0.2",
              "unknown key \"duraton\"; did you mean \"duration\"?");
  expectError("\"damping\": 0.01", "\"dampnig\": 0.01",
              "$.rods[0].material: unknown key \"dampnig\"; did you mean \"damping\"?");
  // A key nothing resembles is still named, with the list of known keys.
  expectError("\"fps\": 20", "\"fps\": 20, \"wibble\": \"x\"",
              "$: unknown key \"wibble\" (known: ");
  // The integrator is named, with the names it accepts.
  expectError("\"fps\": 20", "\"fps\": 20, \"integrator\": \"rk4\"",
              "$.integrator: unknown integrator 'rk4' (expected \"implicit-midpoint\" or");
  expectError("\"fps\": 20", "\"fps\": 20, \"adaptive\": {\"tolerance\": -1}",
              "$.adaptive.tolerance");
  expectError("\"friction\": 0.3}", "\"friction\": 0.3, \"bounce\": 1}",
              "$.ground: unknown key \"bounce\"");
  // A loop has no abscissa: an "s" there is refused, not ignored.
  expectError(
      "\"forces\": [",
      "\"constraints\": [{\"type\": \"loop\", \"rod\": \"stem\", \"s\": 0.1}], \"forces\": [",
      "$.constraints[0]: unknown key \"s\"");
}

TEST(Scene, IntegratorAndAdaptiveToleranceAreReadAndWritten) {
  const auto plain = JsonView::parseString(kScene, "plain.json");
  const SceneDef defaults = io::parseScene(plain.root());
  EXPECT_EQ(defaults.integrator, Integrator::Midpoint);  // the scene's default
  EXPECT_EQ(defaults.tolerance, StepOptions{}.tolerance);
  std::string text = kScene;
  const std::string fps = "\"fps\": 20";
  text.replace(text.find(fps), fps.size(),
               fps + ", \"integrator\": \"semi-implicit\", \"adaptive\": {\"tolerance\": 1e-4}");
  const auto doc = JsonView::parseString(text, "given.json");
  const SceneDef given = io::parseScene(doc.root());
  EXPECT_EQ(given.integrator, Integrator::SemiImplicit);
  EXPECT_TRUE(given.adaptive);
  EXPECT_EQ(given.tolerance, 1e-4);
  const auto back = JsonView::parseString(io::sceneToJson(given).dump(), "back.json");
  const SceneDef again = io::parseScene(back.root());
  EXPECT_EQ(again.integrator, Integrator::SemiImplicit);
  EXPECT_EQ(again.tolerance, 1e-4);
}

TEST(Scene, GroundAsANumberOrAnObjectIsTheSameGround) {
  std::string text = kScene;
  const std::string object = "\"ground\": {\"y\": 0.0, \"friction\": 0.3}";
  text.replace(text.find(object), object.size(), "\"ground\": 0.25");
  const auto doc = JsonView::parseString(text, "number.json");
  const SceneDef number = io::parseScene(doc.root());
  ASSERT_TRUE(number.ground.has_value());
  EXPECT_DOUBLE_EQ(number.ground->y, 0.25);
  EXPECT_DOUBLE_EQ(number.ground->friction, GroundDef{}.friction);
  EXPECT_FALSE(number.ground->normal.has_value());
}

}  // namespace
}  // namespace sc
