// The contact rows' position Jacobians taken in one pass along a rod (positionJacobians,
// docs/DESIGN.md, 6) against AngleBasisCurve::positionJacobian at each abscissa and against
// central finite differences of the position.
#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "superclothoid/physics/contact.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::physics;
namespace {

// Both are Gauss-Legendre quadratures of the same integrals, each accurate to ~1e-14 of the
// columns' scale (curve.h; the 6-point rule on pieces turning <= 0.5 rad: ~1e-17), and the
// carried sums add ~(abscissae x 1e-16) of rounding.
constexpr double kSameTol = 1e-12;
// Central differences with step 1e-6: truncation ~ (1e-6)^2 x the third derivative (~ L x
// turning^3), rounding ~ 1e-16 / 1e-6 of the positions.
constexpr double kDifferenceTol = 1e-7;

AngleBasisCurve randomCurve(CurveModel model, std::mt19937& rng) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const std::size_t n = 2 + rng() % 6;
  std::vector<double> lengths(n);
  for (double& l : lengths) l = 0.02 + 0.05 * (1.0 + uni(rng));
  std::vector<double> c(coordinateCount(model, n));
  for (double& x : c) x = 25.0 * uni(rng);  // up to 25 /m (arcs, clothoids) or 25 rad (joints)
  if (model == CurveModel::Polyline)
    for (double& x : c) x *= 0.04;
  return AngleBasisCurve(model, Vec2(0.3 * uni(rng), 0.2 + 0.1 * uni(rng)), 3.0 * uni(rng), lengths,
                         c);
}

std::vector<double> abscissae(const AngleBasisCurve& curve, std::mt19937& rng) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<double> s{0.0, curve.length(), curve.length()};  // both ends, one repeated
  for (const double node : curve.nodeAbscissae()) s.push_back(node);
  for (int k = 0; k < 25; ++k) s.push_back(curve.length() * uni(rng));
  std::sort(s.begin(), s.end());
  return s;
}

TEST(PositionJacobians, MatchTheCurvesJacobianAtEveryAbscissa) {
  std::mt19937 rng(16);
  for (const CurveModel model : {CurveModel::Clothoid, CurveModel::Arcs, CurveModel::Polyline})
    for (int trial = 0; trial < 20; ++trial) {
      const AngleBasisCurve curve = randomCurve(model, rng);
      const std::vector<double> s = abscissae(curve, rng);
      const std::vector<AngleBasisCurve::Jacobian> batch = positionJacobians(curve, s);
      ASSERT_EQ(batch.size(), s.size());
      for (std::size_t k = 0; k < s.size(); ++k) {
        const AngleBasisCurve::Jacobian one = curve.positionJacobian(s[k]);
        const double scale = 1.0 + one.cwiseAbs().maxCoeff();
        EXPECT_LE((batch[k] - one).cwiseAbs().maxCoeff(), kSameTol * scale)
            << curveModelName(model) << " trial " << trial << " s = " << s[k];
      }
    }
}

TEST(PositionJacobians, MatchFiniteDifferences) {
  std::mt19937 rng(61);
  for (const CurveModel model : {CurveModel::Clothoid, CurveModel::Arcs})
    for (int trial = 0; trial < 5; ++trial) {
      const AngleBasisCurve curve = randomCurve(model, rng);
      const std::vector<double> s = abscissae(curve, rng);
      const std::vector<AngleBasisCurve::Jacobian> batch = positionJacobians(curve, s);
      const Eigen::VectorXd q = curve.generalizedCoordinates();
      for (Eigen::Index j = 0; j < q.size(); ++j) {
        constexpr double kStep = 1e-6;
        AngleBasisCurve plus = curve, minus = curve;
        Eigen::VectorXd qp = q, qm = q;
        qp[j] += kStep;
        qm[j] -= kStep;
        plus.setGeneralizedCoordinates(qp);
        minus.setGeneralizedCoordinates(qm);
        for (std::size_t k = 0; k < s.size(); ++k) {
          const Vec2 fd = (plus.position(s[k]) - minus.position(s[k])) / (2.0 * kStep);
          EXPECT_LE((batch[k].col(j) - fd).cwiseAbs().maxCoeff(), kDifferenceTol)
              << curveModelName(model) << " trial " << trial << " column " << j << " s = " << s[k];
        }
      }
    }
}

TEST(PositionJacobians, RefusesUnsortedAbscissae) {
  const AngleBasisCurve curve(CurveModel::Clothoid, Vec2(0.0, 0.0), 0.0, {0.1, 0.1},
                              {1.0, 2.0, 3.0});
  EXPECT_THROW(positionJacobians(curve, {0.1, 0.05}), std::invalid_argument);
  EXPECT_TRUE(positionJacobians(curve, {}).empty());
}

}  // namespace
}  // namespace sc
