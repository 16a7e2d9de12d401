#include "quadrature.h"

#include <array>
#include <stdexcept>

#include "superclothoid/geometry/gauss_legendre.h"

namespace sc::physics::detail {
using namespace sc::geometry;
namespace {

// Legendre P_0..P_{n} at y (three-term recurrence).
void legendre(int n, double y, std::vector<double>& p) {
  p.assign(static_cast<std::size_t>(n) + 1, 0.0);
  p[0] = 1.0;
  if (n >= 1) p[1] = y;
  for (int k = 1; k < n; ++k) p[k + 1] = ((2.0 * k + 1.0) * y * p[k] - k * p[k - 1]) / (k + 1.0);
}

GaussRule build(int n) {
  GaussRule rule;
  rule.points = n;
  const GaussLegendreRule table = gaussLegendre(n);
  rule.nodes.assign(table.nodes.begin(), table.nodes.end());
  rule.weights.assign(table.weights.begin(), table.weights.end());
  std::vector<double> p;
  // partial = W Vinv with V_gk = P_k(y_g), Vinv_kg = (2k+1) w_g P_k(y_g) (discrete
  // orthogonality, exact for k < n), W_gk = int_0^{x_g} P_k(2x-1) dx.
  Eigen::MatrixXd W(n, n), Vinv(n, n);
  for (int g = 0; g < n; ++g) {
    const double y = 2.0 * rule.nodes[g] - 1.0;
    legendre(n, y, p);
    for (int k = 0; k < n; ++k) {
      Vinv(k, g) = (2.0 * k + 1.0) * rule.weights[g] * p[k];
      W(g, k) = k == 0 ? rule.nodes[g] : (p[k + 1] - p[k - 1]) / (2.0 * (2.0 * k + 1.0));
    }
  }
  rule.partial = W * Vinv;
  return rule;
}

}  // namespace

const GaussRule& gaussRule(int points) {
  static const std::array<GaussRule, kMaxGaussPoints> rules = [] {
    std::array<GaussRule, kMaxGaussPoints> r;
    for (int n = 1; n <= kMaxGaussPoints; ++n) r[n - 1] = build(n);
    return r;
  }();
  if (points < 1 || points > kMaxGaussPoints)
    throw std::invalid_argument("Gauss-Legendre rule needs 1..16 points");
  return rules[points - 1];
}

}  // namespace sc::physics::detail
