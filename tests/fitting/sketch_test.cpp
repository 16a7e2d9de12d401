// Sketch readers: JSON and SVG (every path command, every transform, shapes, styles, errors).
#include "superclothoid/fitting/sketch.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <gtest/gtest.h>

namespace sc {
using namespace sc::geometry;
using namespace sc::fitting;
namespace {

// Straight commands and transforms are exact up to rounding of a few operations.
constexpr double kExact = 1e-9;
// Curves are flattened to within kSvgFlatteningTolerance; the flattened points lie on the
// curve (only the chords between them deviate), so points are checked against the curve.
constexpr double kOnCurve = 1e-9;

TEST(SketchJson, ReadsStrokesAndOptionalFields) {
  const auto doc = JsonView::parseString(R"svg({"width": 640, "height": 480, "strokes": [
      {"points": [[0, 0], [10, 5], [20, 0]], "name": "a", "closed": true, "color": "#112233", "width": 3},
      {"points": [[1, 1], [2, 2]]}]})svg",
                                         "sketch.json");
  const Sketch s = parseSketchJson(doc.root());
  EXPECT_EQ(s.width, 640);
  EXPECT_EQ(s.height, 480);
  ASSERT_EQ(s.strokes.size(), 2u);
  EXPECT_EQ(s.strokes[0].name, "a");
  EXPECT_TRUE(s.strokes[0].closed);
  EXPECT_EQ(*s.strokes[0].color, "#112233");
  EXPECT_EQ(*s.strokes[0].width, 3.0);
  EXPECT_EQ(s.strokes[1].points[1], Vec2(2, 2));
  EXPECT_FALSE(s.strokes[1].color.has_value());
}

TEST(SketchJson, ErrorsNameTheJsonPath) {
  const auto doc =
      JsonView::parseString(R"svg({"strokes": [{"points": [[0, 0], [1, "x"]]}]})svg", "bad.json");
  try {
    parseSketchJson(doc.root());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("$.strokes[0].points[1]"), std::string::npos) << e.what();
  }
  const auto missing = JsonView::parseString(R"svg({"width": 3})svg", "m.json");
  EXPECT_THROW(parseSketchJson(missing.root()), InputError);
}

