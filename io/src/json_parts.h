#pragma once
// JSON pieces shared by the scene and trajectory files (both carry obstacles).

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "superclothoid/geometry/json_view.h"
#include "superclothoid/geometry/obstacle.h"
#include "superclothoid/geometry/paint.h"
#include "superclothoid/geometry/render_hints.h"
#include "superclothoid/geometry/shape.h"

namespace sc::io::detail {
using namespace sc::geometry;

// {"type": "halfplane", "point", "normal"} | {"type": "segment", "a", "b"} |
// {"type": "circle", "center", "radius"} | {"type": "polygon", "points": [[x, y], ...]}, each
// with "friction" (default 0.5) and "visible" (drawn in the frames, default true).
Obstacle parseObstacle(const JsonView& view);
nlohmann::json obstacleToJson(const Obstacle& obstacle);
// The optional "friction" of an obstacle or the ground: mu >= 0, default 0.5.
double frictionOf(const JsonView& view);
// "#rrggbb" or "#rrggbbaa".
bool isColour(const std::string& colour);
// Paint (geometry/paint.h): {"fill": "#rrggbb" | null, "fill_opacity", "fill_rule":
// "nonzero" | "evenodd", "stroke": "#rrggbb" | null, "stroke_opacity", "stroke_width" (px),
// "cap", "join", "miter_limit", "opacity"}; every key optional (Paint's defaults).
Paint parsePaint(const JsonView& view);
// "#rrggbb" or null (none); a number in [0, 1]; a z order within +-1e9.
std::optional<std::string> optionalColour(const JsonView& view);
double unitNumber(const JsonView& view);
int orderOf(const JsonView& view);
nlohmann::json paintToJson(const Paint& paint);
// Shape (geometry/shape.h): {"id", "order", "paths": [{"points": [[x, y], ...], "closed"}],
// "text": {"text", "position", "angle", "font_size", "font_family", "bold", "italic",
// "anchor"}, "paint": {...}, "attachment": {"rod", "s", "anchor", "angle"}}. The rod name of
// an attachment is checked by the caller.
Shape parseShape(const JsonView& view);
nlohmann::json shapeToJson(const Shape& shape);
// A non-zero [x, y], normalized.
Vec2 unitNormalOf(const JsonView& view);
// "render.photo" of a scene or a trajectory (geometry::PhotoHint; docs/FORMATS.md): {"image",
// "clean_plate", "min", "max", "falloff", "parts": [{"rod", "width"}]}. Checks the keys, the
// rectangle (min < max) and the numbers; the files and the rods' names are the caller's
// (implemented in trajectory_io.cpp).
PhotoHint parsePhotoHint(const JsonView& view);
nlohmann::json photoHintToJson(const PhotoHint& hint);

}  // namespace sc::io::detail
