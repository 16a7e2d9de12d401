#pragma once
// The angle segmentation: the initial guess of a least-squares fit (spline_fit.h), from the
// polyline's tangent-angle profile alone.

#include <array>
#include <vector>

#include <Eigen/Core>

#include "superclothoid/geometry/curve.h"

namespace sc::fitting::detail {
using namespace sc::geometry;

// Segmentation of the tangent-angle profile theta(s) of `points` by dynamic programming:
// the break abscissae (polyline arc length, 0 and L included) that minimize the squared error
// of a piecewise polynomial fit of theta (degree 2 for clothoids, 1 for arcs, 0 for
// polylines) with `segments` pieces. Computes layers lazily; keep one per stroke.
class AngleSegmentation {
 public:
  AngleSegmentation(const std::vector<Vec2>& points, CurveModel model);
  int maxSegments() const;
  // The initial curve for `segments` pieces (origin at points[0]): with the breaks chosen,
  // theta0 and the coordinates fitted to the angle samples by linear least squares.
  AngleBasisCurve initialCurve(int segments);

 private:
  void extendTo(int segments);
  // Least-squares polynomial of theta on samples [i, j): coefficients in s and the cost.
  Eigen::Vector3d pieceFit(int i, int j, double* cost) const;
  CurveModel model_;
  Vec2 origin_;
  std::vector<double> s_;      // abscissae of the theta samples (segment midpoints)
  std::vector<double> theta_;  // unwrapped segment angles
  std::vector<double> knots_;  // polyline arc length at the points
  int degree_;
  int minPiece_;
  std::vector<std::array<double, 9>> prefix_;  // sums of s^k (k<=4), theta s^k (k<=2), theta^2
  std::vector<double> pieceCosts_;             // (M+1) x (M+1), row i, column j
  std::vector<std::vector<double>> cost_;      // cost_[k][j]: best k pieces on [0, j)
  std::vector<std::vector<int>> back_;
};

}  // namespace sc::fitting::detail
