#pragma once
// Sketches: the input of the pipeline (docs/FORMATS.md, Sketches). A sketch is a canvas and a list
// of strokes, each a polyline in input units (pixels) with y pointing down, as in SVG.
//
//   JSON: {"width": W, "height": H, "strokes": [{"points": [[x, y], ...], "name", "closed",
//          "color": "#rrggbb", "width": px}]}
//   SVG:  path (M L H V C S Q T A Z, absolute and relative), polyline, polygon, line, rect,
//         circle, ellipse, nested g, transform (matrix, translate, scale, rotate, skewX,
//         skewY), the canvas from viewBox / width / height. Curved commands are flattened to
//         within 0.1 px.
//
// Errors are sc::InputError naming the file and the JSON path or SVG element and attribute.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "superclothoid/geometry/json_view.h"
#include "superclothoid/geometry/types.h"

namespace sc::fitting {
using namespace sc::geometry;

struct SketchStroke {
  std::string name;
  std::vector<Vec2> points;          // input units, y down
  bool closed = false;               // drawn closed (SVG Z, polygon, JSON "closed": true)
  std::optional<std::string> color;  // "#rrggbb"
  std::optional<double> width;       // stroke width, input units
};

struct Sketch {
  double width = 0.0;  // canvas size, input units (0 when unknown)
  double height = 0.0;
  std::vector<SketchStroke> strokes;
};

// Largest distance of a flattened SVG curve from the exact curve (input units).
constexpr double kSvgFlatteningTolerance = 0.1;

// Dispatch on the extension: .json or .svg (case-insensitive); anything else is an error.
Sketch readSketch(const std::filesystem::path& file);
Sketch parseSketchJson(const JsonView& root);
// `source` names the file in errors.
Sketch parseSvg(const std::string& text, const std::string& source = "<svg>");

// Write a sketch as JSON (the format parseSketchJson reads).
std::string sketchToJson(const Sketch& sketch);

}  // namespace sc::fitting
