#pragma once
// A small chart module on Cairo: axes with linear or log scales, ticks, a legend, lines,
// markers and heat-map cells (stability maps); written as PNG or SVG, or drawn into a
// rectangle of a larger picture.
//
//   Chart chart;
//   chart.title = "error vs N"; chart.x.label = "N"; chart.y.scale = AxisScale::Log;
//   chart.addLine("super-clothoid", xs, ys);
//   chart.writePng("error.png", 800, 500);

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "superclothoid/render/frame_renderer.h"

typedef struct _cairo cairo_t;

namespace sc::render {
using namespace sc::geometry;

enum class AxisScale { Linear, Log };

struct Axis {
  std::string label;
  AxisScale scale = AxisScale::Linear;
  std::optional<double> min, max;  // data range; unset = from the data (padded)
  bool inverted = false;           // larger values down (y) or left (x), e.g. image rows
};

enum class MarkerShape { None, Circle, Square, Triangle, Cross };

struct Series {
  std::string name;  // shown in the legend when not empty
  std::vector<double> x, y;
  Rgba color;
  double lineWidth = 1.5;  // px; 0 = no line
  MarkerShape marker = MarkerShape::None;
  double markerSize = 5.0;  // px
  bool dashed = false;
  bool step = false;  // draw as a staircase: y[i] held on [x[i], x[i+1])
};

struct HeatCell {
  double x0, x1, y0, y1;  // data coordinates of the cell
  double value;           // mapped through the colour scale
};

class Chart {
 public:
  std::string title;
  Axis x, y;
  bool equalAspect = false;  // one data unit is as long on both axes (drawings)
  bool legend = true;
  bool grid = true;
  std::vector<Series> series;
  std::vector<HeatCell> cells;
  double cellMin = 0.0, cellMax = 1.0;  // value range of the heat-map colour scale
  std::string cellLabel;                // colour-bar label (no bar when cells are empty)

  // Adds a series with the next palette colour; returns it for styling.
  Series& addLine(std::string name, std::vector<double> xs, std::vector<double> ys);
  Series& addMarkers(std::string name, std::vector<double> xs, std::vector<double> ys,
                     MarkerShape shape = MarkerShape::Circle);
  void addCell(double x0, double x1, double y0, double y1, double value);

  // Draws into the rectangle (left, top, width, height) of a Cairo context.
  void draw(cairo_t* cr, double left, double top, double width, double height) const;
  // Throws std::runtime_error naming the file when it cannot be written.
  void writePng(const std::filesystem::path& file, int width, int height) const;
  void writeSvg(const std::filesystem::path& file, int width, int height) const;

  // The palette colour i (cycles), and a heat-map colour for t in [0, 1] (viridis-like).
  static Rgba paletteColor(std::size_t i);
  static Rgba heatColor(double t);
  // "Nice" tick positions for [lo, hi] (linear: 1-2-5 steps; log: powers of ten).
  static std::vector<double> ticks(double lo, double hi, AxisScale scale, int target = 6);
};

}  // namespace sc::render
