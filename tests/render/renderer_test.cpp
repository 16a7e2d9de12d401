// Pixels of known curves: every sampled point is inked, nothing is inked beyond
// width/2 + 1.5 px, and the Cairo and OpenGL back ends agree.
#include <unistd.h>

#include <cmath>

#include <gtest/gtest.h>

#include "render_test_support.h"
#include "superclothoid/render/frame_renderer.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::render;
namespace {

using test::kPpm;

// Beyond width/2 the ink of an anti-aliased stroke stops within one pixel diagonal (0.71 px)
// for an exact outline; 1.5 px also absorbs the 0.05 px Bezier tolerance and MSAA sample
// positions (the figure).
constexpr double kHaloPx = 1.5;

AngleBasisCurve knownCircle() {
  // Radius 60 px around (100, 100) px of a 200 x 200 canvas; starts at the rightmost point.
  const double r = 0.06;
  return AngleBasisCurve(CurveModel::Arcs, {0.1 + r, 0.1}, M_PI / 2, {2 * M_PI * r}, {1.0 / r});
}

AngleBasisCurve knownClothoid() {
  // Curvature from 0 to 40 1/m over 0.15 m in three elements: a spiral that turns ~3 rad.
  return AngleBasisCurve(CurveModel::Clothoid, {0.03, 0.05}, 0.2, {0.05, 0.05, 0.05},
                         {0.0, 13.0, 27.0, 40.0});
}

struct Case {
  const char* name;
  RenderBackend backend;
  bool exactCurve;
  bool clothoid;
};

class KnownCurve : public ::testing::TestWithParam<Case> {};

TEST_P(KnownCurve, InkCoversTheCurveAndNothingBeyondTheHalo) {
  const Case c = GetParam();
  constexpr int kSize = 200;
  constexpr double kWidth = 4.0;  // px
  const AngleBasisCurve curve = c.clothoid ? knownClothoid() : knownCircle();
  const Trajectory tr = test::singleFrame({curve}, kSize, kSize, kWidth, c.exactCurve);
  RenderOptions options;
  const CanvasMapping mapping = canvasMapping(tr, options);
  const FrameDrawing drawing = buildFrameDrawing(tr, tr.frames[0], mapping, options, nullptr);
  const Image img = makeRenderer(c.backend)->render(drawing);
  ASSERT_EQ(img.width, kSize);
  ASSERT_EQ(img.height, kSize);

  int missed = 0;
  for (const Vec2& w : curve.sample(400)) {
    const Vec2 p = test::toPixels(w, kSize);
    if (!test::inked(img, static_cast<int>(p.x()), static_cast<int>(p.y()))) ++missed;
  }
  EXPECT_EQ(missed, 0);

  const auto dist = test::distanceField(test::densePixels(curve, kSize), kSize, kSize);
  int stray = 0, ink = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      if (!test::background(img, x, y)) ++ink;
      if (dist[static_cast<std::size_t>(y) * kSize + x] > kWidth / 2 + kHaloPx &&
          !test::background(img, x, y))
        ++stray;
    }
  EXPECT_EQ(stray, 0);
  // Ink area ~ width x length (px^2): within 25 % (anti-aliased rims add ~2 px of width).
  const double expected = kWidth * curve.length() * kPpm;
  EXPECT_GT(ink, 0.75 * expected);
  EXPECT_LT(ink, 1.75 * expected);
}

