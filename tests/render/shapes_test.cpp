// Whole drawings (docs/DESIGN.md, 10): fills with their rules and opacities, the z order of
// shapes and rods, attached shapes moving rigidly with their rods, filled loops, text, and
// the Cairo and OpenGL back ends agreeing. Every case runs on both back ends.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "render_test_support.h"
#include "superclothoid/render/frame_renderer.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::render;
namespace {

using test::kPpm;

// A scene of W x H px at kPpm with one frame and no rods.
Trajectory emptyScene(int width, int height) {
  Trajectory tr;
  tr.source = "<test>";
  tr.scene.pixelsPerMeter = kPpm;
  tr.scene.width = width;
  tr.scene.height = height;
  tr.frames.push_back({});
  return tr;
}

// A closed polygon shape (world metres) filled with `fill`, no stroke.
Shape polygon(std::vector<Vec2> points, const std::string& fill, int order = 0) {
  Shape s;
  s.paths.push_back({std::move(points), true});
  s.paint.fill = fill;
  s.order = order;
  return s;
}
Shape rectangle(Vec2 a, Vec2 b, const std::string& fill, int order = 0) {
  return polygon({a, {b.x(), a.y()}, b, {a.x(), b.y()}}, fill, order);
}

Image render(const Trajectory& tr, RenderBackend backend, std::size_t frame = 0) {
  RenderOptions options;
  const FrameDrawing drawing =
      buildFrameDrawing(tr, tr.frames.at(frame), canvasMapping(tr, options), options, nullptr);
  return makeRenderer(backend)->render(drawing);
}

// Pixels nearer to `color` than to white (coverage >= 1/2 for an antialiased edge).
int countNear(const Image& img, const Rgba& color) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* p = img.pixel(x, y);
      double toColor = 0.0, toWhite = 0.0;
      const double c[3] = {color.r * 255, color.g * 255, color.b * 255};
      for (int k = 0; k < 3; ++k) {
        toColor += (p[k] - c[k]) * (p[k] - c[k]);
        toWhite += (p[k] - 255.0) * (p[k] - 255.0);
      }
      n += toColor < toWhite;
    }
  return n;
}

// Ink centroid, weighted by darkness (255 - min channel).
Vec2 inkCentroid(const Image& img) {
  double sw = 0.0, sx = 0.0, sy = 0.0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* p = img.pixel(x, y);
      const double w = 255 - std::min({p[0], p[1], p[2]});
      sw += w;
      sx += w * (x + 0.5);
      sy += w * (y + 0.5);
    }
  return sw > 0 ? Vec2(sx / sw, sy / sw) : Vec2(-1.0, -1.0);
}

void expectColor(const Image& img, int x, int y, int r, int g, int b, int tolerance,
                 const std::string& what) {
  const std::uint8_t* p = img.pixel(x, y);
  EXPECT_NEAR(p[0], r, tolerance) << what << " at (" << x << ", " << y << ")";
  EXPECT_NEAR(p[1], g, tolerance) << what << " at (" << x << ", " << y << ")";
  EXPECT_NEAR(p[2], b, tolerance) << what << " at (" << x << ", " << y << ")";
}

class Drawing : public ::testing::TestWithParam<RenderBackend> {};

TEST_P(Drawing, FilledRectangleCoversItsAreaInItsColour) {
  // 120.5 x 49.9 px at non-integer edges: x 30.2 .. 150.7, y_px 100 - 70.3 .. 100 - 20.4.
  Trajectory tr = emptyScene(200, 100);
  tr.scene.shapes.push_back(rectangle({0.0302, 0.0204}, {0.1507, 0.0703}, "#3366cc"));
  const Image img = render(tr, GetParam());
  const double area = 120.5 * 49.9, perimeter = 2.0 * (120.5 + 49.9);
  // Each boundary pixel is counted or not by its coverage: at most perimeter x 1 px off.
  const double tolerance = perimeter * 1.0;
  EXPECT_NEAR(countNear(img, {0.2, 0.4, 0.8, 1.0}), area, tolerance);
  expectColor(img, 90, 55, 0x33, 0x66, 0xcc, 1, "inside");  // 8-bit rounding
  expectColor(img, 20, 55, 255, 255, 255, 0, "left of it");
  expectColor(img, 90, 20, 255, 255, 255, 0, "above it");
}

