#pragma once
// Conversion of an angle-basis curve to cubic Bezier segments (for Cairo paths and SVG).

#include <vector>

#include "superclothoid/geometry/curve.h"

namespace sc::geometry {

struct CubicBezier {
  Vec2 p0, p1, p2, p3;
  Vec2 at(double t) const {
    const double u = 1.0 - t;
    return u * u * u * p0 + 3.0 * u * u * t * p1 + 3.0 * u * t * t * p2 + t * t * t * p3;
  }
};

// Cubic Hermite pieces that follow the curve's tangents at their ends, split until every
// piece stays within `tolerance` (curve units, > 0) of the curve: the distance from the cubic
// to the curve, checked at 32 parameters per piece against the nearest curve point, is <=
// tolerance. Pieces are consecutive (p3 of one is p0 of the next) except that polyline joints
// are corners. Throws std::invalid_argument for tolerance <= 0.
std::vector<CubicBezier> toCubicBeziers(const AngleBasisCurve& curve, double tolerance);

}  // namespace sc::geometry
