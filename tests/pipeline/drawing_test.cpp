// Whole drawings (docs/DESIGN.md, 9.2): roles and connectivity inferred from small SVGs, and
// the assembled drawing standing as drawn and holding its joints while it moves.
#include "superclothoid/pipeline/drawing.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include <gtest/gtest.h>

#include "superclothoid/fitting/sketch.h"
#include "superclothoid/geometry/input_error.h"
#include "superclothoid/geometry/obstacle.h"
#include "superclothoid/physics/scene.h"
#include "superclothoid/pipeline/animate.h"
#include "superclothoid/render/frame_renderer.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::physics;
using namespace sc::pipeline;
namespace {

namespace fs = std::filesystem;

fs::path tempDir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("sc_drawing_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string svg(const std::string& body, int w = 400, int h = 400) {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(w) + "\" height=\"" +
         std::to_string(h) + "\" viewBox=\"0 0 " + std::to_string(w) + " " + std::to_string(h) +
         "\"><g fill=\"none\" stroke=\"#000000\" stroke-width=\"2\">" + body + "</g></svg>";
}

// The plan of an SVG, by stroke name.
struct Planned {
  fitting::Sketch sketch;
  DrawingPlan plan;
  std::size_t index(const std::string& name) const {
    for (std::size_t i = 0; i < sketch.strokes.size(); ++i)
      if (sketch.strokes[i].name == name) return i;
    ADD_FAILURE() << "no stroke " << name;
    return 0;
  }
  const ElementPlan& operator[](const std::string& name) const { return plan.strokes[index(name)]; }
  const ClusterPlan& clusterOf(const std::string& name) const {
    return plan.clusters.at(static_cast<std::size_t>((*this)[name].cluster));
  }
};

Planned plan(const std::string& text) {
  Planned p;
  p.sketch = fitting::parseSvg(text, "test.svg");
  p.plan = planDrawing(p.sketch, {});
  return p;
}

// A flower: a stem standing on the page's bottom edge, a round centre on its top with five
// closed petals around it, and a closed leaf touching the stem halfway up.
const std::string kFlower = svg(R"(
  <path id="stem" d="M 200 400 C 195 330 210 260 200 180"/>
  <circle id="centre" cx="200" cy="160" r="20"/>
  <path id="petal1" d="M 200 140 C 185 100 215 100 200 140 Z"/>
  <path id="petal2" d="M 220 160 C 260 145 260 175 220 160 Z"/>
  <path id="petal3" d="M 180 160 C 140 145 140 175 180 160 Z"/>
  <path id="leaf" d="M 201 300 C 230 280 260 285 270 270 C 250 300 225 305 201 300 Z"/>)");

TEST(DrawingRoles, AFlowersPetalsCentreAndLeafRideOnItsStem) {
  const Planned p = plan(kFlower);
  EXPECT_EQ(p["stem"].role, Role::Rod);
  EXPECT_EQ(p["stem"].holder, Holder::PageBottom);
  EXPECT_FALSE(p["stem"].rootIsLast);  // held at its lower, first point
  const std::size_t stem = p.index("stem");
  for (const char* name : {"centre", "petal1", "petal2", "petal3", "leaf"}) {
    EXPECT_EQ(p[name].role, Role::Attached) << name;
    ASSERT_TRUE(p.clusterOf(name).carrier.has_value()) << name;
    EXPECT_EQ(*p.clusterOf(name).carrier, stem) << name;
  }
  // The centre and its petals are one rigid cluster, attached at the stem's top (y = 180 px);
  // the leaf alone, where it touches the stem (y = 300 px). 3 px: the touch tolerance.
  EXPECT_EQ(p["centre"].cluster, p["petal2"].cluster);
  EXPECT_NE(p["centre"].cluster, p["leaf"].cluster);
  EXPECT_NEAR(p.clusterOf("centre").attachPoint.y(), 180.0, 3.0);
  EXPECT_NEAR(p.clusterOf("leaf").attachPoint.y(), 300.0, 3.0);
}

// A tree: a trunk on the page's bottom edge, a branch starting on the trunk (drawn from the
// trunk outwards), a second branch drawn towards the trunk (its last point on it), a twig on
// the first branch and a leaf at the twig's tip.
const std::string kTree = svg(R"(
  <path id="trunk" d="M 200 400 L 202 300 L 200 150"/>
  <path id="branch1" d="M 201 280 C 240 260 280 240 320 200"/>
  <path id="branch2" d="M 90 210 C 130 230 170 240 201 250"/>
  <path id="twig" d="M 280 237 C 285 215 290 200 292 185"/>
  <ellipse id="leaf" cx="292" cy="175" rx="6" ry="10"/>)");

TEST(DrawingRoles, ATreesBranchesStayOnTheTrunkAndTheTwigOnItsBranch) {
  const Planned p = plan(kTree);
  EXPECT_EQ(p["trunk"].holder, Holder::PageBottom);
  EXPECT_EQ(p["branch1"].holder, Holder::Rod);
  EXPECT_EQ(p["branch1"].parent, p.index("trunk"));
  EXPECT_FALSE(p["branch1"].rootIsLast);
  EXPECT_EQ(p["branch2"].holder, Holder::Rod);
  EXPECT_EQ(p["branch2"].parent, p.index("trunk"));
  EXPECT_TRUE(p["branch2"].rootIsLast);  // drawn towards the trunk: held at its last point
  EXPECT_EQ(p["twig"].holder, Holder::Rod);
  EXPECT_EQ(p["twig"].parent, p.index("branch1"));
  EXPECT_EQ(p["leaf"].role, Role::Attached);
  EXPECT_EQ(*p.clusterOf("leaf").carrier, p.index("twig"));  // the twig, not the branch
  // Parents come before their children in the rod order.
  auto at = [&](const char* name) {
    return std::find(p.plan.rodOrder.begin(), p.plan.rodOrder.end(), p.index(name)) -
           p.plan.rodOrder.begin();
  };
  EXPECT_LT(at("trunk"), at("branch1"));
  EXPECT_LT(at("branch1"), at("twig"));
}

// A cat: a body ellipse with a head on it, two legs hanging from the body, a tail rising from
// it. The body is touched by three rod ends: it is static and holds them.
const std::string kCat = svg(R"(
  <ellipse id="body" cx="200" cy="250" rx="80" ry="40"/>
  <circle id="head" cx="275" cy="205" r="30"/>
  <path id="leg1" d="M 160 285 L 158 330 L 160 370"/>
  <path id="leg2" d="M 240 285 L 242 330 L 240 370"/>
  <path id="tail" d="M 121 245 C 80 230 70 180 100 160 C 120 150 130 170 115 180"/>)");

TEST(DrawingRoles, ACatsBodyAndHeadStayPutAndHoldItsLegsAndTail) {
  const Planned p = plan(kCat);
  EXPECT_EQ(p["body"].role, Role::Static);
  EXPECT_EQ(p["head"].role, Role::Static);  // in the body's cluster
  for (const char* name : {"leg1", "leg2", "tail"}) {
    EXPECT_EQ(p[name].role, Role::Rod) << name;
    EXPECT_EQ(p[name].holder, Holder::Shape) << name;
    EXPECT_FALSE(p[name].rootIsLast) << name;  // each drawn from the body outwards
  }
}

TEST(DrawingRoles, AFreeStandingStrokeIsHeldAtItsLowerEnd) {
  // Drawn top-down, touching nothing.
  const Planned p = plan(svg(R"(<path id="grass" d="M 100 100 C 110 150 100 200 105 250"/>)"));
  EXPECT_EQ(p["grass"].holder, Holder::Nothing);
  EXPECT_TRUE(p["grass"].rootIsLast);
  EXPECT_NE(p["grass"].reason.find("lower"), std::string::npos) << p["grass"].reason;
}

TEST(DrawingRoles, ExplicitRolesWin) {
  fitting::Sketch sketch = fitting::parseSvg(kFlower, "test.svg");
  RoleOverrides overrides;
  std::size_t leaf = 0;
  for (std::size_t i = 0; i < sketch.strokes.size(); ++i)
    if (sketch.strokes[i].name == "leaf") leaf = i;
  overrides[leaf] = Role::Static;
  const DrawingPlan plan = planDrawing(sketch, overrides);
  EXPECT_EQ(plan.strokes[leaf].role, Role::Static);
  EXPECT_TRUE(plan.strokes[leaf].explicitRole);
}

TEST(DrawingRoles, NearestOnPolylineIsExact) {
  // The nearest point of an L-shaped polyline to (5, 3): on the first leg at x = 5 (distance
  // 3), arc length 5; to (12, 4): the second leg's point (10, 4), arc length 10 + 4.
  const std::vector<Vec2> l = {{0, 0}, {10, 0}, {10, 10}};
  PolylinePoint a = nearestOnPolyline(l, {5, 3});
  EXPECT_DOUBLE_EQ(a.distance, 3.0);
  EXPECT_DOUBLE_EQ(a.s, 5.0);
  PolylinePoint b = nearestOnPolyline(l, {12, 4});
  EXPECT_DOUBLE_EQ(b.distance, 2.0);
  EXPECT_DOUBLE_EQ(b.s, 14.0);
}

// ---- the assembled drawing ------------------------------------------------------------------

SceneDef assembleSvg(const std::string& name, const std::string& text, bool gust,
                     std::vector<std::string>* notes = nullptr) {
  const fs::path dir = tempDir(name);
  std::ofstream(dir / (name + ".svg")) << text;
  AnimateOptions options;
  options.input = dir / (name + ".svg");
  options.gust = gust;
  std::vector<std::string> n;
  std::vector<StageReport> stages;
  return assembleScene(options, notes ? *notes : n, stages);
}

// The curve of rod r in a recorded frame (its generalized coordinates on the built shape).
AngleBasisCurve curveAt(const SceneDef& scene, const SimulationRecord& run, std::size_t frame,
                        std::size_t r) {
  AngleBasisCurve c = *scene.rods[r].curve;
  const std::vector<double>& q = run.frames[frame].rods[r].q;
  c.setGeneralizedCoordinates(Eigen::Map<const Eigen::VectorXd>(q.data(), q.size()));
  return c;
}

double largestMotion(const SceneDef& scene, const SimulationRecord& run, std::size_t r) {
  double worst = 0.0;
  const std::vector<Vec2>& first = run.frames.front().rods[r].points;
  for (const FrameRecord& f : run.frames)
    for (std::size_t k = 0; k < first.size(); ++k)
      worst = std::max(worst, (f.rods[r].points[k] - first[k]).norm());
  return worst / scene.rods[r].curve->length();
}

TEST(DrawingAssembly, TheTreeStandsStillWithoutAGust) {
  SceneDef scene = assembleSvg("tree_still", kTree, /*gust=*/false);
  scene.duration = 3.0;
  ASSERT_GE(scene.rods.size(), 4u);
  const SimulationRecord run = simulateScene(scene);
  // The issue's bound: every point moves <= 1e-6 of its rod's length in 3 s.
  for (std::size_t r = 0; r < scene.rods.size(); ++r)
    EXPECT_LE(largestMotion(scene, run, r), 1e-6) << scene.rods[r].name;
}

TEST(DrawingAssembly, TheFlowerStandsStillWithItsHeadAndLeaf) {
  SceneDef scene = assembleSvg("flower_still", kFlower, /*gust=*/false);
  scene.duration = 3.0;
  // The head and leaf weigh on the stem: point forces with the moment of their weight.
  ASSERT_EQ(scene.pointForces.size(), 2u);
  const SimulationRecord run = simulateScene(scene);
  for (std::size_t r = 0; r < scene.rods.size(); ++r)
    EXPECT_LE(largestMotion(scene, run, r), 1e-6) << scene.rods[r].name;
}

TEST(DrawingAssembly, JointsAtInteriorAbscissaeHoldThroughAGust) {
  SceneDef scene = assembleSvg("tree_gust", kTree, /*gust=*/true);
  scene.duration = 2.0;
  const SimulationRecord run = simulateScene(scene);
  int joints = 0;
  for (const ConstraintDef& c : scene.constraints) {
    if (c.type != ConstraintDef::Type::Glue) continue;
    ++joints;
    const double L = scene.rods[c.other].curve->length();
    double worstGap = 0.0, worstAngle = 0.0, moved = 0.0;
    const double drawnOffset =
        scene.rods[c.other].curve->angle(0.0) - scene.rods[c.rod].curve->angle(c.s.s);
    for (std::size_t f = 0; f < run.frames.size(); ++f) {
      const AngleBasisCurve parent = curveAt(scene, run, f, c.rod);
      const AngleBasisCurve child = curveAt(scene, run, f, c.other);
      worstGap = std::max(worstGap, (parent.position(c.s.s) - child.position(0.0)).norm());
      worstAngle =
          std::max(worstAngle, std::abs(child.angle(0.0) - parent.angle(c.s.s) - drawnOffset));
      moved = std::max(moved, (child.position(0.0) - scene.rods[c.other].curve->origin()).norm());
    }
    // The issue's bound, 1e-6 L, for the position and (times L) the drawn angle.
    EXPECT_LE(worstGap, 1e-6 * L) << scene.rods[c.other].name;
    EXPECT_LE(worstAngle * L, 1e-6 * L) << scene.rods[c.other].name;
    // ... while the joint itself moves with the gust (a test that could not fail otherwise).
    EXPECT_GT(moved, 1e-3 * L) << scene.rods[c.other].name;
  }
  EXPECT_GE(joints, 3);  // branch1, branch2 and the twig (and corner pieces)
}

TEST(DrawingAssembly, UnknownPartIdsAndBadRolesAreRefusedByName) {
  const fs::path dir = tempDir("parts");
  std::ofstream(dir / "flower.svg") << kFlower;
  auto attempt = [&](const std::string& parts) {
    std::ofstream(dir / "scene.json") << R"({"sketch": "flower.svg", "parts": )" << parts << "}";
    AnimateOptions options;
    options.input = dir / "scene.json";
    std::vector<std::string> notes;
    std::vector<StageReport> stages;
    try {
      assembleScene(options, notes, stages);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string unknown = attempt(R"({"stalk": {"role": "static"}})");
  EXPECT_NE(unknown.find("no element with id \"stalk\""), std::string::npos) << unknown;
  const std::string bad = attempt(R"({"leaf": {"role": "flaot"}})");
  EXPECT_NE(bad.find("$.parts.leaf.role"), std::string::npos) << bad;
  EXPECT_NE(bad.find("expected rod, attached, static, loop or hidden"), std::string::npos) << bad;
  // A misspelt key on a shape (never read as a rod) is refused too, with the nearest key.
  const std::string typo = attempt(R"({"leaf": {"densty": 0.5}})");
  EXPECT_NE(typo.find("unknown key \"densty\"; did you mean \"density\"?"), std::string::npos)
      << typo;
  EXPECT_TRUE(attempt(R"({"leaf": {"role": "static"}})").empty());
}

// The same drawing saved with a mm page and with a px page (Inkscape's two usual units): the
// same world, the same rods, the same motion. 1e-9 relative: the two files differ only by
// the rounding of the unit conversion (96 / 25.4), which the fit and the simulation carry.
TEST(DrawingAssembly, MillimetreAndPixelPagesGiveTheSameAnimation) {
  const double k = 96.0 / 25.4;  // px per mm
  auto page = [&](bool mm) {
    auto num = [&](double v) {  // every digit of a double: the files differ by rounding only
      char text[32];
      std::snprintf(text, sizeof text, "%.17g", mm ? v : v * k);
      return std::string(text);
    };
    const std::string size = mm ? "width=\"100mm\" height=\"140mm\" viewBox=\"0 0 100 140\""
                                : "width=\"" + num(100) + "\" height=\"" + num(140) +
                                      "\" viewBox=\"0 0 " + num(100) + " " + num(140) + "\"";
    return "<svg xmlns=\"http://www.w3.org/2000/svg\" " + size +
           "><path id=\"stem\" style=\"fill:none;stroke:#2e7d32;stroke-width:" + num(1.5) +
           "\" d=\"M " + num(50) + " " + num(140) + " C " + num(48) + " " + num(100) + " " +
           num(56) + " " + num(70) + " " + num(50) + " " + num(40) + "\"/><circle id=\"head\" " +
           "style=\"fill:#f9a825\" cx=\"" + num(50) + "\" cy=\"" + num(33) + "\" r=\"" + num(7) +
           "\"/></svg>";
  };
  SceneDef mm = assembleSvg("unit_mm", page(true), /*gust=*/true);
  SceneDef px = assembleSvg("unit_px", page(false), /*gust=*/true);
  mm.duration = px.duration = 1.0;
  ASSERT_EQ(mm.rods.size(), px.rods.size());
  EXPECT_NEAR(mm.pixelsPerMeter, px.pixelsPerMeter, 1e-9 * px.pixelsPerMeter);
  const SimulationRecord a = simulateScene(mm), b = simulateScene(px);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  double worst = 0.0;
  const double L = mm.rods[0].curve->length();
  for (std::size_t f = 0; f < a.frames.size(); ++f)
    for (std::size_t r = 0; r < a.frames[f].rods.size(); ++r)
      for (std::size_t i = 0; i < a.frames[f].rods[r].points.size(); ++i)
        worst =
            std::max(worst, (a.frames[f].rods[r].points[i] - b.frames[f].rods[r].points[i]).norm());
  EXPECT_LE(worst, 1e-9 * L);
  // ... and it moves (the gust), so the comparison is not of two still pictures.
  EXPECT_GT((a.frames.back().rods[0].points.back() - a.frames.front().rods[0].points.back()).norm(),
            1e-3 * L);
}

// Hidden layers are neither drawn nor simulated; text is drawn, static.
TEST(DrawingAssembly, HiddenLayersAreLeftOutAndTextIsStatic) {
  const std::string text = R"(<svg xmlns="http://www.w3.org/2000/svg"
      xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" width="400" height="400">
    <g inkscape:groupmode="layer" inkscape:label="Guides" style="display:none">
      <path id="guide" style="fill:none;stroke:#ff0000" d="M 10 10 L 390 390"/></g>
    <g inkscape:groupmode="layer" inkscape:label="Drawing">
      <path id="stalk" style="fill:none;stroke:#000000;stroke-width:3" d="M 200 400 L 200 250"/>
      <text id="title" x="20" y="40" style="font-size:24px;fill:#333333">Hello</text></g></svg>)";
  std::vector<std::string> notes;
  const SceneDef scene = assembleSvg("hidden", text, /*gust=*/false, &notes);
  ASSERT_EQ(scene.rods.size(), 1u);
  EXPECT_EQ(scene.rods[0].name, "stalk");
  ASSERT_EQ(scene.render.shapes.size(), 1u);
  ASSERT_TRUE(scene.render.shapes[0].text.has_value());
  EXPECT_EQ(scene.render.shapes[0].text->text, "Hello");
  EXPECT_FALSE(scene.render.shapes[0].attachment.has_value());
  bool said = false;
  for (const std::string& n : notes) said = said || n.find("guide") != std::string::npos;
  EXPECT_TRUE(said) << "the notes say the hidden guide was left out";
}

// Attached shapes stay on their rods: in every frame of a gust, the renderer draws each
// attached shape's first point where the rigid motion of the rod's exact frame at the
// attachment's abscissa puts it (computed here from the recorded coordinates), to 1e-9 m.
TEST(DrawingAssembly, AttachedShapesStayOnTheirRods) {
  SceneDef scene = assembleSvg("attached", kFlower, /*gust=*/true);
  scene.duration = 1.5;
  const SimulationRecord run = simulateScene(scene);
  const render::Trajectory tr = trajectoryOf(scene, run, {});
  ASSERT_FALSE(tr.scene.shapes.empty());
  const render::RenderOptions options;
  const render::CanvasMapping mapping = render::canvasMapping(tr, options);
  double worst = 0.0, moved = 0.0;
  for (std::size_t f = 0; f < run.frames.size(); ++f) {
    const render::FrameDrawing d =
        render::buildFrameDrawing(tr, tr.frames[f], mapping, options, nullptr);
    ASSERT_EQ(d.paths.size(), tr.scene.shapes.size());
    for (std::size_t k = 0; k < tr.scene.shapes.size(); ++k) {
      const Shape& shape = tr.scene.shapes[k];
      ASSERT_TRUE(shape.attachment.has_value()) << shape.id;
      const std::size_t r = *scene.rodIndex(shape.attachment->rod);
      const AngleBasisCurve c = curveAt(scene, run, f, r);
      const double turn = c.angle(shape.attachment->s) - shape.attachment->angle;
      const Vec2 arm = shape.paths[0].points[0] - shape.attachment->anchor;
      const Vec2 expected = c.position(shape.attachment->s) +
                            Vec2(std::cos(turn) * arm.x() - std::sin(turn) * arm.y(),
                                 std::sin(turn) * arm.x() + std::cos(turn) * arm.y());
      const Vec2 drawn = d.paths[k].subpaths.at(0).points.at(0);
      worst = std::max(worst, (drawn - mapping.toPixels(expected)).norm() / mapping.scale);
      moved = std::max(moved, (expected - shape.paths[0].points[0]).norm());
    }
  }
  EXPECT_LE(worst, 1e-9);  // the issue's anchor error, m
  EXPECT_GT(moved, 1e-3);  // the head does move with the stem (m)
}

// A drawn face with strands (issue 16): with a "contact" object the static filled head is a
// polygon obstacle (named in the notes, not drawn again), the eye inside it is not, and a
// gust pressing the strands onto the face never pushes a strand point beyond its root run
// deeper than 1e-3 L into the drawn head (the exact circle of the SVG, an independent truth:
// the obstacle is its flattened outline). With "shapes": false the same gust pushes them in.
const std::string kFace = R"(<svg xmlns="http://www.w3.org/2000/svg" width="800" height="800"
  viewBox="0 0 800 800">
  <circle id="head" cx="400" cy="400" r="160" style="fill:#f1c27d;stroke:none"/>
  <circle id="eye" cx="360" cy="380" r="12" style="fill:#3e2723;stroke:none"/>
  <g style="fill:none;stroke:#4e342e;stroke-width:4">
    <path id="strand1" d="M 470 268 C 590 300 600 500 580 660"/>
    <path id="strand2" d="M 500 300 C 600 340 610 520 600 690"/>
    <path id="strand3" d="M 430 250 C 580 240 620 420 590 620"/>
  </g>
</svg>)";

struct FaceRun {
  SceneDef scene;
  SimulationRecord run;
  std::vector<std::string> notes;
  double deepest = 0.0;  // m: the largest depth of a strand's surface in the drawn head
  double L = 0.0;        // m: the shortest strand
};

FaceRun runFace(const std::string& name, const std::string& contact) {
  const fs::path dir = tempDir(name);
  std::ofstream(dir / "face.svg") << kFace;
  std::ofstream(dir / "scene.json") << R"({"sketch": "face.svg", "duration": 1.5,
    "defaults": {"elements": 6,
                 "material": {"EI": 5e-5, "rhoS": 0.005, "damping": 0.02, "air": 0.01}},
    "gust": {"strength": 3.0, "direction": [-1, 0], "from": 0.1, "to": 1.1},
    "contact": )" << contact << "}";
  AnimateOptions options;
  options.input = dir / "scene.json";
  FaceRun out;
  std::vector<StageReport> stages;
  out.scene = assembleScene(options, out.notes, stages);
  out.run = simulateScene(out.scene);
  // The drawn head in world metres: 800 px page, 0.5 m tall (1600 px/m), y up.
  const double ppm = 1600.0;
  const Obstacle drawnHead = Obstacle::circle(Vec2(400 / ppm, 400 / ppm), 160 / ppm, 0.0);
  const double radius = out.scene.contact.radius;
  out.L = 1e300;
  for (std::size_t r = 0; r < out.scene.rods.size(); ++r) {
    const AngleBasisCurve& drawn = *out.scene.rods[r].curve;
    const double L = drawn.length();
    out.L = std::min(out.L, L);
    // The root run, as the contact rule has it (docs/DESIGN.md, 6): the strand as drawn from
    // its root while inside the head or within the margin of it, and two candidate spacings
    // more (the rule's "one more" candidate, and the candidate the run ends at; candidates are
    // at most L / (4 N) apart).
    const double margin = out.scene.contact.margin;
    double exit = 0.0;
    while (exit < L && obstacleGap(drawnHead, drawn.position(exit), nullptr) - radius < margin)
      exit += 1e-4 * L;
    exit += 2.0 * L / (4.0 * static_cast<double>(drawn.elementCount()));
    for (std::size_t f = 0; f < out.run.frames.size(); ++f) {
      const AngleBasisCurve c = curveAt(out.scene, out.run, f, r);
      for (int j = 0; j <= 400; ++j) {
        const double s = exit + (L - exit) * j / 400.0;
        const double depth = radius - obstacleGap(drawnHead, c.position(s), nullptr);
        out.deepest = std::max(out.deepest, depth);
      }
    }
  }
  return out;
}