TEST_P(Drawing, FillOpacityBlendsWithThePage) {
  // Red at fill-opacity 0.5 (and a second one at opacity 0.5) over white: 255, 127.5, 127.5.
  Trajectory tr = emptyScene(100, 100);
  Shape a = rectangle({0.01, 0.01}, {0.04, 0.09}, "#ff0000");
  a.paint.fillOpacity = 0.5;
  Shape b = rectangle({0.06, 0.01}, {0.09, 0.09}, "#ff0000");
  b.paint.opacity = 0.5;
  tr.scene.shapes = {a, b};
  const Image img = render(tr, GetParam());
  constexpr int kTolerance = 2;  // 8-bit rounding of the colour and of the blend
  expectColor(img, 25, 50, 255, 128, 128, kTolerance, "fill-opacity 0.5");
  expectColor(img, 75, 50, 255, 128, 128, kTolerance, "opacity 0.5");
}

TEST_P(Drawing, FillRulesOnNestedSquares) {
  // Outer 20..80 px and inner 40..60 px, both counter-clockwise: winding 2 in the middle,
  // filled by nonzero, a hole by even-odd.
  for (bool evenOdd : {false, true}) {
    Trajectory tr = emptyScene(100, 100);
    Shape s = rectangle({0.02, 0.02}, {0.08, 0.08}, "#000000");
    s.paths.push_back({{{0.04, 0.04}, {0.06, 0.04}, {0.06, 0.06}, {0.04, 0.06}}, true});
    s.paint.evenOdd = evenOdd;
    tr.scene.shapes = {s};
    const Image img = render(tr, GetParam());
    const int centre = evenOdd ? 255 : 0;
    expectColor(img, 50, 50, centre, centre, centre, 0, evenOdd ? "even-odd" : "nonzero");
    expectColor(img, 30, 30, 0, 0, 0, 0, "the ring");
    expectColor(img, 10, 10, 255, 255, 255, 0, "outside");
  }
}

TEST_P(Drawing, ZOrderOfShapesAndRods) {
  // Red (order 1) and blue (order 3) squares overlap; a green rod of order 2 crosses both:
  // over the red, under the blue. Blue covers red where they overlap.
  Trajectory tr = emptyScene(200, 100);
  tr.scene.shapes = {rectangle({0.02, 0.02}, {0.12, 0.08}, "#ff0000", 1),
                     rectangle({0.08, 0.02}, {0.18, 0.08}, "#0000ff", 3)};
  RodStyle rod;
  rod.name = "rod";
  rod.color = "#00ff00";
  rod.width = 6.0;
  rod.order = 2;
  tr.scene.rods.push_back(rod);
  RodState state;
  state.name = "rod";
  for (int i = 0; i <= 10; ++i) state.points.push_back({0.01 + 0.018 * i, 0.05});
  tr.frames[0].rods.push_back(state);
  const Image img = render(tr, GetParam());
  expectColor(img, 100, 30, 0, 0, 255, 0, "blue over red");
  expectColor(img, 50, 50, 0, 255, 0, 0, "the rod over red");
  expectColor(img, 150, 50, 0, 0, 255, 0, "blue over the rod");
  expectColor(img, 50, 30, 255, 0, 0, 0, "red");
  // Without an order the rod comes after every shape.
  tr.scene.rods[0].order.reset();
  const Image after = render(tr, GetParam());
  expectColor(after, 150, 50, 0, 255, 0, 0, "an unordered rod over blue");
}

// A straight rod of 0.1 m from (0.1, 0.1) along +x in frame 0, turned by 90 degrees about its
// start in frame 1 (pointing up). The rod itself is not drawn (a paint without a stroke).
Trajectory turningRod(bool exactCurve) {
  Trajectory tr = emptyScene(200, 200);
  tr.frames.push_back({});
  tr.frames[1].t = 1.0;
  RodStyle style;
  style.name = "stem";
  style.length = 0.1;
  style.paint = Paint{};
  style.paint->stroke.reset();
  tr.scene.rods.push_back(style);
  for (int f = 0; f < 2; ++f) {
    const double theta = f == 0 ? 0.0 : M_PI / 2;
    const AngleBasisCurve line(CurveModel::Clothoid, {0.1, 0.1}, theta, {0.1}, {0.0, 0.0});
    RodState s;
    s.name = "stem";
    s.points = line.sample(11);
    if (exactCurve) s.curve = line;
    tr.frames[f].rods.push_back(s);
  }
  return tr;
}