INSTANTIATE_TEST_SUITE_P(
    Backends, KnownCurve,
    ::testing::Values(Case{"CairoCircleExact", RenderBackend::Cairo, true, false},
                      Case{"CairoCircleSamples", RenderBackend::Cairo, false, false},
                      Case{"CairoClothoidExact", RenderBackend::Cairo, true, true},
                      Case{"CairoClothoidSamples", RenderBackend::Cairo, false, true},
                      Case{"GlCircleExact", RenderBackend::Gl, true, false},
                      Case{"GlClothoidExact", RenderBackend::Gl, true, true},
                      Case{"GlClothoidSamples", RenderBackend::Gl, false, true}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Backends, CairoAndGlAgreeOnTheSameFrame) {
  // Several rods, a taper, a circle obstacle, the ground and overlays.
  Trajectory tr = test::singleFrame({knownCircle(), knownClothoid()}, 320, 240, 6.0, true);
  tr.scene.rods[1].tipWidth = 1.0;
  tr.scene.groundY = 0.02;
  tr.scene.obstacles.push_back(Obstacle::circle({0.25, 0.15}, 0.03, 0.0));
  RenderOptions options;
  options.overlays.nodes = true;
  const CanvasMapping mapping = canvasMapping(tr, options);
  const FrameDrawing drawing = buildFrameDrawing(tr, tr.frames[0], mapping, options, nullptr);
  const Image cairo = CairoRenderer().render(drawing);
  const Image gl = GlRenderer().render(drawing);
  constexpr double kMinIoU = 0.9;  // the figure; measured 0.987 (rims of AA differ)
  const double iou = test::inkIoU(cairo, gl);
  RecordProperty("ink_iou", std::to_string(iou));
  EXPECT_GE(iou, kMinIoU);
}

// A pentagram obstacle is filled by the even-odd rule in both back ends, as obstacleGap has
// its inside: its tips are inked, its middle pentagon and the notches between the tips are
// not; an invisible obstacle (a drawn shape made an obstacle) is not drawn.
TEST(Backends, PolygonObstaclesAreFilledEvenOddAndInvisibleOnesAreNot) {
  const AngleBasisCurve bar(CurveModel::Clothoid, {0.15, 0.19}, 0.0, {0.03}, {0.0, 0.0});
  Trajectory tr = test::singleFrame({bar}, 200, 200, 4.0, true);
  std::vector<Vec2> star;
  for (int k = 0; k < 5; ++k) {
    const double a = 0.5 * M_PI + 4.0 * M_PI * k / 5.0;
    star.push_back(Vec2(0.1, 0.1) + 0.08 * Vec2(std::cos(a), std::sin(a)));
  }
  tr.scene.obstacles.push_back(Obstacle::polygon(star, 0.0));
  Obstacle hidden = Obstacle::polygon({{0.005, 0.005}, {0.035, 0.005}, {0.035, 0.035}}, 0.0);
  hidden.visible = false;
  tr.scene.obstacles.push_back(hidden);
  RenderOptions options;
  const FrameDrawing drawing =
      buildFrameDrawing(tr, tr.frames[0], canvasMapping(tr, options), options, nullptr);
  for (const Image& img : {CairoRenderer().render(drawing), GlRenderer().render(drawing)}) {
    for (int k = 0; k < 5; ++k) {
      // 65 px out along each tip's axis: inside the tip (the tips start 31 px out).
      const double a = 0.5 * M_PI + 2.0 * M_PI * k / 5.0;
      const Vec2 tip = test::toPixels(Vec2(0.1, 0.1) + 0.065 * Vec2(std::cos(a), std::sin(a)), 200);
      EXPECT_TRUE(test::inked(img, static_cast<int>(tip.x()), static_cast<int>(tip.y()))) << k;
      // Between two tips, 60 px out: the notch is free.
      const double b = a + M_PI / 5.0;
      const Vec2 notch =
          test::toPixels(Vec2(0.1, 0.1) + 0.06 * Vec2(std::cos(b), std::sin(b)), 200);
      EXPECT_TRUE(test::background(img, static_cast<int>(notch.x()), static_cast<int>(notch.y())))
          << k;
    }
    EXPECT_TRUE(test::background(img, 100, 100));  // the middle pentagon: outside (even-odd)
    EXPECT_TRUE(test::background(img, 28, 190));   // the invisible triangle
  }
}

TEST(Backends, GlRowsAreTopFirst) {
  // A short horizontal rod near the top of the canvas must be inked near the top rows.
  const AngleBasisCurve bar(CurveModel::Clothoid, {0.02, 0.09}, 0.0, {0.06}, {0.0, 0.0});
  const Trajectory tr = test::singleFrame({bar}, 100, 100, 4.0, true);
  RenderOptions options;
  const FrameDrawing drawing =
      buildFrameDrawing(tr, tr.frames[0], canvasMapping(tr, options), options, nullptr);
  const Image img = GlRenderer().render(drawing);
  EXPECT_TRUE(test::inked(img, 50, 10));  // y_px = 100 - 90 = 10
  EXPECT_TRUE(test::background(img, 50, 89));
}

TEST(Backends, TaperNarrowsTheTip) {
  const AngleBasisCurve bar(CurveModel::Clothoid, {0.02, 0.05}, 0.0, {0.16}, {0.0, 0.0});
  Trajectory tr = test::singleFrame({bar}, 200, 100, 12.0, true);
  tr.scene.rods[0].tipWidth = 2.0;
  RenderOptions options;
  for (RenderBackend backend : {RenderBackend::Cairo, RenderBackend::Gl}) {
    const FrameDrawing d =
        buildFrameDrawing(tr, tr.frames[0], canvasMapping(tr, options), options, nullptr);
    const Image img = makeRenderer(backend)->render(d);
    auto columnInk = [&](int x) {
      int n = 0;
      for (int y = 0; y < img.height; ++y) n += test::inked(img, x, y);
      return n;
    };
    // Width at 10 % and 90 % of the length: 11 and 3 px; one pixel of rounding either way.
    constexpr int kPixelTol = 1;
    EXPECT_NEAR(columnInk(20 + 16), 11, kPixelTol) << renderBackendName(backend);
    EXPECT_NEAR(columnInk(20 + 144), 3, kPixelTol) << renderBackendName(backend);
  }
}

TEST(Catmull, PassesThroughEverySampleAndIsC1) {
  std::vector<Vec2> pts;
  for (int i = 0; i < 10; ++i) pts.emplace_back(i * 3.0, std::sin(i * 0.5) * 5.0);
  const auto bz = catmullRomBeziers(pts);
  ASSERT_EQ(bz.size(), pts.size() - 1);
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    EXPECT_EQ(bz[i].p0, pts[i]);
    EXPECT_EQ(bz[i].p3, pts[i + 1]);
    if (i > 0) {
      constexpr double kExact = 1e-12;  // the two tangents are the same expression
      EXPECT_NEAR(((bz[i].p1 - bz[i].p0) - (bz[i - 1].p3 - bz[i - 1].p2)).norm(), 0.0, kExact);
    }
  }
}

TEST(Colors, ParseHex) {
  const auto c = parseColor("#ff8000");
  ASSERT_TRUE(c);
  EXPECT_DOUBLE_EQ(c->r, 1.0);
  EXPECT_NEAR(c->g, 128 / 255.0, 1e-15);
  EXPECT_DOUBLE_EQ(c->b, 0.0);
  EXPECT_FALSE(parseColor("ff8000"));
  EXPECT_FALSE(parseColor("#ff80zz"));
}

}  // namespace
}  // namespace sc
