#pragma once
// Synthetic strokes with a known truth: G2 clothoid splines built with sc::AngleBasisCurve,
// sampled uniformly in arc length, optionally with Gaussian noise. Seeded.
#include <cmath>
#include <random>
#include <vector>

#include "superclothoid/geometry/curve.h"

namespace sc::test {
using namespace sc::geometry;

struct SyntheticStroke {
  AngleBasisCurve truth;
  std::vector<Vec2> points;
};

// `segments` elements, total length `length` (px), nodal curvatures uniform in
// [-maxTurn, maxTurn] / length, element lengths uniform in [0.6, 1.4] * length / segments.
inline AngleBasisCurve randomClothoidSpline(std::mt19937& rng, int segments, double length,
                                            double maxTurn = 5.0) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> lengths(static_cast<std::size_t>(segments));
  double sum = 0.0;
  for (double& l : lengths) sum += (l = 0.6 + 0.8 * unit(rng));
  for (double& l : lengths) l *= length / sum;
  std::vector<double> kappa(static_cast<std::size_t>(segments) + 1);
  // Alternate signs so that neighbouring elements are clearly different (a distinct truth).
  for (std::size_t j = 0; j < kappa.size(); ++j)
    kappa[j] = (j % 2 == 0 ? 1.0 : -1.0) * (0.3 + 0.7 * unit(rng)) * maxTurn / length;
  const double theta0 = 2.0 * M_PI * unit(rng);
  return AngleBasisCurve(CurveModel::Clothoid, Vec2(400.0, 300.0), theta0, lengths, kappa);
}

inline std::vector<Vec2> addNoise(std::vector<Vec2> points, double sigma, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, sigma);
  for (Vec2& p : points) p += Vec2(noise(rng), noise(rng));
  return points;
}

}  // namespace sc::test