// Issue 19: a stroke with one point at 1e308 was dropped as "fewer than 2 distinct points"
// (every other point a repeat at that magnitude) with exit 0. Now the coordinate limit
// (limits.h) refuses it by its JSON path, with the value written readably.
TEST(SketchJson, CoordinatesPastTheLimitAreRefusedByPath) {
  auto error = [](const std::string& text) -> std::string {
    try {
      const auto doc = JsonView::parseString(text, "far.json");
      parseSketchJson(doc.root());
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_EQ(error(R"({"strokes": [{"points": [[0, 0], [10, 5], [1e308, 0], [20, 0]]}]})"),
            "far.json: $.strokes[0].points[2]: the point (1e308, 0) lies beyond the coordinate "
            "limit |x|, |y| <= 1e7 px");
  EXPECT_NE(error(R"({"strokes": [{"points": [[0, 0]]}, {"points": [[0, -2e7], [1, 1]]}]})")
                .find("far.json: $.strokes[1].points[0]: the point (0, -2e7)"),
            std::string::npos);
  EXPECT_EQ(error(R"({"strokes": [{"points": [[0, 0], [1e7, -1e7]]}]})"), "no error");
}

// An SVG scaled far beyond the page: readSketch checks the limit after the transforms, naming
// the element (1e200 is refused earlier, by the page limit of the SVG reader).
TEST(Svg, CoordinatesPastTheLimitAreRefusedByElement) {
  for (const char* scale : {"1e10", "1e200"}) {
    const auto file = std::filesystem::path(::testing::TempDir()) / "sc_far_sketch.svg";
    std::ofstream(file) << "<svg xmlns=\"http://www.w3.org/2000/svg\">\n<g transform=\"scale("
                        << scale << ")\"><path id=\"far\" d=\"M 0 0 L 1 2 L 3 1\" "
                        << "stroke=\"black\" fill=\"none\"/></g></svg>\n";
    try {
      readSketch(file);
      ADD_FAILURE() << "no error at scale " << scale;
    } catch (const InputError& e) {
      EXPECT_EQ(e.source(), file.string());
      EXPECT_EQ(std::string(e.where()).substr(0, 15), "path 'far' (lin") << e.what();
      EXPECT_LT(std::string(e.what()).size(), 300u) << e.what();
    }
    std::filesystem::remove(file);
  }
}

TEST(SketchJson, RoundTrip) {
  Sketch s;
  s.width = 100;
  s.height = 50;
  SketchStroke x;
  x.name = "x";
  x.points = {{1.5, 2}, {3, 4.25}};
  x.closed = true;
  x.color = "#abcdef";
  x.width = 2.0;
  s.strokes.push_back(x);
  const auto doc = JsonView::parseString(sketchToJson(s));
  const Sketch t = parseSketchJson(doc.root());
  ASSERT_EQ(t.strokes.size(), 1u);
  EXPECT_EQ(t.strokes[0].points, s.strokes[0].points);
  EXPECT_EQ(t.strokes[0].closed, true);
  EXPECT_EQ(t.width, 100);
}

Sketch svg(const std::string& body, const std::string& root = R"svg(width="200" height="100")svg") {
  return parseSvg("<svg xmlns=\"http://www.w3.org/2000/svg\" " + root + ">" + body + "</svg>",
                  "test.svg");
}

TEST(Svg, StraightCommandsAbsoluteAndRelative) {
  const Sketch s =
      svg(R"svg(<path d="M10,20 L30 20 H40 V50 l-10 0 h-5 v-10 m 100 0 l 1 1 z"/>)svg");
  EXPECT_EQ(s.width, 200);
  ASSERT_EQ(s.strokes.size(), 2u);
  const std::vector<Vec2> expected = {{10, 20}, {30, 20}, {40, 20}, {40, 50},
                                      {30, 50}, {25, 50}, {25, 40}};
  ASSERT_EQ(s.strokes[0].points.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i)
    EXPECT_LT((s.strokes[0].points[i] - expected[i]).norm(), kExact) << i;
  // "m" starts a new subpath relative to the pen; implicit line-to after it; z closes.
  EXPECT_TRUE(s.strokes[1].closed);
  EXPECT_LT((s.strokes[1].points[0] - Vec2(125, 40)).norm(), kExact);
  EXPECT_LT((s.strokes[1].points[1] - Vec2(126, 41)).norm(), kExact);
  EXPECT_LT((s.strokes[1].points.back() - Vec2(125, 40)).norm(), kExact);
}

TEST(Svg, CompactNumberSyntax) {
  // "1.5.5" is 1.5 then .5; "-1-2" is -1 then -2; exponents; arc flags without separators.
  const Sketch s = svg(R"svg(<path d="M1.5.5L-1-2l1e1,0E0 M0 0a5 5 0 0110 0"/>)svg");
  ASSERT_EQ(s.strokes.size(), 2u);
  EXPECT_LT((s.strokes[0].points[0] - Vec2(1.5, 0.5)).norm(), kExact);
  EXPECT_LT((s.strokes[0].points[1] - Vec2(-1, -2)).norm(), kExact);
  EXPECT_LT((s.strokes[0].points[2] - Vec2(9, -2)).norm(), kExact);
  EXPECT_LT((s.strokes[1].points.back() - Vec2(10, 0)).norm(), kExact);
}

// Distance of p to the cubic Bezier (dense search + Newton-free refinement by bisection).
double distanceToCubic(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  auto at = [&](double t) {
    const double u = 1 - t;
    return Vec2(u * u * u * a + 3 * u * u * t * b + 3 * u * t * t * c + t * t * t * d);
  };
  double best = 1e300, bestT = 0;
  for (int i = 0; i <= 2000; ++i) {
    const double t = i / 2000.0, dist = (at(t) - p).norm();
    if (dist < best) {
      best = dist;
      bestT = t;
    }
  }
  double lo = std::max(0.0, bestT - 1e-3), hi = std::min(1.0, bestT + 1e-3);
  for (int it = 0; it < 100; ++it) {
    const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
    if ((at(m1) - p).norm() < (at(m2) - p).norm()) {
      hi = m2;
    } else {
      lo = m1;
    }
  }
  return (at(0.5 * (lo + hi)) - p).norm();
}

TEST(Svg, CubicAndSmoothCubicAreFlattenedOnTheCurve) {
  const Sketch s = svg(
      R"svg(<path d="M0 0 C 50 -100 100 100 150 0 S 250 -100 300 0 c 10 10 20 10 30 0 s 20 -10 30 0"/>)svg");
  ASSERT_EQ(s.strokes.size(), 1u);
  const auto& pts = s.strokes[0].points;
  // S reflects the previous second control point: the second curve's first control is (200, -100).
  std::size_t onSecond = 0;
  for (const Vec2& p : pts) {
    if (p.x() > 150.0 + 1e-9 && p.x() < 300.0 - 1e-9) {
      EXPECT_LT(distanceToCubic(p, {150, 0}, {200, -100}, {250, -100}, {300, 0}), kOnCurve);
      ++onSecond;
    }
  }
  EXPECT_GT(onSecond, 10u);
  EXPECT_LT((pts.back() - Vec2(360, 0)).norm(), kExact);
  // Chord error within the flattening tolerance: the midpoint of each chord stays close.
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const Vec2 mid = 0.5 * (pts[i] + pts[i + 1]);
    if (mid.x() > 150.0 && mid.x() < 300.0) {
      EXPECT_LE(distanceToCubic(mid, {150, 0}, {200, -100}, {250, -100}, {300, 0}),
                kSvgFlatteningTolerance);
    }
  }
}

TEST(Svg, QuadraticSmoothQuadraticAndArcs) {
  const Sketch s = svg(R"svg(<path d="M0 0 Q 50 100 100 0 T 200 0 q 10 -20 20 0 t 20 0"/>
                          <path d="M 0 0 A 50 50 0 0 1 100 0"/>
                          <path d="M 0 0 a 50 25 30 1 0 60 10"/>)svg");
  ASSERT_EQ(s.strokes.size(), 3u);
  // T reflects (50, 100) about (100, 0): control (150, -100), so on (100, 200) the curve is
  // x = 100 + 100 t, y = -200 t (1 - t).
  std::size_t onT = 0;
  for (const Vec2& p : s.strokes[0].points) {
    if (p.x() <= 100.0 || p.x() >= 200.0) continue;
    const double t = (p.x() - 100.0) / 100.0;
    EXPECT_NEAR(p.y(), -200.0 * t * (1.0 - t), kOnCurve);
    ++onT;
  }
  EXPECT_GT(onT, 10u);
  EXPECT_LT((s.strokes[0].points.back() - Vec2(240, 0)).norm(), kExact);
  // The half circle of radius 50 about (50, 0), sweeping through y < 0 (sweep flag 1, y down).
  for (const Vec2& p : s.strokes[1].points) {
    EXPECT_NEAR((p - Vec2(50, 0)).norm(), 50.0, kOnCurve);
    EXPECT_LE(p.y(), 1e-9);
  }
  EXPECT_GT(s.strokes[1].points.size(), 20u);  // 0.1 px on a radius of 50 needs ~ 50 pieces
  // A rotated elliptical arc ends exactly at its end point.
  EXPECT_LT((s.strokes[2].points.back() - Vec2(60, 10)).norm(), kExact);
}

TEST(Svg, TransformsComposeThroughGroups) {
  const Sketch s = svg(R"svg(<g transform="translate(100 50)" stroke="black">
      <g transform="scale(2) rotate(90)"><line x1="0" y1="0" x2="10" y2="0"/></g>
      <polyline points="0,0 1,0" transform="matrix(1 0 0 1 5 6)"/>
      <polygon points="0,0 10,0 10,10" transform="skewX(45)"/>
      <line x1="0" y1="0" x2="10" y2="0" transform="rotate(90 10 0)"/>
      <line x1="0" y1="10" x2="0" y2="0" transform="skewY(45)"/>
    </g>)svg");
  ASSERT_EQ(s.strokes.size(), 5u);
  // translate(100 50) scale(2) rotate(90): (10, 0) -> (0, 10) -> (0, 20) -> (100, 70).
  EXPECT_LT((s.strokes[0].points[1] - Vec2(100, 70)).norm(), kExact);
  EXPECT_LT((s.strokes[1].points[0] - Vec2(105, 56)).norm(), kExact);
  EXPECT_TRUE(s.strokes[2].closed);
  EXPECT_LT((s.strokes[2].points[2] - Vec2(120, 60)).norm(), kExact);  // skewX: x += y
  EXPECT_LT((s.strokes[3].points[0] - Vec2(110, 40)).norm(), kExact);  // about (10, 0)
  EXPECT_LT((s.strokes[4].points[0] - Vec2(100, 60)).norm(), kExact);  // skewY at x = 0
}

TEST(Svg, ViewBoxShapesAndStyle) {
  const Sketch s = svg(R"svg(<g stroke="red" style="stroke-width: 3">
        <rect x="10" y="20" width="30" height="40"/>
        <circle cx="50" cy="50" r="10" stroke="#0f0"/>
        <ellipse cx="0" cy="0" rx="20" ry="10" style="stroke:rgb(0, 0, 255);stroke-width:2px"/>
        <text>ignored</text>
      </g>)svg",
                       R"svg(viewBox="-10 -20 400 300" width="800" height="600")svg");
  // The page is 800 x 600 px: the viewBox is scaled by 2 onto it (the old reader kept the
  // viewBox's units and size, 400 x 300).
  EXPECT_EQ(s.width, 800);
  EXPECT_EQ(s.height, 600);
  EXPECT_EQ(s.pixelsPerUnit, 2.0);
  ASSERT_EQ(s.strokes.size(), 3u);
  EXPECT_LT((s.strokes[0].points[0] - Vec2(40, 80)).norm(), kExact);  // viewBox origin moved
  EXPECT_EQ(*s.strokes[0].color, "#ff0000");
  EXPECT_EQ(*s.strokes[0].width, 6.0);
  EXPECT_EQ(*s.strokes[1].color, "#00ff00");
  for (const Vec2& p : s.strokes[1].points)
    EXPECT_NEAR((p - Vec2(120, 140)).norm(), 20.0, kOnCurve);
  EXPECT_TRUE(s.strokes[1].closed);
  EXPECT_EQ(*s.strokes[2].color, "#0000ff");
  EXPECT_EQ(*s.strokes[2].width, 4.0);
  ASSERT_EQ(s.texts.size(), 1u);
  EXPECT_EQ(s.texts[0].text, "ignored");
}

