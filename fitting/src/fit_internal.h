#pragma once
// Internals of the fitter, exposed to the tests (tests/fitting) but not part of the API: the
// pre-processing of a stroke (preprocess.cpp). The least-squares fit has its own headers, one
// per part: spline_fit.h (the fit of one piece), angle_segmentation.h (its initial guess),
// spline_cost.h (its residuals), levenberg_marquardt.h (the solver), curve_jacobian.h,
// foot_projection.h and tangent_sweep.h.

#include <vector>

#include "superclothoid/geometry/curve.h"

namespace sc::fitting::detail {
using namespace sc::geometry;

// Drop points within `minSpacing` of the previous kept point (the last point is kept and
// replaces its predecessor if they are too close).
std::vector<Vec2> dropRepeatedPoints(const std::vector<Vec2>& points, double minSpacing);
std::vector<double> cumulativeLength(const std::vector<Vec2>& points);
// `count` points uniform in polyline arc length; an input point within a quarter spacing of
// a target is taken as is (dense strokes keep their own points, sparse ones are interpolated).
std::vector<Vec2> resample(const std::vector<Vec2>& points, int count);
// Standard deviation of the noise of a polyline: the normal component of third differences
// (variance 20 sigma^2 for i.i.d. noise, blind to constant curvature), robust by the median.
double estimateNoise(const std::vector<Vec2>& points);
// Indices of corner vertices: the turn between the chords of length `window` before and after
// exceeds `angle`, and stays above 0.8 `angle` with a third of the window (a corner is sharp;
// a tight smooth bend is not), and the vertex stands more than 5 `noise` off the chord (more
// than the noise could push it). Ends excluded for open strokes. Non-maximum suppressed.
// With straightLegs > 0 the chords from the vertex to both window ends must also be at least
// straightLegs times the window: legs that are straight at this scale, not noise that makes the
// polyline longer than its chords.
std::vector<int> detectCorners(const std::vector<Vec2>& points, double window, double angle,
                               bool closed, double noise = 0.0, double straightLegs = 0.0);

}  // namespace sc::fitting::detail