TEST_P(Drawing, AttachedShapeMovesRigidlyWithItsRod) {
  for (bool exactCurve : {true, false}) {
    Trajectory tr = turningRod(exactCurve);
    // A 20 x 10 mm square 30 mm above the rod's middle (s = 0.05 m), attached there.
    Shape leaf = rectangle({0.14, 0.125}, {0.16, 0.135}, "#000000");
    leaf.attachment = Shape::Attachment{"stem", 0.05, {0.15, 0.1}, 0.0};
    tr.scene.shapes = {leaf};
    const double H = 200.0;
    // Frame 0: as drawn. Frame 1: rotated by 90 degrees about the anchor, the anchor moved to
    // the rod's point at s, (0.1, 0.15): the centre (0.15, 0.13) goes to (0.07, 0.15).
    const Vec2 c0 = test::toPixels({0.15, 0.13}, H), c1 = test::toPixels({0.07, 0.15}, H);
    constexpr double kCentroidPx = 0.5;  // the brief's figure; the square's AA is symmetric
    const Vec2 m0 = inkCentroid(render(tr, GetParam(), 0));
    const Vec2 m1 = inkCentroid(render(tr, GetParam(), 1));
    EXPECT_NEAR(m0.x(), c0.x(), kCentroidPx) << "exact curve " << exactCurve;
    EXPECT_NEAR(m0.y(), c0.y(), kCentroidPx) << "exact curve " << exactCurve;
    EXPECT_NEAR(m1.x(), c1.x(), kCentroidPx) << "exact curve " << exactCurve;
    EXPECT_NEAR(m1.y(), c1.y(), kCentroidPx) << "exact curve " << exactCurve;
    // And turned: 10 px wide and 20 px tall now (inked columns and rows).
    const Image img = render(tr, GetParam(), 1);
    int minX = 1000, maxX = -1, minY = 1000, maxY = -1;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x)
        if (test::inked(img, x, y)) {
          minX = std::min(minX, x);
          maxX = std::max(maxX, x);
          minY = std::min(minY, y);
          maxY = std::max(maxY, y);
        }
    EXPECT_NEAR(maxX - minX + 1, 10, 1);
    EXPECT_NEAR(maxY - minY + 1, 20, 1);
  }
}

TEST_P(Drawing, ClosedRodWithAFillIsFilled) {
  // A circle of radius 30 px as a loop rod (an arc of 2 pi r), filled green, no stroke.
  const double r = 0.03;
  const AngleBasisCurve circle(CurveModel::Arcs, {0.1, 0.02}, 0.0, {2 * M_PI * r}, {1.0 / r});
  for (bool exactCurve : {true, false}) {
    Trajectory tr = test::singleFrame({circle}, 200, 100, 4.0, exactCurve, 200);
    tr.frames[0].rods[0].points.back() = tr.frames[0].rods[0].points.front();  // a loop
    Paint paint;
    paint.fill = "#00aa00";
    paint.stroke.reset();
    tr.scene.rods[0].paint = paint;
    const Image img = render(tr, GetParam());
    const double area = M_PI * 30.0 * 30.0, perimeter = 2.0 * M_PI * 30.0;
    // The sampled loop is a 199-gon inscribed in the circle: area smaller by < 0.02 %.
    EXPECT_NEAR(countNear(img, {0.0, 0xaa / 255.0, 0.0, 1.0}), area, perimeter * 1.0)
        << "exact curve " << exactCurve;
    expectColor(img, 100, 50, 0, 0xaa, 0, 1, "the centre");
  }
}

// The box of inked pixels.
struct InkBox {
  int minX = 1 << 30, maxX = -1, minY = 1 << 30, maxY = -1;
  bool empty() const { return maxX < 0; }
};
InkBox inkBox(const Image& img, int threshold = 64) {
  InkBox b;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (test::inked(img, x, y, threshold)) {
        b.minX = std::min(b.minX, x);
        b.maxX = std::max(b.maxX, x);
        b.minY = std::min(b.minY, y);
        b.maxY = std::max(b.maxY, y);
      }
  return b;
}

Shape textShape(const std::string& text, Vec2 position, const std::string& anchor,
                double angle = 0.0) {
  Shape s;
  s.paint.fill = "#000000";
  ShapeText t;
  t.text = text;
  t.position = position;
  t.anchor = anchor;
  t.fontSize = 20.0;
  t.angle = angle;
  s.text = t;
  return s;
}

