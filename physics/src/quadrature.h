#pragma once
// Internal: Gauss-Legendre rules on [0, 1] (the nodes and weights of the geometry library's
// table, gauss_legendre.h) and their spectral integration matrices.
#include <vector>

#include <Eigen/Core>

#include "superclothoid/geometry/gauss_legendre.h"

namespace sc::physics::detail {
using namespace sc::geometry;

struct GaussRule {
  int points = 0;
  std::vector<double> nodes;    // x_g in (0, 1), ascending
  std::vector<double> weights;  // sum to 1
  // partial(g, k) = int_0^{x_g} L_k(x) dx, L_k the Lagrange basis on the nodes: applied to
  // samples of f it gives int_0^{x_g} f, exact for polynomials of degree < points.
  Eigen::MatrixXd partial;
};

constexpr int kMaxGaussPoints = kMaxGaussLegendrePoints;
// points in 1..kMaxGaussPoints; built once, thread-safe.
const GaussRule& gaussRule(int points);

}  // namespace sc::physics::detail
