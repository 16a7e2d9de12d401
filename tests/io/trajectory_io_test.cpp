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

constexpr const char* kDrawing = R"({
  "scene": {"pixels_per_meter": 1000, "width": 200, "height": 100, "page_color": "#fafaf0",
            "rods": [{"name": "stem", "order": 3,
                      "paint": {"fill": "#00ff00", "fill_opacity": 0.25, "fill_rule": "evenodd",
                                "stroke": "#112233", "stroke_opacity": 0.5, "stroke_width": 3.5,
                                "cap": "round", "join": "bevel", "miter_limit": 7,
                                "opacity": 0.75}}],
            "shapes": [{"id": "leaf", "order": 1, "paint": {"fill": "#ff0000", "stroke": null},
                        "paths": [{"points": [[0, 0], [0.01, 0], [0.01, 0.01]], "closed": true}],
                        "attachment": {"rod": "stem", "s": 0.05, "anchor": [0, 0.05],
                                       "angle": 1.5}},
                       {"id": "label", "order": 2,
                        "text": {"text": "Hi", "position": [0.1, 0.02], "angle": 0.25,
                                 "font_size": 12, "font_family": "serif", "bold": true,
                                 "italic": true, "anchor": "middle"}}]},
  "frames": [{"t": 0, "rods": [{"name": "stem", "points": [[0, 0], [0, 0.1]]}]}]
})";

TEST(Trajectory, ShapesPaintsAndOrdersRoundTrip) {
  const auto doc = JsonView::parseString(kDrawing, "drawing.json");
  const Trajectory tr = io::parseTrajectory(doc.root(), ".");
  ASSERT_EQ(tr.scene.shapes.size(), 2u);
  EXPECT_EQ(tr.scene.pageColor, "#fafaf0");
  const RodStyle& stem = tr.scene.rods[0];
  ASSERT_TRUE(stem.paint && stem.order);
  EXPECT_EQ(*stem.order, 3);
  EXPECT_EQ(stem.paint->fill, "#00ff00");
  EXPECT_EQ(stem.paint->fillOpacity, 0.25);
  EXPECT_TRUE(stem.paint->evenOdd);
  EXPECT_EQ(stem.paint->stroke, "#112233");
  EXPECT_EQ(stem.paint->strokeOpacity, 0.5);
  EXPECT_EQ(stem.paint->strokeWidth, 3.5);
  EXPECT_EQ(stem.paint->cap, LineCap::Round);
  EXPECT_EQ(stem.paint->join, LineJoin::Bevel);
  EXPECT_EQ(stem.paint->miterLimit, 7.0);
  EXPECT_EQ(stem.paint->opacity, 0.75);
  const Shape& leaf = tr.scene.shapes[0];
  EXPECT_EQ(leaf.paint.fill, "#ff0000");
  EXPECT_FALSE(leaf.paint.stroke);
  ASSERT_EQ(leaf.paths.size(), 1u);
  EXPECT_TRUE(leaf.paths[0].closed);
  ASSERT_TRUE(leaf.attachment);
  EXPECT_EQ(leaf.attachment->rod, "stem");
  EXPECT_EQ(leaf.attachment->s, 0.05);
  EXPECT_EQ(leaf.attachment->angle, 1.5);
  const Shape& label = tr.scene.shapes[1];
  ASSERT_TRUE(label.text);
  EXPECT_EQ(label.text->anchor, "middle");
  EXPECT_TRUE(label.text->bold && label.text->italic);

  // Written and read again: the same values.
  const nlohmann::json written = io::trajectoryToJson(tr, SimulationRecord{});
  const Trajectory again = io::parseTrajectory(JsonView(written, "again.json"), ".");
  ASSERT_EQ(again.scene.shapes.size(), 2u);
  EXPECT_EQ(again.scene.pageColor, tr.scene.pageColor);
  const Paint& p = *again.scene.rods[0].paint;
  EXPECT_EQ(p.fill, stem.paint->fill);
  EXPECT_EQ(p.fillOpacity, stem.paint->fillOpacity);
  EXPECT_EQ(p.evenOdd, stem.paint->evenOdd);
  EXPECT_EQ(p.stroke, stem.paint->stroke);
  EXPECT_EQ(p.strokeOpacity, stem.paint->strokeOpacity);
  EXPECT_EQ(p.strokeWidth, stem.paint->strokeWidth);
  EXPECT_EQ(p.cap, stem.paint->cap);
  EXPECT_EQ(p.join, stem.paint->join);
  EXPECT_EQ(p.miterLimit, stem.paint->miterLimit);
  EXPECT_EQ(p.opacity, stem.paint->opacity);
  EXPECT_EQ(again.scene.rods[0].order, stem.order);
  for (std::size_t i = 0; i < 2; ++i) {
    const Shape& a = tr.scene.shapes[i];
    const Shape& b = again.scene.shapes[i];
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.order, b.order);
    EXPECT_EQ(a.paint.fill, b.paint.fill);
    EXPECT_EQ(a.paint.stroke, b.paint.stroke);
    ASSERT_EQ(a.paths.size(), b.paths.size());
    for (std::size_t k = 0; k < a.paths.size(); ++k) {
      EXPECT_EQ(a.paths[k].points, b.paths[k].points);
      EXPECT_EQ(a.paths[k].closed, b.paths[k].closed);
    }
    ASSERT_EQ(a.text.has_value(), b.text.has_value());
    if (a.text) {
      EXPECT_EQ(a.text->text, b.text->text);
      EXPECT_EQ(a.text->position, b.text->position);
      EXPECT_EQ(a.text->angle, b.text->angle);
      EXPECT_EQ(a.text->fontSize, b.text->fontSize);
      EXPECT_EQ(a.text->fontFamily, b.text->fontFamily);
      EXPECT_EQ(a.text->anchor, b.text->anchor);
    }
    ASSERT_EQ(a.attachment.has_value(), b.attachment.has_value());
    if (a.attachment) {
      EXPECT_EQ(a.attachment->rod, b.attachment->rod);
      EXPECT_EQ(a.attachment->s, b.attachment->s);
      EXPECT_EQ(a.attachment->anchor, b.attachment->anchor);
      EXPECT_EQ(a.attachment->angle, b.attachment->angle);
    }
  }
}

TEST(Trajectory, ShapeErrorsNameThePath) {
  std::string text = kDrawing;
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    return errorOf(t);
  };
  EXPECT_NE(replaced("\"rod\": \"stem\", \"s\"", "\"rod\": \"root\", \"s\"")
                .find("$.scene.shapes[0].attachment.rod: no rod named \"root\""),
            std::string::npos);
  EXPECT_NE(replaced("\"evenodd\"", "\"odd\"").find("$.scene.rods[0].paint.fill_rule"),
            std::string::npos);
  EXPECT_NE(replaced("\"fill_opacity\": 0.25", "\"fill_opacity\": 2")
                .find("$.scene.rods[0].paint.fill_opacity"),
            std::string::npos);
  EXPECT_NE(replaced("\"join\": \"bevel\"", "\"joins\": \"bevel\"").find("joins"),
            std::string::npos);
  EXPECT_NE(replaced("\"anchor\": \"middle\"", "\"anchor\": \"left\"")
                .find("$.scene.shapes[1].text.anchor"),
            std::string::npos);
  EXPECT_NE(replaced("\"page_color\": \"#fafaf0\"", "\"page_color\": \"white\"")
                .find("$.scene.page_color"),
            std::string::npos);
}

}  // namespace
}  // namespace sc