TEST_P(Drawing, TextInkSitsOnItsBaselineFromItsAnchor) {
  // "Hello" at 20 px: no descender, so the ink ends on the baseline; its top is the height of
  // 'H' and 'l' (0.7 .. 0.8 em in sans-serif fonts); a glyph's side bearing is < 0.1 em.
  const double fs = 20.0, H = 100.0;
  const double bearing = 0.1 * fs, aa = 1.0;  // + 1 px of antialiasing
  {
    Trajectory tr = emptyScene(200, 100);
    tr.scene.shapes = {textShape("Hello", {0.02, 0.04}, "start")};  // (20, 60) px
    const InkBox b = inkBox(render(tr, GetParam()));
    ASSERT_FALSE(b.empty());
    EXPECT_GE(b.minX, 20 - aa);
    EXPECT_LE(b.minX, 20 + bearing);
    EXPECT_GE(b.maxX - b.minX, 2.0 * fs);  // five letters: 2.5 .. 3 em wide
    EXPECT_LE(b.maxX - b.minX, 3.5 * fs);
    EXPECT_LE(b.maxY, H - 40 + aa);      // nothing below the baseline
    EXPECT_GE(b.maxY, H - 40 - 1 - aa);  // but down to it
    EXPECT_GE(b.minY, H - 40 - 0.85 * fs - aa);
    EXPECT_LE(b.minY, H - 40 - 0.6 * fs + aa);
  }
  {
    // Anchor middle: the ink is centred on the anchor (within the bearings).
    Trajectory tr = emptyScene(200, 100);
    tr.scene.shapes = {textShape("Hello", {0.1, 0.04}, "middle")};
    const InkBox b = inkBox(render(tr, GetParam()));
    ASSERT_FALSE(b.empty());
    EXPECT_NEAR(0.5 * (b.minX + b.maxX + 1), 100.0, bearing);
    // Anchor end: the ink ends at the anchor.
    tr.scene.shapes = {textShape("Hello", {0.1, 0.04}, "end")};
    const InkBox e = inkBox(render(tr, GetParam()));
    EXPECT_LE(e.maxX + 1, 100 + aa);
    EXPECT_GE(e.maxX + 1, 100 - bearing);
  }
  {
    // Turned by 90 degrees counter-clockwise: the line goes up from the anchor (100, 90) px,
    // its ink to the left of the anchor's column (the letters' tops point left).
    Trajectory tr = emptyScene(200, 100);
    tr.scene.shapes = {textShape("Hello", {0.1, 0.01}, "start", M_PI / 2)};
    const InkBox b = inkBox(render(tr, GetParam()));
    ASSERT_FALSE(b.empty());
    EXPECT_LE(b.maxY + 1, 90 - 0 + aa);
    EXPECT_GE(b.maxY + 1, 90 - bearing);
    EXPECT_GE(b.maxY - b.minY, 2.0 * fs);
    EXPECT_LE(b.maxX + 1, 100 + aa);
    EXPECT_GE(b.minX, 100 - 0.85 * fs - aa);
  }
}

TEST_P(Drawing, StrokeWidthCapsAndOpacity) {
  // A horizontal line 100 px long, 10 px wide; butt caps end at the points, square caps
  // 5 px beyond, round caps 5 px beyond on the axis. Stroke-opacity 0.5 black over white:
  // 127.5, blended once even where the GL back end's pieces overlap.
  for (LineCap cap : {LineCap::Butt, LineCap::Square, LineCap::Round}) {
    Trajectory tr = emptyScene(200, 100);
    Shape s;
    s.paths.push_back({{{0.05, 0.05}, {0.1, 0.05}, {0.15, 0.05}}, false});
    s.paint.stroke = "#000000";
    s.paint.strokeWidth = 10.0;
    s.paint.strokeOpacity = 0.5;
    s.paint.cap = cap;
    tr.scene.shapes = {s};
    const Image img = render(tr, GetParam());
    const double reach = cap == LineCap::Butt ? 0.0 : 5.0;
    const InkBox b = inkBox(img, 32);
    EXPECT_NEAR(b.minX, 50 - reach, 1.0) << geometry::lineCapName(cap);
    EXPECT_NEAR(b.maxX + 1, 150 + reach, 1.0) << geometry::lineCapName(cap);
    EXPECT_NEAR(b.minY, 45, 1.0);
    EXPECT_NEAR(b.maxY + 1, 55, 1.0);
    expectColor(img, 100, 50, 128, 128, 128, 2, "the middle joint");
    expectColor(img, 75, 50, 128, 128, 128, 2, "a segment");
  }
}

