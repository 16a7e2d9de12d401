#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "cli_support.h"
#include "superclothoid/io/scene_io.h"
#include "superclothoid/physics/scene.h"
#include "superclothoid/pipeline/animate.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::physics;
using namespace sc::render;
using namespace sc::io;
using namespace sc::pipeline;
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const fs::path kSamples = fs::path(SUPERCLOTHOID_SOURCE_DIR) / "samples";
const char* kSketchSamples[] = {"flowers", "grass", "cat", "statuette"};

fs::path tempDir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("sc_pipeline_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

SceneDef assemble(const fs::path& input, bool gust = true) {
  pipeline::AnimateOptions options;
  options.input = input;
  options.gust = gust;
  std::vector<std::string> notes;
  std::vector<pipeline::StageReport> stages;
  return pipeline::assembleScene(options, notes, stages);
}

TEST(Pipeline, SketchStrokesBecomeWorldCurves) {
  // A quarter circle of radius 100 px drawn in a 400 x 300 px sketch (y down), centre
  // (100, 250), from (200, 250) up to (100, 150): counter-clockwise on screen is clockwise
  // in the world (y up), so the world curvature is +1 / 0.1 m (turning left in world axes)
  // ... with the y flip the screen's clockwise-looking arc becomes counter-clockwise.
  const fs::path dir = tempDir("arc");
  json sketch = {{"width", 400}, {"height", 300}, {"strokes", json::array()}};
  json points = json::array();
  for (int i = 0; i <= 60; ++i) {
    const double a = (M_PI / 2) * i / 60.0;
    points.push_back({100 + 100 * std::cos(a), 250 - 100 * std::sin(a)});
  }
  sketch["strokes"].push_back({{"name", "arc"}, {"points", points}});
  std::ofstream(dir / "arc.json") << sketch.dump();
  const SceneDef scene = assemble(dir / "arc.json", /*gust=*/false);
  ASSERT_EQ(scene.rods.size(), 1u);
  ASSERT_TRUE(scene.rods[0].curve.has_value());
  const AngleBasisCurve& curve = *scene.rods[0].curve;
  // The page is 0.5 m tall in the world: 600 px/m, r0 = (200, 300 - 250) / 600 m (the lower
  // end is the root of a stroke that touches nothing).
  const double ppm = 300.0 / 0.5;
  EXPECT_DOUBLE_EQ(scene.pixelsPerMeter, ppm);
  const double kFitTol = 2.0 / ppm;  // 1 px fit tolerance, ends a little looser
  EXPECT_NEAR(curve.origin().x(), 200 / ppm, kFitTol);
  EXPECT_NEAR(curve.origin().y(), 50 / ppm, kFitTol);
  const double r = 100 / ppm;
  EXPECT_NEAR(curve.length(), M_PI / 2 * r, 2 * kFitTol);  // a quarter of 2 pi r
  // 1 / r; the 5% covers the fit's curvature noise at 1 px
  for (double k : curve.coordinates()) EXPECT_NEAR(k, 1.0 / r, 0.05 / r);
  // The pipeline solved the inverse statics itself (the assembly's, docs/DESIGN.md 7).
  EXPECT_EQ(scene.rods[0].rest, RestShape::Explicit);
  // no gust when asked for none
  EXPECT_TRUE(scene.distributedForces.empty() && scene.pointForces.empty());
}

TEST(Pipeline, ClampAtTheLowestEndReversesATopDownStroke) {
  const fs::path dir = tempDir("clamp");
  json sketch = {{"width", 200},
                 {"height", 400},
                 {"strokes", {{{"points", {{100, 50}, {105, 150}, {100, 250}, {95, 350}}}}}}};
  std::ofstream(dir / "sketch.json") << sketch.dump();
  json scene = {{"sketch", "sketch.json"}, {"defaults", {{"clamp", "lowest"}}}};
  std::ofstream(dir / "scene.json") << scene.dump();
  const SceneDef out = assemble(dir / "scene.json");
  // The stroke was drawn top-down; the clamped start is now its bottom end: 50 px above the
  // page's bottom, the page 0.5 m tall (800 px/m).
  EXPECT_NEAR(out.rods[0].curve->origin().y(), 50.0 / 800.0, 2.0 / 800.0);
  // A gust is added only for bare sketches unless the scene asks.
  EXPECT_TRUE(out.distributedForces.empty());
}

TEST(Pipeline, BadStrokeReferencesNameTheJsonPath) {
  const fs::path dir = tempDir("bad");
  json sketch = {{"strokes", {{{"points", {{0, 0}, {10, 0}}}}}}};
  std::ofstream(dir / "sketch.json") << sketch.dump();
  json scene = {{"sketch", "sketch.json"}, {"rods", {{{"stroke", 3}}}}};
  std::ofstream(dir / "scene.json") << scene.dump();
  try {
    assemble(dir / "scene.json");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("$.rods[0].stroke"), std::string::npos) << e.what();
  }
  const auto r = test::runTool("animate " + (dir / "scene.json").string() + " -o " +
                               (dir / "out").string() + " -q");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("stroke index"), std::string::npos) << r.err;
}