TEST(DrawingAssembly, ADrawnFaceIsAnObstacleForItsHair) {
  const FaceRun on = runFace("face_contact", R"({"radius": 0.001, "friction": 0.2})");
  ASSERT_EQ(on.scene.rods.size(), 3u);
  ASSERT_EQ(on.scene.obstacles.size(), 1u);  // the head; the eye inside it is not one
  const Obstacle& head = on.scene.obstacles[0];
  EXPECT_EQ(head.kind, Obstacle::Kind::Polygon);
  EXPECT_FALSE(head.visible);  // the drawing paints it
  EXPECT_DOUBLE_EQ(head.friction, 0.2);
  int drawnHeads = 0;
  for (const Shape& shape : on.scene.render.shapes) drawnHeads += shape.id == "head";
  EXPECT_EQ(drawnHeads, 1);
  bool saidHead = false, saidEye = false;
  for (const std::string& n : on.notes) {
    saidHead = saidHead || (n.find("'head'") != std::string::npos &&
                            n.find("an obstacle for the rods") != std::string::npos);
    saidEye = saidEye || (n.find("'eye'") != std::string::npos &&
                          n.find("not an obstacle (inside") != std::string::npos);
  }
  EXPECT_TRUE(saidHead);
  EXPECT_TRUE(saidEye);
  EXPECT_LE(on.deepest, 1e-3 * on.L);              // measured 1.7e-4 L
  EXPECT_GT(on.run.contactStats->maxContacts, 3);  // the gust does press them on the face

  const FaceRun off = runFace("face_no_shapes", R"({"radius": 0.001, "shapes": false})");
  EXPECT_TRUE(off.scene.obstacles.empty());
  EXPECT_GT(off.deepest, 1e-2 * off.L);  // without it the gust pushes them in (0.38 L)
  std::printf("face: deepest %.2e L with the head an obstacle, %.2e L without\n", on.deepest / on.L,
              off.deepest / off.L);
}

