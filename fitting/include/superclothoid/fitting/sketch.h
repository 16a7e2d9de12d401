#pragma once
// Sketches: the input of the pipeline (docs/FORMATS.md, Sketches). A sketch is a canvas and a list
// of strokes, each a polyline in input units (pixels) with y pointing down, as in SVG.
//
//   JSON: {"width": W, "height": H, "strokes": [{"points": [[x, y], ...], "name", "closed",
//          "color": "#rrggbb", "width": px}]}
//   SVG:  path (M L H V C S Q T A Z, absolute and relative), polyline, polygon, line, rect,
//         circle, ellipse, text, image (a photograph: SketchImage), use, nested g, transform (matrix, translate, scale, rotate,
//         skewX, skewY), presentation attributes and style (Paint), data-role, Inkscape
//         layers, the page from viewBox / width / height (any CSS unit) and its colour.
//         Everything is converted to rendered-page pixels (CSS px, 96 per inch): a page
//         saved in mm and the same page saved in px read the same. Curved commands are
//         flattened to within 0.1 px. Hidden elements (display:none, visibility:hidden,
//         zero opacity, nothing to paint, hidden layers) are left out and listed in
//         Sketch::hidden.
//
// Errors are sc::InputError naming the file and the JSON path or SVG element and attribute.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "superclothoid/geometry/json_view.h"
#include "superclothoid/geometry/paint.h"
#include "superclothoid/geometry/types.h"

namespace sc::fitting {
using namespace sc::geometry;

// Where a drawn element comes from, for messages a person understands: "path 'stem'
// (line 12)". Empty / 0 for JSON sketches.
struct SketchOrigin {
  std::string element;  // the SVG id, or tag + ordinal ("path3") when it has none
  std::string tag;      // "path", "circle", ...
  int line = 0;         // 1-based source line of the element, 0 when unknown
  std::string layer;    // inkscape:label of the enclosing layer, "" when none
  // "path 'stem' (line 12)", or the stroke name for JSON sketches.
  std::string describe() const;
};

// One polyline of a drawing. An SVG element with several subpaths gives one stroke per
// subpath, all with the same origin.element (and `subpath` counting from 0).
struct SketchStroke {
  std::string name;                  // unique in the sketch: the id ("petal-1"), "id.1" for
                                     // its second subpath, tag + ordinal without an id
  std::vector<Vec2> points;          // page px, y down
  bool closed = false;               // drawn closed (SVG Z, polygon, JSON "closed": true)
  std::optional<std::string> color;  // "#rrggbb": the stroke colour (paint.stroke)
  std::optional<double> width;       // stroke width, page px (paint.strokeWidth)
  Paint paint;                       // the whole look (JSON sketches: stroke colour and width)
  std::optional<std::string> role;   // data-role of the element or its nearest group
  SketchOrigin origin;
  int subpath = 0;
  int order = 0;  // document order of the element (z order: later is drawn on top)
};

// A text element: drawn as it is, never simulated.
struct SketchText {
  std::string text;        // the characters, tspans joined
  Vec2 position;           // anchor point of the first line's baseline, page px (after transform)
  double angle = 0.0;      // rotation of the baseline, rad, y down (clockwise on the page)
  double fontSize = 16.0;  // page px
  std::string fontFamily = "sans-serif";
  bool bold = false, italic = false;
  std::string anchor = "start";  // "start" | "middle" | "end"
  Paint paint;                   // fill is the glyph colour
  std::optional<std::string> role;
  SketchOrigin origin;
  int order = 0;
};

// An <image> of an SVG sketch: a photograph under the strokes traced over it (docs/DESIGN.md, 9,
// a drawing with a photograph). The picture itself is not read here (the pipeline resolves and decodes it).
struct SketchImage {
  std::string href;                 // as written: a file name (relative to the SVG) or a data: URI
  Vec2 min{0.0, 0.0};               // page px: the viewport the picture is placed in (x, y, width,
  Vec2 max{0.0, 0.0};               // height after the transforms; axis-aligned)
  bool keepAspect = true;           // preserveAspectRatio is not "none": fitted inside, centred
  std::optional<std::string> role;  // data-role, e.g. "clean-plate"
  SketchOrigin origin;
  int order = 0;
};

struct Sketch {
  double width = 0.0;  // page size, rendered px (0 when unknown)
  double height = 0.0;
  double pixelsPerUnit = 1.0;            // rendered px per user unit of the file
  std::optional<std::string> pageColor;  // "#rrggbb" (Inkscape's pagecolor), when given
  std::vector<SketchStroke> strokes;
  std::vector<SketchText> texts;
  std::vector<SketchImage> images;  // photographs, in document order
  std::vector<std::string>
      hidden;  // one line per left-out element: "path 'x' (line 9): display:none"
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
