#pragma once
// Rods shared by the physics, contact and inverse-statics tests: a generic curved shape, the
// straight rod, a free left end.
#include <cmath>
#include <vector>

#include "superclothoid/physics/rod.h"

namespace sc::test {
using namespace sc::geometry;
using namespace sc::physics;

// A curved rod of N elements, length L, with varied curvatures (a generic configuration).
inline AngleBasisCurve curvedShape(RodModel model, std::size_t N, double L = 1.0,
                                   double bend = 1.0) {
  std::vector<double> lengths(N);
  double total = 0.0;
  for (std::size_t e = 0; e < N; ++e) {
    lengths[e] = 1.0 + 0.3 * std::sin(1.7 * static_cast<double>(e) + 0.4);
    total += lengths[e];
  }
  for (double& l : lengths) l *= L / total;
  const CurveModel cm = toCurveModel(model);
  std::vector<double> c(sc::geometry::coordinateCount(cm, N));
  for (std::size_t j = 0; j < c.size(); ++j) {
    const double x = static_cast<double>(j) / std::max<std::size_t>(1, c.size());
    c[j] = bend * (1.5 * std::cos(3.0 * x + 0.2) - 0.4);
    if (model == RodModel::RigidChain) c[j] = bend * 0.3 * std::cos(2.0 * x + 0.5);
  }
  return AngleBasisCurve(cm, Vec2(0.3, -0.2), 0.4, lengths, c);
}

// A straight rod of N equal elements, length L, from `origin` at angle theta0.
inline AngleBasisCurve straightShape(RodModel model, std::size_t N, double L, double theta0 = 0.0,
                                     Vec2 origin = Vec2(0, 0)) {
  const CurveModel cm = toCurveModel(model);
  return AngleBasisCurve(cm, origin, theta0, std::vector<double>(N, L / static_cast<double>(N)),
                         std::vector<double>(sc::geometry::coordinateCount(cm, N), 0.0));
}

// A left end free in position and angle.
inline LeftEnd freeEnd() {
  LeftEnd end;
  end.x.mode = end.y.mode = end.angle.mode = EndMode::Free;
  return end;
}

}  // namespace sc::test