TEST_P(Drawing, PageColourIsTheBackground) {
  Trajectory tr = emptyScene(50, 50);
  tr.scene.pageColor = "#336699";
  expectColor(render(tr, GetParam()), 25, 25, 0x33, 0x66, 0x99, 1, "page");
  tr.scene.style["background_color"] = std::string("#ffeedd");  // render.style still wins
  expectColor(render(tr, GetParam()), 25, 25, 0xff, 0xee, 0xdd, 1, "style");
}

INSTANTIATE_TEST_SUITE_P(Backends, Drawing,
                         ::testing::Values(RenderBackend::Cairo, RenderBackend::Gl),
                         [](const auto& info) {
                           return std::string(renderBackendName(info.param));
                         });

// A drawing of every kind of item: fills, rules, a translucent stroke with joins, a text,
// a rod between them.
Trajectory mixedDrawing() {
  Trajectory tr = emptyScene(320, 200);
  Shape star =
      polygon({{0.16, 0.19}, {0.2, 0.05}, {0.09, 0.14}, {0.23, 0.14}, {0.12, 0.05}}, "#cc8800", 1);
  star.paint.evenOdd = true;
  Shape zigzag;
  zigzag.paths.push_back({{{0.02, 0.02}, {0.06, 0.1}, {0.1, 0.02}, {0.14, 0.1}}, false});
  zigzag.paint.stroke = "#003399";
  zigzag.paint.strokeWidth = 8.0;
  zigzag.paint.strokeOpacity = 0.7;
  zigzag.paint.join = LineJoin::Miter;
  zigzag.order = 3;
  Shape text = textShape("Whole", {0.24, 0.03}, "start");
  text.order = 4;
  tr.scene.shapes = {rectangle({0.01, 0.12}, {0.08, 0.19}, "#ff0000", 0), star, zigzag, text};
  RodStyle rod;
  rod.name = "rod";
  rod.paint = Paint{};
  rod.paint->stroke = "#222222";
  rod.paint->strokeWidth = 5.0;
  rod.order = 2;
  tr.scene.rods.push_back(rod);
  RodState state;
  state.name = "rod";
  state.curve =
      AngleBasisCurve(CurveModel::Clothoid, {0.02, 0.16}, -0.3, {0.14, 0.14}, {0.0, 10.0, 20.0});
  state.points = state.curve->sample(40);
  tr.frames[0].rods.push_back(state);
  return tr;
}

TEST(DrawingBackends, CairoAndGlAgreeOnShapes) {
  const Trajectory tr = mixedDrawing();
  const Image cairo = render(tr, RenderBackend::Cairo);
  const Image gl = render(tr, RenderBackend::Gl);
  constexpr double kMinIoU = 0.9;  // as the rods' cross-backend test (renderer_test.cpp)
  const double iou = test::inkIoU(cairo, gl);
  RecordProperty("ink_iou", std::to_string(iou));
  EXPECT_GE(iou, kMinIoU);
  // And the colours inside agree: mean absolute difference over the pixels inked in both.
  double sum = 0.0;
  int n = 0;
  for (int y = 0; y < cairo.height; ++y)
    for (int x = 0; x < cairo.width; ++x)
      if (test::inked(cairo, x, y, 64) && test::inked(gl, x, y, 64)) {
        for (int k = 0; k < 3; ++k) sum += std::abs(cairo.pixel(x, y)[k] - gl.pixel(x, y)[k]);
        ++n;
      }
  const double mean = n ? sum / (3.0 * n) : 0.0;
  RecordProperty("mean_colour_difference", std::to_string(mean));
  constexpr double kMeanColour = 8.0;  // /255: antialiased rims differ, insides are equal
  EXPECT_LE(mean, kMeanColour);
}

