#pragma once
// JSON pieces shared by the scene and trajectory files (both carry obstacles).

#include <string>

#include <nlohmann/json.hpp>

#include "superclothoid/geometry/json_view.h"
#include "superclothoid/geometry/obstacle.h"

namespace sc::io::detail {
using namespace sc::geometry;

// {"type": "halfplane", "point", "normal"} | {"type": "segment", "a", "b"} |
// {"type": "circle", "center", "radius"}, each with "friction" (default 0.5).
Obstacle parseObstacle(const JsonView& view);
nlohmann::json obstacleToJson(const Obstacle& obstacle);
// The optional "friction" of an obstacle or the ground: mu >= 0, default 0.5.
double frictionOf(const JsonView& view);
// "#rrggbb" or "#rrggbbaa".
bool isColour(const std::string& colour);
// A non-zero [x, y], normalized.
Vec2 unitNormalOf(const JsonView& view);

}  // namespace sc::io::detail
