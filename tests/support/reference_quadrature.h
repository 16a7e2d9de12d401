#pragma once
// Long-double Gauss-Legendre quadrature: the independent reference of the tests of the Fresnel
// integrals, clothoid elements, the fitter's tangent sweep and the Gauss-Legendre table.
// Nodes and weights are computed at start-up by Newton's method on the Legendre polynomial
// (long double), so the reference shares no code or constants with the library.

#include <cmath>
#include <complex>
#include <functional>
#include <vector>

namespace sc::test {

struct GaussRule {
  std::vector<long double> nodes;    // on [0, 1]
  std::vector<long double> weights;  // sum 1
};

inline GaussRule gaussLegendre(int n) {
  GaussRule rule;
  const long double pi = 3.141592653589793238462643383279502884L;
  for (int i = 0; i < n; ++i) {
    long double x = std::cos(pi * (i + 0.75L) / (n + 0.5L));
    long double dp = 0;
    for (int it = 0; it < 100; ++it) {
      long double p0 = 1, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const long double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1);
      const long double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-21L) break;
    }
    {
      long double p0 = 1, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const long double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1);
    }
    rule.nodes.push_back((1 - x) / 2);
    rule.weights.push_back(1 / ((1 - x * x) * dp * dp));  // 2/((1-x^2)p'^2) / 2
  }
  return rule;
}

// int_lo^hi f(t) dt over `panels` equal panels with a 20-point rule.
inline std::complex<long double> integrate(
    const std::function<std::complex<long double>(long double)>& f, long double lo, long double hi,
    long panels) {
  static const GaussRule rule = gaussLegendre(20);
  std::complex<long double> sum = 0;
  const long double h = (hi - lo) / panels;
  for (long p = 0; p < panels; ++p) {
    std::complex<long double> panel = 0;
    for (std::size_t g = 0; g < rule.nodes.size(); ++g)
      panel += rule.weights[g] * f(lo + (p + rule.nodes[g]) * h);
    sum += panel * h;
  }
  return sum;
}

}  // namespace sc::test
