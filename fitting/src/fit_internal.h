#pragma once
// Internals of the fitter, exposed to the tests (tests/fitting) but not part of the API.

#include <array>
#include <vector>

#include <Eigen/Core>

#include "superclothoid/geometry/curve.h"

namespace sc::fit_detail {

// ---- pre-processing (preprocess.cpp) --------------------------------------------------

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
// a tight smooth bend is not), and the vertex stands more than 4 `noise` off the chord. Ends
// excluded for open strokes. Non-maximum suppressed. (Offset threshold: 5 noise.)
std::vector<int> detectCorners(const std::vector<Vec2>& points, double window, double angle,
                               bool closed, double noise = 0.0);

// ---- the least-squares spline fit (spline_fit.cpp) ------------------------------------

struct SplineFitResult {
  AngleBasisCurve curve;
  double rms = 0.0;  // RMS point-to-curve distance over the fitted points
  double max = 0.0;
  int iterations = 0;
  bool converged = true;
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

// Segmentation of the tangent-angle profile theta(s) of `points` by dynamic programming:
// the break abscissae (polyline arc length, 0 and L included) that minimize the squared error
// of a piecewise polynomial fit of theta (degree 2 for clothoids, 1 for arcs, 0 for
// polylines) with `segments` pieces. Computes layers lazily; keep one per stroke.
class AngleSegmentation {
 public:
  AngleSegmentation(const std::vector<Vec2>& points, CurveModel model);
  int maxSegments() const;
  // The initial curve for `segments` pieces (origin at points[0]).
  AngleBasisCurve initialCurve(int segments);

 private:
  void extendTo(int segments);
  // Least-squares polynomial of theta on samples [i, j): coefficients in s and the cost.
  Eigen::Vector3d pieceFit(int i, int j, double* cost) const;
  double pieceCost(int i, int j) const { return pieceCosts_[static_cast<std::size_t>(i) * (s_.size() + 1) + j]; }
  CurveModel model_;
  Vec2 origin_;
  std::vector<double> s_;      // abscissae of the theta samples (segment midpoints)
  std::vector<double> theta_;  // unwrapped segment angles
  std::vector<double> knots_;  // polyline arc length at the points
  int degree_;
  int minPiece_;
  std::vector<std::array<double, 9>> prefix_;  // sums of s^k (k<=4), theta s^k (k<=2), theta^2
  std::vector<double> pieceCosts_;             // (M+1) x (M+1), row i, column j
  std::vector<std::vector<double>> cost_;            // cost_[k][j]: best k pieces on [0, j)
  std::vector<std::vector<int>> back_;
};

// Least squares: minimize the point-to-curve distances of `points` (the first and last
// points are the curve's ends) over (r0, theta0, c, log lengths), starting from `initial`.
SplineFitResult fitSpline(const std::vector<Vec2>& points, const AngleBasisCurve& initial,
                          const SplineFitSettings& settings);

// Distance of every point to the curve (foot by Newton from the polyline parameter), for
// the reported errors; `closed` lets feet wrap around.
std::vector<double> pointDistances(const AngleBasisCurve& curve, const std::vector<Vec2>& points);

// Residuals and their Jacobian for the given feet, exposed for the Jacobian tests: for each
// point two rows; p = (x0, y0, theta0, c, log l). Returns false for an invalid curve.
struct SplineEvaluation {
  Eigen::VectorXd residuals;
  Eigen::MatrixXd jacobian;  // rows = residuals, columns = parameters
};
Eigen::VectorXd packParameters(const AngleBasisCurve& curve, bool closed);
AngleBasisCurve unpackParameters(const Eigen::Ref<const Eigen::VectorXd>& p, CurveModel model, bool closed,
                                 std::size_t elements);
// The lengths and coordinates of p (unpackParameters without the curve), into reused vectors.
void unpackShape(const Eigen::Ref<const Eigen::VectorXd>& p, CurveModel model, bool closed,
                 std::size_t elements, std::vector<double>& lengths, std::vector<double>& coords);
// Jacobian of r(s) with respect to p at the foot described by (element, local u), computed by
// the moments of the tangent (the geometry library's positionJacobian, specialized so that all
// points share one pass). atEnd: the point is the curve's end (moves with the last length).
Eigen::Matrix<double, 2, Eigen::Dynamic> footJacobian(const AngleBasisCurve& curve, bool closed,
                                                      std::size_t element, double u, bool atEnd);

}  // namespace sc::fit_detail
