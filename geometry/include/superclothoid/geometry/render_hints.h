#pragma once
// Drawing hints a scene carries to its frames: a background picture and style overrides by
// name. Physics passes them through untouched; the renderer reads them (RenderStyle).

#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "superclothoid/geometry/shape.h"
#include "superclothoid/geometry/types.h"

namespace sc::geometry {

// A style value: a number (px, px^2) or a string (a colour "#rrggbb").
using StyleValue = std::variant<double, std::string>;

// A photograph whose traced parts move with their rods (docs/DESIGN.md, 10, photographs with
// moving parts; docs/FORMATS.md, render.photo): the files and the parts, as a scene or
// trajectory names them. The renderer's in-memory form, with the pictures decoded, is
// render::PhotoLayer.
struct PhotoHint {
  // The photo and the optional clean plate (the scene without the parts, the photo's size):
  // PNG or JPEG files as the file names them (relative paths: to the folder of the file that
  // carries them).
  std::string image;
  std::optional<std::string> cleanPlate;
  Vec2 min{0.0, 0.0}, max{0.0, 0.0};  // scene px (y down): the photo's rectangle
  struct Part {
    std::string rod;     // the rod that moves it
    double width = 4.0;  // scene px: the painted width (alpha 1 within)
  };
  std::vector<Part> parts;
  double falloff = 3.0;  // photo px: the smooth fall-off beyond the width (at least)
};

struct RenderHints {
  // The picture file as the scene names it (relative paths are resolved by the reader of the
  // file that carries it: the trajectory's folder).
  std::optional<std::string> background;
  // "background_color", "ground_color", "obstacle_color": "#rrggbb";
  // "rod_width", "segment_width": px; "comb_scale": px^2.
  std::map<std::string, StyleValue> style;
  // A drawing's static and attached shapes and text (in world metres), and its page colour.
  std::vector<Shape> shapes;
  std::optional<std::string> pageColor;  // "#rrggbb"
  std::optional<PhotoHint> photo;        // a photograph with traced parts
};

}  // namespace sc::geometry
