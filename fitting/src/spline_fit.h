#pragma once
// The least-squares spline fit of one corner-free piece, in its own normalized frame (the
// stroke's model selection in fit.cpp calls it once per segment count it tries).

#include <vector>

#include "superclothoid/geometry/curve.h"

namespace sc::fitting::detail {
using namespace sc::geometry;

// How a fit ended: with the converged optimum of its projected-feet solve, or not.
enum class SplineFitEnd {
  Converged,       // the projected-feet solve converged
  IterationLimit,  // it stopped at SplineFitSettings::maxIterations steps, curve as it was
  Hopeless,        // it was stopped early, its RMS far above stopAboveRms (model selection)
  FixedFeet,       // its curve was set aside (it looped away from the points or changed the
                   // length by more than 10%) for the fixed-feet phase's curve
  Failed,          // no solve could start, or none gave a curve: the initial curve (rms
                   // 1e300 when even it cannot be evaluated)
};

struct SplineFitResult {
  AngleBasisCurve curve;
  double rms = 0.0;  // RMS point-to-curve distance over the fitted points
  double max = 0.0;
  int iterations = 0;  // Levenberg-Marquardt steps of both phases
  SplineFitEnd end = SplineFitEnd::Converged;
  bool converged() const { return end == SplineFitEnd::Converged; }
};

struct SplineFitSettings {
  CurveModel model = CurveModel::Clothoid;
  bool closed = false;
  int maxIterations = 40;         // LM steps of the final (projected feet) solve
  int alternations = 1;           // fixed-feet solves, each followed by a re-projection
  int alternationIterations = 5;  // LM steps per fixed-feet solve (it only has to get
                                  // the curve near the points, in order)
  // Relative function tolerance: a solve ends at an accepted step that gains at most this
  // fraction of the cost. Fits that do not reach the points converge linearly along nearly
  // flat directions of the cost; 1e-5 of the cost is far below what model selection compares
  // (a few per cent: 1e-6 gave the same segments and RMS within 0.005 px on the bench
  // corpus, with 4% more steps), and zero-residual fits converge quadratically past it.
  double functionTolerance = 1e-5;
  // A solve whose RMS stays above this (normalized units; 0: never) while a step gains less
  // than 1% of the cost ends early: model selection only needs to know it misses the target.
  double stopAboveRms = 0.0;
};

// Least squares: minimize the point-to-curve distances of `points` (the first and last
// points are the curve's ends) over (r0, theta0, c, log lengths), starting from `initial`.
SplineFitResult fitSpline(const std::vector<Vec2>& points, const AngleBasisCurve& initial,
                          const SplineFitSettings& settings);

}  // namespace sc::fitting::detail
