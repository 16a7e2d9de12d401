#pragma once
// The limits a curve read from a file must meet (limits.h; docs/DESIGN.md, 3): coordinates,
// lengths, angles, and the turning of one element. The readers check them (parseCurve in
// curves_file.h); AngleBasisCurve's constructor does not (a solver may pass through wild
// states, and its bounding box and evaluation stay bounded there).

#include <cstddef>
#include <optional>
#include <span>
#include <string>

#include "superclothoid/geometry/clothoid.h"
#include "superclothoid/geometry/curve.h"

namespace sc::geometry {

// Total turning of an element over [0, length]: int |curvature| du (radians), the angle swept
// by the tangent, counting both directions where the curvature changes sign.
double elementTurning(const ClothoidElement& element);

// A value of a curve past one of the limits: the curves-file field that holds it ("r0",
// "theta0", "lengths", "kappa"), its index there, and what is wrong, with the value and the
// limit written readably (readableNumber).
struct CurveLimitViolation {
  std::string field;
  std::optional<std::size_t> index;
  std::string message;
};

// std::nullopt when the curve meets every limit. The counts must match (the constructor's
// validation). One pass over the elements.
std::optional<CurveLimitViolation> checkCurveLimits(CurveModel model, const Vec2& origin,
                                                    double startAngle,
                                                    std::span<const double> lengths,
                                                    std::span<const double> coordinates);

}  // namespace sc::geometry
