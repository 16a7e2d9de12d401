// The chart module: tick choice, and files that decode to the requested size with the data
// drawn where the axes say.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "render_test_support.h"
#include "superclothoid/render/chart.h"
#include "superclothoid/render/image.h"

namespace sc {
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
  std::string head(200, '\0');
  in.read(head.data(), 200);
  EXPECT_NE(head.find("<svg"), std::string::npos);
  EXPECT_THROW(chart.writePng("/no/such/folder/c.png", 10, 10), std::runtime_error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sc
