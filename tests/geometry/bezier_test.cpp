#include "superclothoid/geometry/bezier.h"

#include <random>

#include <gtest/gtest.h>

namespace sc {
using namespace sc::geometry;
namespace {

// Distance from p to the curve: dense sampling then Newton projection on arc length
// (independent of the converter's own check, which uses the element parametrization).
double distanceToCurve(const AngleBasisCurve& curve, const Vec2& p) {
  const int n = 2000;
  double best = 1e300, bestS = 0;
  for (int i = 0; i <= n; ++i) {
    const double s = curve.length() * i / n;
    const double d = (curve.position(s) - p).norm();
    if (d < best) best = d, bestS = s;
  }
  double s = bestS;
  for (int it = 0; it < 6; ++it) {
    s = std::clamp(s + (p - curve.position(s)).dot(curve.tangent(s)), 0.0, curve.length());
  }
  return std::min(best, (curve.position(s) - p).norm());
}

TEST(Bezier, StaysWithinToleranceAcrossASweep) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (double tol : {1.0, 0.1, 0.05, 1e-3}) {
    for (int trial = 0; trial < 4; ++trial) {
      // A sketch-sized clothoid spline (pixels): 300 px elements, curvatures up to 1/50 px.
      std::vector<double> lengths = {300, 200, 250};
      std::vector<double> kappa = {0.02 * uni(rng), 0.02 * uni(rng), 0.02 * uni(rng),
                                   0.02 * uni(rng)};
      const AngleBasisCurve curve(CurveModel::Clothoid, Vec2(100, 100), uni(rng), lengths, kappa);
      const auto beziers = toCubicBeziers(curve, tol);
      double worst = 0;
      for (std::size_t i = 0; i < beziers.size(); ++i) {
        if (i > 0) {
          EXPECT_LE((beziers[i].p0 - beziers[i - 1].p3).norm(), 1e-9);
        }
        for (int k = 0; k <= 10; ++k)
          worst = std::max(worst, distanceToCurve(curve, beziers[i].at(k / 10.0)));
      }
      EXPECT_LE(worst, tol) << "tolerance " << tol;
      EXPECT_LE((beziers.front().p0 - curve.origin()).norm(), 1e-12);
      EXPECT_LE((beziers.back().p3 - curve.nodePosition(3)).norm(), 1e-9);
    }
  }
}

TEST(Bezier, ArcNeedsFewPieces) {
  // A full circle of radius 100 at 0.05: the arc handle rule is exact to 2.7e-4 R per
  // quarter turn, so 8 pieces (pi/4 each) reach ~4e-6 R = 4e-4 < 0.05.
  const AngleBasisCurve circle(CurveModel::Arcs, Vec2(0, 0), 0, {200 * M_PI}, {0.01});
  EXPECT_EQ(toCubicBeziers(circle, 0.05).size(), 8u);
  EXPECT_THROW(toCubicBeziers(circle, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace sc
