// The curve Jacobian: the fitter's analytic point Jacobians against the geometry library's
// positionJacobian (for c, theta0, r0) and against central finite differences (for the log
// lengths); the end angle's row against finite differences; the parameter packing round trip.
#include "curve_jacobian.h"

#include <random>

#include <gtest/gtest.h>

#include "synthetic.h"

namespace sc {
using namespace sc::geometry;
namespace {

using fitting::detail::footJacobian;
using fitting::detail::packParameters;
using fitting::detail::unpackParameters;

// positionJacobian is accurate to ~1e-14 relative and so is ours: both integrate the same
// smooth integrands with 10-point Gauss rules; 1e-10 absolute on a unit-sized curve leaves
// room for the different summation order.
constexpr double kJacobianTol = 1e-10;
// Central differences with h = 1e-6 on a unit-sized curve: truncation h^2 ~ 1e-12 times the
// third derivative, rounding 1e-16 / h ~ 1e-10.
constexpr double kFiniteDifferenceTol = 1e-7;

AngleBasisCurve testCurve(CurveModel model, int elements, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> lengths, coords;
  for (int e = 0; e < elements; ++e) lengths.push_back(0.3 + 0.2 * (u(rng) + 1.0));
  for (std::size_t j = 0; j < coordinateCount(model, static_cast<std::size_t>(elements)); ++j)
    coords.push_back(model == CurveModel::Polyline ? 0.8 * u(rng) : 4.0 * u(rng));
  return AngleBasisCurve(model, Vec2(0.3, -0.2), 0.7, lengths, coords);
}

class JacobianTest : public ::testing::TestWithParam<std::tuple<CurveModel, bool>> {};

TEST_P(JacobianTest, MatchesGeometryAndFiniteDifferences) {
  const auto [model, closed] = GetParam();
  const int elements = 4;
  // A closed clothoid shares its end curvatures: round-trip through the parameters.
  const AngleBasisCurve raw = testCurve(model, elements, 7);
  const AngleBasisCurve curve = unpackParameters(packParameters(raw, closed), model, closed,
                                                 static_cast<std::size_t>(elements));
  const Eigen::VectorXd p = packParameters(curve, closed);
  const std::size_t m = curve.coordinateCount();
  const std::size_t coordParams = (closed && model == CurveModel::Clothoid) ? m - 1 : m;
  for (double fraction : {0.05, 0.3, 0.51, 0.77, 0.999, 1.0}) {
    const double s = fraction * curve.length();
    const bool atEnd = fraction == 1.0;
    const std::size_t e = curve.elementAt(s);
    const double u = atEnd ? curve.lengths()[e] : s - curve.nodeAbscissae()[e];
    const auto ours = footJacobian(curve, closed, e, u, atEnd);

    // Coordinates, theta0 and r0 against the geometry library (x0, y0, theta0 order differs).
    const auto ref = curve.positionJacobian(s);
    EXPECT_NEAR((ours.col(0) - ref.col(static_cast<Eigen::Index>(m + 1))).norm(), 0.0,
                kJacobianTol);
    EXPECT_NEAR((ours.col(1) - ref.col(static_cast<Eigen::Index>(m + 2))).norm(), 0.0,
                kJacobianTol);
    EXPECT_NEAR((ours.col(2) - ref.col(static_cast<Eigen::Index>(m))).norm(), 0.0, kJacobianTol);
    for (std::size_t j = 0; j < coordParams; ++j) {
      Vec2 expected = ref.col(static_cast<Eigen::Index>(j));
      if (closed && model == CurveModel::Clothoid && j == 0)
        expected += ref.col(static_cast<Eigen::Index>(m - 1));
      EXPECT_NEAR((ours.col(static_cast<Eigen::Index>(3 + j)) - expected).norm(), 0.0, kJacobianTol)
          << "coordinate " << j << " at s/L = " << fraction;
    }
    // Log lengths against finite differences at the same (element, local u) -- or at the
    // curve's end for the end point.
    for (int q = 0; q < elements; ++q) {
      const Eigen::Index col =
          static_cast<Eigen::Index>(3 + coordParams + static_cast<std::size_t>(q));
      const double h = 1e-6;
      auto at = [&](double delta) {
        Eigen::VectorXd pp = p;
        pp[col] += delta;
        const AngleBasisCurve c =
            unpackParameters(pp, model, closed, static_cast<std::size_t>(elements));
        return atEnd ? Vec2(c.nodePositions().back()) : Vec2(c.element(e).position(u));
      };
      const Vec2 fd = (at(h) - at(-h)) / (2.0 * h);
      EXPECT_NEAR((ours.col(col) - fd).norm(), 0.0, kFiniteDifferenceTol)
          << "log length " << q << " at s/L = " << fraction;
    }
  }
}

// d theta(L) / dp against central differences of the end angle: theta(L) is a polynomial of
// the coordinates and lengths of degree 2, so the differences are exact up to rounding
// (1e-16 / h with h = 1e-6).
constexpr double kEndAngleTol = 1e-8;

TEST_P(JacobianTest, EndAngleMatchesFiniteDifferences) {
  const auto [model, closed] = GetParam();
  const std::size_t elements = 4;
  const AngleBasisCurve curve =
      unpackParameters(packParameters(testCurve(model, 4, 13), closed), model, closed, elements);
  const Eigen::VectorXd p = packParameters(curve, closed);
  const std::vector<fitting::detail::Moments> full = fitting::detail::elementMoments(curve);
  const fitting::detail::CurveJacobian cj(curve, closed, full);
  ASSERT_EQ(cj.parameterCount(), static_cast<std::size_t>(p.size()));
  Eigen::RowVectorXd row(p.size());
  cj.endAngle(row);
  for (Eigen::Index j = 0; j < p.size(); ++j) {
    const double h = 1e-6;
    auto at = [&](double delta) {
      Eigen::VectorXd q = p;
      q[j] += delta;
      const AngleBasisCurve c = unpackParameters(q, model, closed, elements);
      return c.nodeAngle(elements);
    };
    EXPECT_NEAR(row[j], (at(h) - at(-h)) / (2.0 * h), kEndAngleTol) << "parameter " << j;
  }
}

TEST_P(JacobianTest, ParametersRoundTrip) {
  const auto [model, closed] = GetParam();
  const AngleBasisCurve raw = testCurve(model, 5, 21);
  const AngleBasisCurve curve = unpackParameters(packParameters(raw, closed), model, closed, 5);
  // p = (x0, y0, theta0, c, log l): a closed clothoid stores one curvature fewer.
  const std::size_t shared = closed && model == CurveModel::Clothoid ? 1 : 0;
  EXPECT_EQ(static_cast<std::size_t>(packParameters(curve, closed).size()),
            3 + curve.coordinateCount() - shared + curve.elementCount());
  EXPECT_EQ(curve.origin(), raw.origin());
  EXPECT_EQ(curve.startAngle(), raw.startAngle());
  for (std::size_t j = 0; j + shared < curve.coordinateCount(); ++j)
    EXPECT_EQ(curve.coordinates()[j], raw.coordinates()[j]);
  if (shared) {
    EXPECT_EQ(curve.coordinates().back(), curve.coordinates().front());
  }
  // exp(log l) returns l to an ulp or two.
  for (std::size_t e = 0; e < curve.elementCount(); ++e)
    EXPECT_NEAR(curve.lengths()[e], raw.lengths()[e], 4e-16 * raw.lengths()[e]);
}

INSTANTIATE_TEST_SUITE_P(Models, JacobianTest,
                         ::testing::Combine(::testing::Values(CurveModel::Clothoid,
                                                              CurveModel::Arcs,
                                                              CurveModel::Polyline),
                                            ::testing::Bool()));

}  // namespace
}  // namespace sc