// librsvg as the reference rasteriser: the same shapes written as SVG by hand.
TEST(DrawingReference, MatchesRsvgConvert) {
  if (std::system("rsvg-convert --version > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "rsvg-convert (librsvg2-bin) is not installed";
  const auto dir = test::freshDir("rsvg");
  std::filesystem::create_directories(dir);
  // 320 x 200 px, y down: the world (x, y) m is (1000 x, 200 - 1000 y) px.
  const std::string svg = R"(<svg xmlns="http://www.w3.org/2000/svg" width="320" height="200">
  <rect x="10" y="10" width="70" height="70" fill="#ff0000"/>
  <path d="M 160 10 L 200 150 L 90 60 L 230 60 L 120 150 Z" fill="#cc8800" fill-rule="evenodd"/>
  <path d="M 20 180 L 60 100 L 100 180 L 140 100" fill="none" stroke="#003399" stroke-width="8"
        stroke-opacity="0.7" stroke-linejoin="miter"/>
  <path d="M 180 190 L 300 110" fill="none" stroke="#222222" stroke-width="5"
        stroke-linecap="round" opacity="0.8"/>
</svg>)";
  std::ofstream(dir / "ref.svg") << svg;
  const std::string command = "rsvg-convert -w 320 -h 200 -b white -o '" +
                              (dir / "ref.png").string() + "' '" + (dir / "ref.svg").string() +
                              "' 2> /dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0);
  const Image ref = readPng(dir / "ref.png");
  ASSERT_EQ(ref.width, 320);

  Trajectory tr = emptyScene(320, 200);
  Shape star =
      polygon({{0.16, 0.19}, {0.2, 0.05}, {0.09, 0.14}, {0.23, 0.14}, {0.12, 0.05}}, "#cc8800", 1);
  star.paint.evenOdd = true;
  Shape zigzag;
  zigzag.paths.push_back({{{0.02, 0.02}, {0.06, 0.1}, {0.1, 0.02}, {0.14, 0.1}}, false});
  zigzag.paint.stroke = "#003399";
  zigzag.paint.strokeWidth = 8.0;
  zigzag.paint.strokeOpacity = 0.7;
  zigzag.order = 2;
  Shape line;
  line.paths.push_back({{{0.18, 0.01}, {0.3, 0.09}}, false});
  line.paint.stroke = "#222222";
  line.paint.strokeWidth = 5.0;
  line.paint.cap = LineCap::Round;
  line.paint.opacity = 0.8;
  line.order = 3;
  tr.scene.shapes = {rectangle({0.01, 0.12}, {0.08, 0.19}, "#ff0000", 0), star, zigzag, line};

  // The issue's measure: >= 95 % of each picture's ink within 2 px of the other's ink, and
  // the colours on the shared ink within 30/255 on average.
  auto inkWithin = [](const Image& a, const Image& b, int radius) {
    int inked = 0, near = 0;
    for (int y = 0; y < a.height; ++y)
      for (int x = 0; x < a.width; ++x) {
        if (!test::inked(a, x, y, 64)) continue;
        ++inked;
        bool found = false;
        for (int dy = -radius; dy <= radius && !found; ++dy)
          for (int dx = -radius; dx <= radius && !found; ++dx) {
            const int u = x + dx, v = y + dy;
            found = u >= 0 && v >= 0 && u < b.width && v < b.height && test::inked(b, u, v, 64);
          }
        near += found;
      }
    return inked ? static_cast<double>(near) / inked : 1.0;
  };
  for (RenderBackend backend : {RenderBackend::Cairo, RenderBackend::Gl}) {
    const Image img = render(tr, backend);
    const double ours = inkWithin(img, ref, 2), theirs = inkWithin(ref, img, 2);
    RecordProperty(std::string(renderBackendName(backend)) + "_ink_near_rsvg",
                   std::to_string(ours));
    EXPECT_GE(ours, 0.95) << renderBackendName(backend);
    EXPECT_GE(theirs, 0.95) << renderBackendName(backend);
    double sum = 0.0;
    int n = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x)
        if (test::inked(img, x, y, 64) && test::inked(ref, x, y, 64)) {
          for (int k = 0; k < 3; ++k) sum += std::abs(img.pixel(x, y)[k] - ref.pixel(x, y)[k]);
          ++n;
        }
    const double mean = n ? sum / (3.0 * n) : 0.0;
    RecordProperty(std::string(renderBackendName(backend)) + "_colour_vs_rsvg",
                   std::to_string(mean));
    EXPECT_LE(mean, 30.0) << renderBackendName(backend);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sc
