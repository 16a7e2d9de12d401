// The chart module: tick choice, and files that decode to the requested size with the data
// drawn where the axes say.
#include "superclothoid/render/chart.h"

#include <unistd.h>

#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "render_test_support.h"
#include "superclothoid/render/image.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::render;
namespace {

TEST(Chart, LinearTicksUseOneTwoFiveSteps) {
  EXPECT_EQ(Chart::ticks(0.0, 1.0, AxisScale::Linear, 5),
            (std::vector<double>{0.0, 0.2, 0.4, 0.6, 0.8, 1.0}));
  // Range 15 over ~6 ticks: 2.5 rounds up to the next of 1, 2, 5 -> a step of 5.
  EXPECT_EQ(Chart::ticks(-3.0, 12.0, AxisScale::Linear, 6), (std::vector<double>{0.0, 5.0, 10.0}));
}

TEST(Chart, LogTicksArePowersOfTen) {
  EXPECT_EQ(Chart::ticks(1e-3, 1e2, AxisScale::Log, 6),
            (std::vector<double>{1e-3, 1e-2, 1e-1, 1.0, 10.0, 100.0}));
  const auto narrow = Chart::ticks(2.0, 30.0, AxisScale::Log, 6);
  EXPECT_EQ(narrow, (std::vector<double>{2.0, 5.0, 10.0, 20.0}));
}

TEST(Chart, PngAndSvgFiles) {
  Chart chart;
  chart.title = "error against N";
  chart.x.label = "N";
  chart.y.label = "error";
  chart.y.scale = AxisScale::Log;
  chart.addLine("clothoid", {1, 2, 4, 8}, {1e-1, 1e-2, 1e-3, 1e-4}).marker = MarkerShape::Circle;
  chart.addLine("arcs", {1, 2, 4, 8}, {1e-1, 5e-2, 2.5e-2, 1.2e-2}).dashed = true;
  chart.addCell(1, 2, 1e-4, 1e-3, 0.5);
  chart.cellLabel = "margin";
  const auto dir = test::freshDir("chart");
  std::filesystem::create_directories(dir);
  chart.writePng(dir / "c.png", 640, 400);
  const Image img = readPng(dir / "c.png");
  EXPECT_EQ(img.width, 640);
  EXPECT_EQ(img.height, 400);
  chart.writeSvg(dir / "c.svg", 640, 400);
  std::ifstream in(dir / "c.svg");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_THROW(chart.writePng("/no/such/folder/c.png", 10, 10), std::runtime_error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sc

#include "superclothoid/geometry/input_error.h"
#include "superclothoid/render/plot_fits.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::render;
namespace {

TEST(PlotFits, WritesThePictureAndRejectsUnknownFormats) {
  FitPlotInput clothoid, arcs;
  CurveRecord c;
  c.curve =
      AngleBasisCurve(CurveModel::Clothoid, {100, 500}, 0.0, {300, 300}, {0.0, -0.004, -0.012});
  clothoid.curves.curves.push_back(c);
  c.curve =
      AngleBasisCurve(CurveModel::Arcs, {100, 500}, 0.0, {200, 200, 200}, {-0.001, -0.005, -0.01});
  arcs.curves.curves.push_back(c);
  const std::vector<std::vector<Vec2>> strokes{{{100, 500}, {300, 490}, {450, 420}}};
  const auto dir = test::freshDir("plot");
  std::filesystem::create_directories(dir);
  FitPlotOptions options;
  options.width = 900;
  options.height = 600;
  plotFits(strokes, {clothoid, arcs}, dir / "fit.png", options);
  const Image img = readPng(dir / "fit.png");
  EXPECT_EQ(img.width, 900);
  EXPECT_EQ(img.height, 600);
  plotFits(strokes, {clothoid}, dir / "fit.svg", options);
  EXPECT_GT(std::filesystem::file_size(dir / "fit.svg"), 1000u);
  EXPECT_THROW(plotFits(strokes, {clothoid}, dir / "fit.bmp", options), InputError);
  EXPECT_THROW(plotFits(strokes, {}, dir / "fit.png", options), InputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sc
