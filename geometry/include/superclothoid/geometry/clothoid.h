#pragma once
// One clothoid element: curvature linear in arc length. Arcs (slope 0) and straight
// segments (curvature and slope 0) are exact special cases of the same evaluation.

#include "superclothoid/geometry/types.h"

namespace sc::geometry {

struct ClothoidElement {
  Vec2 start{0.0, 0.0};         // position at u = 0 (curve units)
  double startAngle = 0.0;      // tangent angle at u = 0 (radians, counter-clockwise)
  double curvature = 0.0;       // curvature at u = 0 (1 / curve units)
  double curvatureSlope = 0.0;  // d curvature / du (1 / curve units^2)
  double length = 0.0;          // element length (curve units), >= 0

  // theta(u) = startAngle + curvature u + curvatureSlope u^2 / 2.
  double angle(double u) const { return startAngle + u * (curvature + 0.5 * curvatureSlope * u); }
  double curvatureAt(double u) const { return curvature + curvatureSlope * u; }
  Vec2 tangent(double u) const { return unitVector(angle(u)); }
  // Exact position at local abscissa u (any real u; usually [0, length]).
  Vec2 position(double u) const;
  Vec2 end() const { return position(length); }
  double endAngle() const { return angle(length); }
};

}  // namespace sc::geometry