void expectSvgError(const std::string& text, const std::string& fragment) {
  try {
    parseSvg(text, "bad.svg");
    FAIL() << "no error for " << text;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.svg"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(Svg, ErrorsNameTheElementAndAttribute) {
  expectSvgError("<svg><path d=\"M 0 0 L 1\"/></svg>", "path 'path1' (line 1) attribute d");
  expectSvgError("<svg>\n<path id=\"p\" d=\"M 0 0 X 0 0\"/></svg>",
                 "path 'p' (line 2) attribute d");
  expectSvgError("<svg><g transform=\"shear(1)\"><line/></g></svg>",
                 "g 'g1' (line 1) attribute transform");
  expectSvgError("<svg><polyline points=\"0 0 1\"/></svg>",
                 "polyline 'polyline1' (line 1) attribute points");
  expectSvgError("<svg><path d=\"M 0 0 A 1 1 0 2 0 3 3\"/></svg>", "arc flag");
  expectSvgError("<svg viewBox=\"0 0 -1 1\"></svg>", "viewBox");
  expectSvgError("<svg><path d=\"M 1e999 0\"/></svg>", "out of range");
  expectSvgError("<notsvg/>", "not <svg>");
  expectSvgError("<svg><path", "XML error");
}

// Regression (fuzz_svg, UBSan): a huge arc radius made the piece count inf -> int.
TEST(Svg, HugeRadiiStayBounded) {
  const Sketch s = svg(R"svg(<path d="M 0 0 A 1e300 1e300 0 0 1 1 0"/><circle r="1e14"/>)svg");
  ASSERT_EQ(s.strokes.size(), 2u);
  EXPECT_LT((s.strokes[0].points.back() - Vec2(1, 0)).norm(), kExact);
  EXPECT_LE(s.strokes[1].points.size(), 4097u);
  // A circle of radius 1e300 has points beyond 1e15 px on the page: an error now.
  expectSvgError("<svg><circle r=\"1e300\"/></svg>",
                 "circle 'circle1' (line 1): a point lies beyond");
}

// Regression (found by fuzz_svg under UBSan): an arc of a hugely eccentric ellipse (rx = 1.2e94,
// ry = 120) has a zero angular step and a zero sweep, and 0 / 0 went to the int piece count.
TEST(Svg, ZeroSweepOfAHugeEllipseIsOnePiece) {
  const Sketch s = svg(
      R"svg(<path d="M 499 200 A 12000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000 120 0 0 1 420 200"/>)svg");
  ASSERT_EQ(s.strokes.size(), 1u);
  EXPECT_LE(s.strokes[0].points.size(), 4097u);
  EXPECT_LT((s.strokes[0].points.back() - Vec2(420, 200)).norm(), kExact);
  for (const Vec2& p : s.strokes[0].points) EXPECT_TRUE(p.allFinite());
}

}  // namespace
}  // namespace sc