// --strict on a bare SVG names the element and its line, not a JSON path the user never
// wrote; without it, the note says in words what was done.
TEST(DrawingAssembly, StrictNamesTheSvgElement) {
  // A hair-thin (0.5 px) tall stalk: the default material scaled to that width (EI ~ w^4)
  // cannot hold it upright.
  const std::string text = svg(
      R"(<path id="stalk" style="fill:none;stroke:#000000;stroke-width:0.5" d="M 200 400 C 210 300 190 200 230 60"/>)");
  const fs::path dir = tempDir("strict_svg");
  std::ofstream(dir / "stalk.svg") << text;
  AnimateOptions options;
  options.input = dir / "stalk.svg";
  options.strict = true;
  std::vector<std::string> notes;
  std::vector<StageReport> stages;
  try {
    assembleScene(options, notes, stages);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("stalk.svg: path 'stalk' (line 1): would fall over as drawn"),
              std::string::npos)
        << what;
    EXPECT_EQ(what.find("$."), std::string::npos) << what;
  }
  options.strict = false;
  notes.clear();
  assembleScene(options, notes, stages);
  bool said = false;
  for (const std::string& n : notes)
    said = said ||
           (n.find("path 'stalk' (line 1) would fall over as drawn: made ") == 0 &&
            n.find("x stiffer so that it stands (--strict refuses instead)") != std::string::npos);
  EXPECT_TRUE(said);
}

// Every bundled drawing stands as drawn without a gust: each point moves <= 1e-6 of its rod's
// length in 3 s (the issue's bound), with the default materials, roles and joints.
class BundledDrawing : public ::testing::TestWithParam<std::string> {};

TEST_P(BundledDrawing, StandsStillWithoutAGust) {
  AnimateOptions options;
  options.input = fs::path(SUPERCLOTHOID_SOURCE_DIR) / "samples" / "drawings" / GetParam();
  options.gust = false;
  std::vector<std::string> notes;
  std::vector<StageReport> stages;
  SceneDef scene = assembleScene(options, notes, stages);
  scene.duration = 3.0;
  ASSERT_FALSE(scene.rods.empty());
  const SimulationRecord run = simulateScene(scene);
  for (std::size_t r = 0; r < scene.rods.size(); ++r)
    EXPECT_LE(largestMotion(scene, run, r), 1e-6) << scene.rods[r].name;
}

INSTANTIATE_TEST_SUITE_P(Samples, BundledDrawing,
                         ::testing::Values("flower.svg", "tree.svg", "cat.svg", "face.svg"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param.substr(0, info.param.find('.'));
                         });

}  // namespace
}  // namespace sc
