// The spline cost: residuals against closed forms (points set off along the exact normals of
// a curve by known distances; the closure gap of a circle) and its analytic Jacobian against
// central finite differences of its own residuals, for every model, open and closed, with
// fixed and projected feet.
#include "spline_cost.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "curve_jacobian.h"
#include "fit_internal.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::fitting;
namespace {

using fitting::detail::SplineCost;

// Distances of O(1) from Gauss-carried positions (1e-12 relative per interval) and feet
// converged far below kConvergedStep by the warm re-projections.
constexpr double kResidualTol = 1e-10;
// Central differences with h = 1e-6 of O(1) residuals: truncation h^2 |r'''| ~ 1e-12,
// rounding 1e-16 / h ~ 1e-10; a re-projected foot moves by O(h) between the two evaluations
// and Newton leaves O(h^2) of it, which the distance does not see to first order.
constexpr double kFdStep = 1e-6;
constexpr double kFiniteDifferenceTol = 1e-6;

AngleBasisCurve testCurve(CurveModel model) {
  switch (model) {
    case CurveModel::Clothoid:
      return AngleBasisCurve(model, Vec2(0.1, 0.2), 0.5, {0.3, 0.4, 0.35}, {1.2, -0.6, 0.8, 1.5});
    case CurveModel::Arcs:
      return AngleBasisCurve(model, Vec2(0.1, 0.2), 0.5, {0.3, 0.4, 0.35}, {1.2, -0.6, 0.8});
    case CurveModel::Polyline:
      return AngleBasisCurve(model, Vec2(0.1, 0.2), 0.5, {0.3, 0.4, 0.35}, {0.4, -0.3});
  }
  return {};
}

// Points set off along the normal of `curve` at uniform abscissae by offsets(i); the ends on
// the curve's ends.
struct OffsetPoints {
  std::vector<Vec2> points;
  std::vector<double> offsets;
};
OffsetPoints offsetPoints(const AngleBasisCurve& curve, int count) {
  OffsetPoints out;
  for (int i = 0; i < count; ++i) {
    const double s = curve.length() * i / (count - 1);
    const double offset = (i == 0 || i + 1 == count) ? 0.0 : 0.03 * std::sin(2.1 * i);
    out.offsets.push_back(offset);
    out.points.push_back(curve.position(s) + offset * perp(curve.tangent(s)));
  }
  return out;
}

std::size_t parameterCount(const AngleBasisCurve& curve, bool closed) {
  return static_cast<std::size_t>(fitting::detail::packParameters(curve, closed).size());
}

TEST(SplineCost, ProjectedResidualsAreTheSignedDistances) {
  for (CurveModel model : {CurveModel::Clothoid, CurveModel::Arcs}) {
    const AngleBasisCurve curve = testCurve(model);
    const OffsetPoints data = offsetPoints(curve, 25);
    const SplineCost cost(data.points, model, false, curve.elementCount(),
                          parameterCount(curve, false), 0.0,
                          fitting::detail::cumulativeLength(data.points));
    const Eigen::VectorXd p = fitting::detail::packParameters(curve, false);
    std::vector<double> r(static_cast<std::size_t>(cost.NumResiduals()));
    ASSERT_EQ(r.size(), data.points.size() + 2);
    // Twice: the second evaluation starts from the feet of the first (as inside a solve).
    ASSERT_TRUE(cost.evaluate(p.data(), r.data(), nullptr));
    Eigen::VectorXd q = p;
    q[0] += 1e-9;
    ASSERT_TRUE(cost.evaluate(q.data(), r.data(), nullptr));
    ASSERT_TRUE(cost.evaluate(p.data(), r.data(), nullptr));
    // Rows: the start's 2D difference, one signed distance per interior point, the end's.
    EXPECT_NEAR(std::hypot(r[0], r[1]), 0.0, kResidualTol);
    for (std::size_t i = 1; i + 1 < data.points.size(); ++i)
      EXPECT_NEAR(r[i + 1], -data.offsets[i], kResidualTol)
          << curveModelName(model) << " point " << i;
    EXPECT_NEAR(std::hypot(r[data.points.size()], r[data.points.size() + 1]), 0.0, kResidualTol);
  }
}

TEST(SplineCost, ClosureResidualsOfACircleVanish) {
  const double radius = 0.5;
  const double quarter = 0.5 * std::numbers::pi * radius;
  const AngleBasisCurve circle(CurveModel::Clothoid, Vec2(0, 0), 0.0,
                               {quarter, quarter, quarter, quarter},
                               std::vector<double>(5, 1.0 / radius));
  const OffsetPoints data = offsetPoints(circle, 20);
  const SplineCost cost(data.points, CurveModel::Clothoid, true, 4, parameterCount(circle, true),
                        1.0, fitting::detail::cumulativeLength(data.points));
  const Eigen::VectorXd p = fitting::detail::packParameters(circle, true);
  std::vector<double> r(static_cast<std::size_t>(cost.NumResiduals()));
  ASSERT_EQ(r.size(), data.points.size() + 2 + 3);
  ASSERT_TRUE(cost.evaluate(p.data(), r.data(), nullptr));
  // r(L) - r0 and theta(L) - theta0 - 2 pi, weighted by 10: zero to the rounding of the exact
  // evaluation of a unit-sized circle.
  constexpr double kClosureTol = 1e-12;
  for (std::size_t k = r.size() - 3; k < r.size(); ++k)
    EXPECT_NEAR(r[k], 0.0, kClosureTol) << "closure row " << k;
}

class SplineCostJacobian : public ::testing::TestWithParam<std::tuple<CurveModel, bool, bool>> {};

TEST_P(SplineCostJacobian, MatchesFiniteDifferences) {
  const auto [model, closed, fixedFeet] = GetParam();
  // A closed clothoid shares its end curvatures: round-trip through the parameters.
  const AngleBasisCurve raw = testCurve(model);
  const AngleBasisCurve curve = fitting::detail::unpackParameters(
      fitting::detail::packParameters(raw, closed), model, closed, raw.elementCount());
  const OffsetPoints data = offsetPoints(curve, 21);
  std::vector<double> feet = fitting::detail::cumulativeLength(data.points);
  if (fixedFeet)
    for (double& f : feet) f /= feet.back();
  const SplineCost cost(data.points, model, closed, curve.elementCount(),
                        parameterCount(curve, closed), 0.0, feet, fixedFeet);
  const Eigen::VectorXd p = fitting::detail::packParameters(curve, closed);
  const Eigen::Index rows = cost.NumResiduals(), cols = cost.NumParameters();
  Eigen::VectorXd r(rows), rp(rows), rm(rows);
  Eigen::MatrixXd jac(rows, cols);
  ASSERT_TRUE(cost.evaluate(p.data(), r.data(), nullptr));  // warm the feet
  ASSERT_TRUE(cost.evaluate(p.data(), r.data(), jac.data()));
  for (Eigen::Index j = 0; j < cols; ++j) {
    Eigen::VectorXd q = p;
    q[j] += kFdStep;
    ASSERT_TRUE(cost.evaluate(q.data(), rp.data(), nullptr));
    q[j] = p[j] - kFdStep;
    ASSERT_TRUE(cost.evaluate(q.data(), rm.data(), nullptr));
    const Eigen::VectorXd fd = (rp - rm) / (2.0 * kFdStep);
    EXPECT_LT((jac.col(j) - fd).lpNorm<Eigen::Infinity>(), kFiniteDifferenceTol)
        << curveModelName(model) << (closed ? " closed" : " open")
        << (fixedFeet ? " fixed" : " projected") << " feet, parameter " << j;
  }
}

INSTANTIATE_TEST_SUITE_P(Models, SplineCostJacobian,
                         ::testing::Combine(::testing::Values(CurveModel::Clothoid,
                                                              CurveModel::Arcs,
                                                              CurveModel::Polyline),
                                            ::testing::Bool(), ::testing::Bool()));

TEST(SplineCost, RefusesCurvesThatCannotBeEvaluated) {
  const AngleBasisCurve curve = testCurve(CurveModel::Clothoid);
  const OffsetPoints data = offsetPoints(curve, 10);
  const SplineCost cost(data.points, CurveModel::Clothoid, false, 3, parameterCount(curve, false),
                        0.0, fitting::detail::cumulativeLength(data.points));
  std::vector<double> r(static_cast<std::size_t>(cost.NumResiduals()));
  Eigen::VectorXd p = fitting::detail::packParameters(curve, false);
  p[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(cost.evaluate(p.data(), r.data(), nullptr));
  p = fitting::detail::packParameters(curve, false);
  p[p.size() - 1] = 31.0;  // a length of e^31 stroke lengths
  EXPECT_FALSE(cost.evaluate(p.data(), r.data(), nullptr));
  p = fitting::detail::packParameters(curve, false);
  p[4] = 1e12;  // an element that turns by ~1e11 rad
  EXPECT_FALSE(cost.evaluate(p.data(), r.data(), nullptr));
}

}  // namespace
}  // namespace sc