TEST(Pipeline, StrictRefusesAMaterialThatCannotHoldTheDrawing) {
  // A 0.3 m upright stem with EI / rhoS far below its threshold (~0.03 m^3/s^2).
  const fs::path dir = tempDir("strict");
  json sketch = {{"width", 300},
                 {"height", 400},
                 {"strokes", {{{"points", {{150, 390}, {160, 290}, {150, 190}, {140, 90}}}}}}};
  std::ofstream(dir / "sketch.json") << sketch.dump();
  json scene = {{"sketch", "sketch.json"},
                {"defaults", {{"material", {{"EI", 1e-7}, {"rhoS", 0.02}}}}}};
  std::ofstream(dir / "scene.json") << scene.dump();
  const auto strict = test::runTool("animate " + (dir / "scene.json").string() + " -o " +
                                    (dir / "out").string() + " --strict --no-video -q");
  EXPECT_EQ(strict.exitCode, 2);
  // The error names the stroke and the material that cannot hold it (the scene's defaults).
  EXPECT_NE(strict.err.find("would fall over as drawn"), std::string::npos) << strict.err;
  EXPECT_NE(strict.err.find("$.defaults.material"), std::string::npos) << strict.err;
  // Without --strict, EI is raised; the note says so in words, --verbose gives the numbers.
  const auto raised = test::runTool("animate " + (dir / "scene.json").string() + " -o " +
                                    (dir / "out").string() + " --duration 0.2 --no-video -q -v");
  EXPECT_EQ(raised.exitCode, 0) << raised.err;
  EXPECT_NE(raised.out.find("x stiffer so that it stands (--strict refuses instead)"),
            std::string::npos)
      << raised.out;
  EXPECT_NE(raised.out.find("EI raised from 1e-07"), std::string::npos) << raised.out;
}

// Corners (docs/DESIGN.md, From sketch to scene): the pieces of a stroke split at a corner
// are glued as a rigid joint with the drawn angle and stand as drawn (composite inverse statics).
TEST(Pipeline, CornerPiecesAreGluedAndStandAsDrawn) {
  const fs::path dir = tempDir("corner");
  // An "L" drawn upside down: up 240 px, then right 180 px (a 90 degree corner).
  json sketch = {{"width", 400},
                 {"height", 400},
                 {"strokes",
                  {{{"name", "L"},
                    {"points",
                     {{100, 390},
                      {102, 330},
                      {104, 270},
                      {106, 210},
                      {108, 150},
                      {170, 148},
                      {230, 146},
                      {290, 144}}}}}}};
  std::ofstream(dir / "l.json") << sketch.dump();
  SceneDef scene = assemble(dir / "l.json", /*gust=*/false);
  ASSERT_EQ(scene.rods.size(), 2u);
  ASSERT_EQ(scene.constraints.size(), 1u);
  EXPECT_EQ(scene.constraints[0].type, ConstraintDef::Type::Glue);
  EXPECT_EQ(scene.rods[1].leftEnd.x.end.mode, EndMode::Free);
  EXPECT_EQ(scene.rods[1].leftEnd.angle.end.mode, EndMode::Free);
  scene.duration = 5.0;
  const SimulationRecord still = simulateScene(scene);
  constexpr double kStillTol = 1e-6;  // x L (docs/DESIGN.md, How claims are checked)
  for (std::size_t r = 0; r < 2; ++r) {
    const auto& a = still.frames.front().rods[r].points;
    const auto& b = still.frames.back().rods[r].points;
    double worst = 0;
    for (std::size_t k = 0; k < a.size(); ++k) worst = std::max(worst, (a[k] - b[k]).norm());
    EXPECT_LE(worst, kStillTol * 0.18) << "rod " << r;  // the shorter piece is ~0.18 m
  }
  // With the gust it swings, and the joint holds: position and drawn corner angle.
  SceneDef windy = assemble(dir / "l.json", /*gust=*/true);
  windy.duration = 1.5;
  const SimulationRecord swing = simulateScene(windy);
  const Vec2 tip0 = swing.frames.front().rods[1].points.back();
  const Vec2 tip1 = swing.frames[30].rods[1].points.back();
  EXPECT_GT((tip1 - tip0).norm(), 1e-3);  // m: it moved
  // The constraint solver projects onto C = 0 every step (constraints.h: ~1e-12 L).
  ASSERT_TRUE(swing.contactStats.has_value());
  EXPECT_LE(swing.contactStats->maxConstraintError, 1e-9);
}

