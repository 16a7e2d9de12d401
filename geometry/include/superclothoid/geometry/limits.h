#pragma once
// The documented limits of the project (docs/DESIGN.md, 12 Errors and failures): every input
// is checked against them before any work starts, and a value past one is an InputError
// naming the file, the place in it, the key and the limit. One namespace of constexpr values;
// each name is prefixed by the area that checks it (kGeometry..., kFitting..., and later
// kPhysics..., kPipeline..., kRender...). Units are those of the value checked: input units
// (pixels for a sketch, metres for a scene) and radians.

#include <cstddef>

namespace sc::limits {

// ---- geometry: the angle-basis curve (checkCurveLimits in curve.h; docs/DESIGN.md, 3) ----

// Largest |x|, |y| of a curve's origin r0 (input units). Far beyond any drawing or scene, and
// small enough that positions (|r0| + L <= 2e12) keep 1e-4 absolute resolution in double.
constexpr double kGeometryMaxCoordinate = 1e12;
// Largest total length of a curve (input units), for the same reason.
constexpr double kGeometryMaxCurveLength = 1e12;
// Shortest element relative to its curve's length: the node abscissae then differ by at least
// 1e-12 L, 4500 times the rounding of an abscissa (2.2e-16 L), so every element is resolved
// and its curvature slope (k_j - k_{j-1}) / l_j stays finite.
constexpr double kGeometryMinRelativeElementLength = 1e-12;
// Largest |theta| at every node (theta0, the end angle, and every node angle between; radians).
// An angle is meaningful to its rounding, |theta| * 1.1e-16: at 1e6 rad that is 1.2e-10 rad
// (a position error of 1.2e-10 of the length), while theta0 = 1e17 has a rounding of 16 rad
// (no angle at all). 1e6 rad leaves room for a rod that spins for a long simulation.
constexpr double kGeometryMaxAngle = 1e6;
// Largest total turning of one element, int |kappa| ds over it (radians; 20.4 turns). A drawn
// stroke or a rod element comes nowhere near it (a fitted spiral turns about once per
// element); up to it the position Jacobian's Gauss-Legendre quadrature (at most 0.5 rad per
// interval, 256 intervals per element: curve.cpp) is exact to rounding, so every evaluation of
// a valid curve is accurate and takes bounded time. (The bounding box takes bounded time for
// any turning: docs/DESIGN.md, 3.)
constexpr double kGeometryMaxElementTurning = 128.0;

// ---- fitting (docs/DESIGN.md, 8; checkSketchLimits in sketch.h) ----

// Largest |x|, |y| of a sketch point (page px; 1e7 px is 2.6 km at 96 px per inch). The fit
// drops points closer than 1e-9 of the stroke's magnitude as repeats: within the limit that is
// at most 0.01 px, a tenth of the SVG flattening tolerance, so no detail of the drawing is lost
// (a single point at 1e308 made every other point a repeat and the stroke vanished).
constexpr double kFittingMaxCoordinate = 1e7;

// Most points of one stroke. The fit is near-linear in the points (a 1e6-point SVG path is read
// and fitted in about 4 s: docs/PERFORMANCE.md); 1e7 points (160 MB per copy of the points,
// ~40 s) is far beyond a drawing (a dense pen stroke has a few thousand points).
constexpr std::size_t kFittingMaxPointsPerStroke = 10'000'000;

}  // namespace sc::limits
