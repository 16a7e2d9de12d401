// Trajectory files: both forms of a rod (exact curve, samples only), errors with file and
// JSON path, interpolation between frames, and writing what was read back unchanged.
#include "superclothoid/io/trajectory_io.h"

#include <gtest/gtest.h>

#include "superclothoid/geometry/input_error.h"
#include "superclothoid/render/trajectory.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::physics;
using namespace sc::render;
using namespace sc::io;
namespace {

constexpr const char* kTrajectory = R"({
  "scene": {"pixels_per_meter": 1000, "width": 400, "height": 300, "gravity": [0, -9.81],
            "ground": {"y": 0.0, "friction": 0.3},
            "obstacles": [{"type": "segment", "a": [0.1, 0.05], "b": [0.2, 0.05]},
                          {"type": "circle", "center": [0.3, 0.1], "radius": 0.02},
                          {"type": "halfplane", "point": [0.38, 0], "normal": [-2, 0]}],
            "fps": 10, "duration": 0.2,
            "rods": [{"name": "stem", "model": "super-clothoid", "elements": 2, "length": 0.2,
                      "color": "#336699", "width": 5, "tip_width": 1}]},
  "frames": [
    {"t": 0.0, "rods": [{"name": "stem", "points": [[0.2, 0.0], [0.2, 0.1], [0.2, 0.2]],
                         "q": [0, 0, 0, 1.5708, 0.2, 0.0],
                         "energy": {"kinetic": 0, "elastic": 0, "gravity": 0.001},
                         "curve": {"model": "clothoid", "r0": [0.2, 0.0], "theta0": 1.5707963267948966,
                                   "lengths": [0.1, 0.1], "kappa": [0, 0, 0]}}]},
    {"t": 0.2, "rods": [{"name": "stem", "points": [[0.2, 0.0], [0.21, 0.1], [0.24, 0.19]],
                         "curve": {"model": "clothoid", "r0": [0.2, 0.0], "theta0": 1.5707963267948966,
                                   "lengths": [0.1, 0.1], "kappa": [-2, -2, -2]},
                         "contacts": [[0.2, 0.0]]}]}
  ],
  "stats": {"steps": 20, "retries": 0, "cpu_s": 0.01}
})";

TEST(Trajectory, ParsesSceneFramesAndCurves) {
  const auto doc = JsonView::parseString(kTrajectory, "swing.json");
  const Trajectory tr = io::parseTrajectory(doc.root(), ".");
  EXPECT_EQ(tr.scene.width, 400);
  EXPECT_EQ(tr.scene.height, 300);
  ASSERT_TRUE(tr.scene.groundY);
  EXPECT_EQ(*tr.scene.groundY, 0.0);
  ASSERT_EQ(tr.scene.obstacles.size(), 3u);
  EXPECT_EQ(tr.scene.obstacles[2].kind, Obstacle::Kind::HalfPlane);
  EXPECT_DOUBLE_EQ(tr.scene.obstacles[2].normal.x(), -1.0);  // normalised
  ASSERT_EQ(tr.scene.rods.size(), 1u);
  EXPECT_EQ(*tr.scene.rods[0].tipWidth, 1.0);
  ASSERT_EQ(tr.frames.size(), 2u);
  ASSERT_TRUE(tr.frames[0].rods[0].curve);
  EXPECT_EQ(tr.frames[1].rods[0].contacts.size(), 1u);
  EXPECT_DOUBLE_EQ(tr.duration(), 0.2);
}

TEST(Trajectory, WritesWhatItReadsBitForBit) {
  // Every number is written in the shortest form that reads back to the same double, so a
  // file read, written and read again gives the same trajectory.
  const auto doc = JsonView::parseString(kTrajectory, "swing.json");
  const Trajectory tr = io::parseTrajectory(doc.root(), ".");
  SimulationRecord run;
  run.stats.steps = 20;
  run.notes = {"a note"};
  const nlohmann::json written = io::trajectoryToJson(tr, run);
  const Trajectory again = io::parseTrajectory(JsonView(written, "again.json"), ".");
  ASSERT_EQ(again.frames.size(), tr.frames.size());
  for (std::size_t f = 0; f < tr.frames.size(); ++f) {
    const RodState& a = tr.frames[f].rods[0];
    const RodState& b = again.frames[f].rods[0];
    EXPECT_EQ(a.points, b.points);
    EXPECT_EQ(a.q, b.q);
    EXPECT_EQ(a.contacts, b.contacts);
    ASSERT_EQ(a.curve.has_value(), b.curve.has_value());
    if (a.curve) {
      EXPECT_EQ(a.curve->coordinates(), b.curve->coordinates());
    }
  }
  EXPECT_EQ(again.scene.obstacles.size(), 3u);
  EXPECT_EQ(again.scene.rods[0].color, tr.scene.rods[0].color);
  EXPECT_EQ(again.scene.rods[0].tipWidth, tr.scene.rods[0].tipWidth);
  EXPECT_EQ(written["stats"]["steps"], 20);
  EXPECT_EQ(written["stats"]["notes"][0], "a note");
}

TEST(Trajectory, InterpolatesPointsAndCurves) {
  const auto doc = JsonView::parseString(kTrajectory, "swing.json");
  const Trajectory tr = io::parseTrajectory(doc.root(), ".");
  const TrajectoryFrame mid = tr.at(0.1);
  const RodState& rod = mid.rods[0];
  EXPECT_DOUBLE_EQ(rod.points[2].x(), 0.22);
  EXPECT_DOUBLE_EQ(rod.points[2].y(), 0.195);
  ASSERT_TRUE(rod.curve);
  EXPECT_DOUBLE_EQ(rod.curve->coordinates()[1], -1.0);
  // Clamped outside the recorded range.
  EXPECT_DOUBLE_EQ(tr.at(5.0).rods[0].points[2].x(), 0.24);
}

std::string errorOf(const std::string& text) {
  try {
    const auto doc = JsonView::parseString(text, "bad.json");
    io::parseTrajectory(doc.root(), ".");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Trajectory, ErrorsNameTheFileAndPath) {
  EXPECT_EQ(errorOf(R"({"scene": {}, "frames": [{"t": 0, "rods": [{"name": "a"}]}]})"),
            "bad.json: $.frames[0].rods[0]: missing required field \"points\"");
  EXPECT_NE(
      errorOf(R"({"scene": {}, "frames": [{"t": 0, "rods": [{"points": [[0, 0], [1, "x"]]}]}]})")
          .find("$.frames[0].rods[0].points[1][1]"),
      std::string::npos);
  EXPECT_NE(
      errorOf(R"({"scene": {"obstacles": [{"type": "blob"}]}, "frames": [{"t": 0, "rods": []}]})")
          .find("$.scene.obstacles[0].type: unknown obstacle type"),
      std::string::npos);
  EXPECT_NE(
      errorOf(
          R"({"scene": {"render": {"background": "no-such.png"}}, "frames": [{"t": 0, "rods": []}]})")
          .find("does not exist"),
      std::string::npos);
  EXPECT_NE(errorOf(R"({"scene": {}, "frames": []})").find("$.frames: expected at least one frame"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"scene": {}, "frames": [{"t": 1, "rods": []}, {"t": 0.5, "rods": []}]})")
                .find("$.frames[1].t"),
            std::string::npos);
  EXPECT_NE(errorOf("{\"scene\": {}, \n \"frames\": [}").find("bad.json: line 2"),
            std::string::npos);
}

}  // namespace
}  // namespace sc