// After inverse statics with a stable material, 5 s of simulation from rest move no
// point by more than 1e-6 L, for every sample (forces off; rods with driven ends and rods
// whose rest is not inverse statics are skipped: they move by design).
TEST(Pipeline, EverySampleStandsAsDrawn) {
  constexpr double kStillTol = 1e-6;  // x L (docs/DESIGN.md, How claims are checked)
  for (const char* name : kSketchSamples) {
    SceneDef def = assemble(kSamples / name / "scene.json", /*gust=*/false);
    def.pointForces.clear();
    def.distributedForces.clear();
    std::vector<std::string> notes;
    World world = buildWorld(def, &notes);
    std::vector<AngleBasisCurve> drawn;
    for (const Rod& rod : world.rods()) drawn.push_back(rod.curve());
    world.advanceTo(5.0);
    for (std::size_t i = 0; i < def.rods.size(); ++i) {
      const RodDef& rod = def.rods[i];
      if (rod.rest != RestShape::InverseStatics || rod.leftEnd.angle.end.mode == EndMode::Driven ||
          rod.leftEnd.x.end.mode == EndMode::Driven || rod.leftEnd.y.end.mode == EndMode::Driven)
        continue;
      double worst = 0;
      for (int k = 0; k <= 40; ++k) {
        const double s = drawn[i].length() * k / 40.0;
        worst = std::max(worst, (world.rod(i).position(s) - drawn[i].position(s)).norm());
      }
      EXPECT_LE(worst, kStillTol * drawn[i].length()) << name << " rod " << rod.name;
    }
  }
}

// The scene.json that animate writes is a scene a user can edit and run: read back, it
// gives the same motion as the scene animate simulated (the same doubles).
TEST(Pipeline, WrittenSceneRunsTheSameMotion) {
  for (const char* name : kSketchSamples) {
    SceneDef scene = assemble(kSamples / name / "scene.json");
    scene.duration = 0.3;
    const nlohmann::json written = io::sceneToJson(scene);
    const SimulationRecord a = simulateScene(scene);
    const SimulationRecord b = simulateScene(io::parseScene(JsonView(written, name)));
    ASSERT_EQ(a.frames.size(), b.frames.size()) << name;
    for (std::size_t f = 0; f < a.frames.size(); ++f)
      for (std::size_t r = 0; r < a.frames[f].rods.size(); ++r)
        ASSERT_EQ(a.frames[f].rods[r].q, b.frames[f].rods[r].q) << name << " frame " << f;
  }
}

TEST(Pipeline, AnimateWritesEveryFrameOfEverySample) {
  // 4 s at 30 fps: frames at t = 0, 1/30, ..., 4 -> 121 frames.
  for (const char* name : kSketchSamples) {
    const fs::path out = tempDir(std::string("animate_") + name);
    const auto r = test::runTool("animate " + (kSamples / name / "scene.json").string() + " -o " +
                                 out.string() + " --no-video -q");
    ASSERT_EQ(r.exitCode, 0) << name << ": " << r.err;
    int frames = 0;
    for (const auto& entry : fs::directory_iterator(out))
      if (entry.path().extension() == ".png") ++frames;
    EXPECT_EQ(frames, 121) << name;
    EXPECT_TRUE(fs::exists(out / "frame_0121.png")) << name;
    EXPECT_FALSE(fs::exists(out / "frame_0122.png")) << name;
    EXPECT_NE(r.out.find("simulate"), std::string::npos) << r.out;
  }
}

