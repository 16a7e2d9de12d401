#pragma once
// Fitting a polyline stroke with a G2 piecewise clothoid (or a G1 arc spline, or a polyline)
// by nonlinear least squares (docs/DESIGN.md, Fitting; after Baran, Lehtinen and Popovic,
// "Sketching Clothoid Splines Using Shortest Paths", Eurographics 2010, whose pipeline --
// clean, split at corners, segment the curvature profile, optimize -- this follows, with
// Levenberg-Marquardt (Ceres' TinySolver) in place of their linearized solve).
//
//   sc::FitOptions options;               // clothoids, 1 px tolerance
//   options.tolerance = 0.5;
//   sc::StrokeFit fit = sc::fitStroke(points, options);
//   if (fit.status == sc::FitStatus::Skipped) ... fit.message says why
//   for (const sc::CurveRecord& piece : fit.pieces) ... piece.curve is an AngleBasisCurve
//
// Every curve is in the input's own units and axes (pixels, y down for SVG sketches).

#include <optional>
#include <string>
#include <vector>

#include "superclothoid/fitting/sketch.h"
#include "superclothoid/geometry/curve.h"
#include "superclothoid/geometry/curves_file.h"

namespace sc::fitting {
using namespace sc::geometry;

struct FitOptions {
  CurveModel model = CurveModel::Clothoid;
  // Target RMS distance of the input points to the fitted curve (input units, > 0). Model
  // selection returns the fewest segments that meet max(tolerance, noiseFactor * noise).
  double tolerance = 1.0;
  // Force the number of segments of every piece (0: choose by model selection).
  int segments = 0;
  // Largest number of segments model selection tries per piece (>= 1).
  int maxSegments = 24;
  // A vertex where the polyline turns by more than this (degrees, in (0, 180]) within a short
  // window is a corner: the stroke is split there into pieces that record the corner.
  double cornerAngleDegrees = 60.0;
  bool detectCorners = true;
  // A stroke whose ends are closer than this (input units, >= 0) is closed and fitted
  // periodically (seam continuous in position, angle and, for clothoids, curvature). Strokes
  // marked closed in the sketch are closed regardless.
  double closedThreshold = 2.0;
  // Never fit below noiseFactor times the noise level estimated from the stroke (>= 0; 0
  // disables the noise floor).
  double noiseFactor = 1.25;
  // Points the stroke is resampled to before the least-squares fit (>= 8). The reported
  // errors are always measured on every input point and along the whole curve.
  int fitPoints = 64;
  // Levenberg-Marquardt steps per solve (>= 1).
  int maxIterations = 40;

  // Empty when valid, else a message naming the field ("tolerance must be > 0, got -1").
  std::string validate() const;
};

enum class FitStatus {
  Ok,               // every piece meets its target
  ToleranceNotMet,  // fitted, but some piece's RMS is above its target at maxSegments
  // Fitted, but some piece's RMS is above its target and the least-squares solve of its
  // fit stopped at maxIterations before converging (or found no curve it could evaluate):
  // more iterations may meet the target. The message names the piece and its RMS.
  NotConverged,
  Skipped,  // nothing fitted (fewer than 2 distinct points, NaN/Inf): see message
};
const char* fitStatusName(FitStatus status);

struct StrokeFit {
  FitStatus status = FitStatus::Ok;
  std::string message;              // why it was skipped, missed the tolerance or did not converge
  std::vector<CurveRecord> pieces;  // joinedTo is relative to this vector (piece index)
  double noiseLevel = 0.0;          // estimated standard deviation of the input's noise
  // The errors (input units; docs/DESIGN.md, Fitting, 10). rmsError: over every input point,
  // its distance to the nearest point of its piece's curve. maxError: the Hausdorff distance
  // between the fit and the input, the larger of maxPointError (the farthest input point from
  // its curve) and maxCurveError (the farthest point of a curve, sampled every 0.1 tolerance,
  // from its piece's input polyline: a curve that passes every input point but bulges between
  // two of them shows here).
  double rmsError = 0.0;
  double maxError = 0.0;
  double maxPointError = 0.0;
  double maxCurveError = 0.0;
  int segments = 0;          // total elements over all pieces
  int solverIterations = 0;  // Levenberg-Marquardt steps summed over all solves
};

// Fit one stroke. `closed` forces a periodic fit. Throws std::invalid_argument for invalid
// options (validate them at the boundary first).
StrokeFit fitStroke(const std::vector<Vec2>& points, const FitOptions& options,
                    bool closed = false);

struct StrokeReport {
  std::string name;
  int stroke = -1;
  FitStatus status = FitStatus::Ok;
  std::string message;
  int pieces = 0;
  int segments = 0;
  double rmsError = 0.0;
  double maxError = 0.0;
  double noiseLevel = 0.0;
  double seconds = 0.0;  // wall time of fitStroke
};

struct SketchFit {
  CurvesDocument curves;              // joinedTo indexes this document's curves
  std::vector<StrokeReport> reports;  // one per input stroke
};

// Fit every stroke of a sketch; names, colours and widths carry over. Skipped strokes appear
// in the reports only.
SketchFit fitSketch(const Sketch& sketch, const FitOptions& options);

}  // namespace sc::fitting
