#pragma once
// Drawing hints a scene carries to its frames: a background picture and style overrides by
// name. Physics passes them through untouched; the renderer reads them (RenderStyle).

#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "superclothoid/geometry/shape.h"

namespace sc::geometry {

// A style value: a number (px, px^2) or a string (a colour "#rrggbb").
using StyleValue = std::variant<double, std::string>;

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
};

}  // namespace sc::geometry