// The cat's tail starts on its body, which the drawing rule would make a glued joint with
// a free base; the scene's own left_end (clamped, angle driven by a sine) wins (docs/DESIGN.md
// 9, Joints). The recorded base angle is the drawn one plus amplitude sin(2 pi f t)
// (docs/FORMATS.md, motions), and the tail moves on screen.
TEST(Pipeline, ExplicitLeftEndDriveWinsOverTheJoint) {
  // The driven angle is prescribed, not solved: only the evaluation of the sine and the
  // round trip of the trajectory's doubles separate it from the closed form.
  constexpr double kDriveTol = 1e-9;                     // rad
  constexpr double kAmplitude = 0.35, kFrequency = 0.7;  // samples/cat/scene.json
  const SceneDef def = assemble(kSamples / "cat" / "scene.json", /*gust=*/false);
  const auto tail = std::find_if(def.rods.begin(), def.rods.end(),
                                 [](const RodDef& r) { return r.name == "tail"; });
  ASSERT_NE(tail, def.rods.end());
  EXPECT_EQ(tail->leftEnd.angle.end.mode, EndMode::Driven);
  EXPECT_EQ(tail->leftEnd.x.end.mode, EndMode::Clamped);
  const double drawn = tail->curve->angle(0.0);
  EXPECT_NEAR(drawn, 0.946, 5e-4);  // the drawing's angle, to the 3 digits reported

  const fs::path out = tempDir("cat_tail");
  const auto r = test::runTool("animate " + (kSamples / "cat" / "scene.json").string() + " -o " +
                               out.string() + " --no-video --duration 1 -q");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json trajectory = json::parse(std::ifstream(out / "trajectory.json"));
  int checked = 0;
  double widest = 0.0;
  for (const json& frame : trajectory["frames"]) {
    const double t = frame["t"].get<double>();
    for (const json& rod : frame["rods"]) {
      if (rod["name"] != "tail") continue;
      const double theta0 = rod["curve"]["theta0"].get<double>();
      const double expected = drawn + kAmplitude * std::sin(2.0 * M_PI * kFrequency * t);
      EXPECT_NEAR(theta0, expected, kDriveTol) << "t = " << t;
      widest = std::max(widest, std::abs(theta0 - drawn));
      ++checked;
    }
  }
  EXPECT_EQ(checked, 31);               // 1 s at 30 fps
  EXPECT_GT(widest, 0.9 * kAmplitude);  // frame 11 (t = 1/3 s) is near the crest
  auto bytes = [&](const char* name) {
    std::ifstream in(out / name, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_NE(bytes("frame_0001.png"), bytes("frame_0011.png"));
}

TEST(Pipeline, BareSketchGetsAGustAndAVideo) {
  const fs::path out = tempDir("video");
  const auto r = test::runTool("animate " + (kSamples / "flowers" / "flowers.svg").string() +
                               " -o " + out.string() + " --duration 1 -q");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "frame_0031.png"));  // 1 s at 30 fps
  if (std::system("command -v ffmpeg >/dev/null 2>&1") == 0) {
    EXPECT_TRUE(fs::exists(out / "animation.mp4"));
    EXPECT_GT(fs::file_size(out / "animation.mp4"), 1000u);
  }
  // Something moved: the gust bends the stems.
  const json trajectory = json::parse(std::ifstream(out / "trajectory.json"));
  const auto& first = trajectory["frames"].front()["rods"][0]["points"].back();
  const auto& later = trajectory["frames"][20]["rods"][0]["points"].back();
  const double moved = std::hypot(later[0].get<double>() - first[0].get<double>(),
                                  later[1].get<double>() - first[1].get<double>());
  EXPECT_GT(moved, 0.005);  // m: the tip of a ~0.4 m stem moves more than 5 mm
}

}  // namespace
}  // namespace sc
