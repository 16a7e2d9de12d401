#pragma once
// The drawn elements of a drawing that are not simulated rods: static shapes and text, and
// shapes that ride rigidly on a rod (docs/DESIGN.md, 9). Plain data shared by the scene
// (physics carries it untouched, io reads and writes it) and the renderer.

#include <optional>
#include <string>
#include <vector>

#include "superclothoid/geometry/paint.h"
#include "superclothoid/geometry/types.h"

namespace sc::geometry {

// A drawn polyline of a shape, world metres.
struct ShapePath {
  std::vector<Vec2> points;
  bool closed = false;
};

// Text drawn as it is.
struct ShapeText {
  std::string text;
  Vec2 position;           // baseline anchor, world metres
  double angle = 0.0;      // baseline rotation, rad, counter-clockwise in the world (y up)
  double fontSize = 16.0;  // canvas px at the trajectory's pixels_per_meter
  std::string fontFamily = "sans-serif";
  bool bold = false, italic = false;
  std::string anchor = "start";  // "start" | "middle" | "end"
};

// A drawn element that is not simulated: static (drawn where it is in every frame) or
// attached to a rod (moves rigidly with the rod's frame at abscissa s: the point and the
// tangent angle of the rod there in frame 0 are `anchor` and `angle`; in frame k the shape
// is rotated by angle_k - angle and translated so that `anchor` goes to the rod's point).
struct Shape {
  std::string id;  // the SVG id
  std::vector<ShapePath> paths;
  std::optional<ShapeText> text;
  Paint paint;
  int order = 0;  // z order with the rods'
  struct Attachment {
    std::string rod;     // rod name
    double s = 0.0;      // m from the rod's start
    Vec2 anchor;         // world metres, the rod's point at s in the drawn pose
    double angle = 0.0;  // rad, the rod's tangent angle at s in the drawn pose
  };
  std::optional<Attachment> attachment;  // std::nullopt: static
};

}  // namespace sc::geometry
