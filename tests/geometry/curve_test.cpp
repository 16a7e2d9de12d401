#include "superclothoid/geometry/curve.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace sc {
using namespace sc::geometry;
namespace {

// The Jacobian against central finite differences to 1e-7 relative. With step
// h = 1e-5 the difference has truncation error ~h^2 |r'''| ~ 1e-10 and rounding ~1e-11.
constexpr double kJacobianRelTol = 1e-7;
constexpr double kFdStep = 1e-5;

AngleBasisCurve randomCurve(CurveModel model, std::size_t elements, std::mt19937& rng) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::vector<double> lengths(elements);
  for (double& l : lengths) l = 0.6 + 0.5 * uni(rng);
  std::vector<double> coords(coordinateCount(model, elements));
  for (double& c : coords) c = 2.0 * uni(rng);
  return AngleBasisCurve(model, Vec2(uni(rng), uni(rng)), 3.0 * uni(rng), lengths, coords);
}

class CurveModels : public ::testing::TestWithParam<CurveModel> {};

TEST_P(CurveModels, JacobianMatchesCentralDifferences) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const AngleBasisCurve curve = randomCurve(GetParam(), 1 + trial % 5, rng);
    const Eigen::VectorXd q = curve.generalizedCoordinates();
    for (double f : {0.0, 0.13, 0.5, 0.77, 1.0}) {
      // Away from the polyline's joints, where its position is only C0 in s.
      const double s = 1e-3 + f * (curve.length() - 2e-3);
      const auto jac = curve.positionJacobian(s);
      const auto angleRow = curve.angleJacobian(s);
      for (Eigen::Index j = 0; j < q.size(); ++j) {
        AngleBasisCurve plus = curve, minus = curve;
        Eigen::VectorXd qp = q, qm = q;
        qp[j] += kFdStep;
        qm[j] -= kFdStep;
        plus.setGeneralizedCoordinates(qp);
        minus.setGeneralizedCoordinates(qm);
        const Vec2 fd = (plus.position(s) - minus.position(s)) / (2 * kFdStep);
        const double fdAngle = (plus.angle(s) - minus.angle(s)) / (2 * kFdStep);
        const double scale = std::max(1.0, fd.norm());
        EXPECT_LE((Vec2(jac.col(j)) - fd).norm(), kJacobianRelTol * scale)
            << "coordinate " << j << " at s = " << s;
        EXPECT_NEAR(angleRow[j], fdAngle, kJacobianRelTol * std::max(1.0, std::abs(fdAngle)));
      }
    }
  }
}

TEST_P(CurveModels, NodesAreContinuousAndLengthIsExact) {
  std::mt19937 rng(3);
  const AngleBasisCurve curve = randomCurve(GetParam(), 6, rng);
  double total = 0;
  for (double l : curve.lengths()) total += l;
  EXPECT_DOUBLE_EQ(curve.length(), total);
  for (std::size_t j = 1; j < curve.elementCount(); ++j) {
    const double s = curve.nodeAbscissae()[j];
    // Position continuity (G0) at every node for every model.
    EXPECT_LE((curve.element(j - 1).end() - curve.element(j).start).norm(), 1e-15);
    EXPECT_LE((curve.position(s) - curve.nodePosition(j)).norm(), 1e-14);
    if (GetParam() != CurveModel::Polyline) {  // G1
      EXPECT_NEAR(curve.element(j - 1).endAngle(), curve.element(j).startAngle, 1e-14);
    }
    if (GetParam() == CurveModel::Clothoid) {  // G2
      EXPECT_NEAR(curve.element(j - 1).curvatureAt(curve.lengths()[j - 1]),
                  curve.element(j).curvature, 1e-13);
    }
  }
}

TEST_P(CurveModels, BoundingBoxIsTightAndContainsDenseSamples) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const AngleBasisCurve curve = randomCurve(GetParam(), 1 + trial % 4, rng);
    const BoundingBox box = curve.boundingBox();
    BoundingBox dense{curve.origin(), curve.origin()};
    for (const Vec2& p : curve.sample(20001)) {
      EXPECT_GE(p.x(), box.min.x() - 1e-12);
      EXPECT_LE(p.x(), box.max.x() + 1e-12);
      EXPECT_GE(p.y(), box.min.y() - 1e-12);
      EXPECT_LE(p.y(), box.max.y() + 1e-12);
      dense.extend(p);
    }
    for (const Vec2& p : curve.nodePositions()) dense.extend(p);  // polyline corners
    // Dense sampling (spacing ~2e-4) reaches each extremum to O(spacing^2 kappa).
    EXPECT_LE((dense.min - box.min).norm() + (dense.max - box.max).norm(), 1e-6);
  }
}

TEST_P(CurveModels, ReversedTracesTheSameCurveBackwards) {
  std::mt19937 rng(13);
  const AngleBasisCurve curve = randomCurve(GetParam(), 4, rng);
  const AngleBasisCurve back = curve.reversed();
  EXPECT_DOUBLE_EQ(back.length(), curve.length());
  for (double f : {0.0, 0.21, 0.5, 0.9, 1.0}) {
    const double s = f * curve.length();
    // Positions agree to the accumulated rounding of the node positions (~1e-15 per element).
    EXPECT_LE((back.position(curve.length() - s) - curve.position(s)).norm(), 1e-13) << s;
  }
  if (GetParam() != CurveModel::Polyline) {
    EXPECT_NEAR(back.curvature(0.3), -curve.curvature(curve.length() - 0.3), 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(All, CurveModels,
                         ::testing::Values(CurveModel::Clothoid, CurveModel::Arcs,
                                           CurveModel::Polyline));

// assign replaces the whole state in place: the same nodes as a newly constructed curve
// (bit for bit: the same arithmetic), any element count; invalid input throws and leaves
// the curve as it was.
TEST_P(CurveModels, AssignEqualsConstructionAndRejectsLikeIt) {
  std::mt19937 rng(5);
  AngleBasisCurve reused = randomCurve(GetParam(), 3, rng);
  for (std::size_t elements : {1u, 4u, 2u}) {
    const AngleBasisCurve fresh = randomCurve(GetParam(), elements, rng);
    reused.assign(fresh.origin(), fresh.startAngle(), fresh.lengths(), fresh.coordinates());
    ASSERT_EQ(reused.elementCount(), elements);
    for (std::size_t j = 0; j <= elements; ++j) {
      EXPECT_EQ(reused.nodePosition(j), fresh.nodePosition(j));
      EXPECT_EQ(reused.nodeAngle(j), fresh.nodeAngle(j));
    }
  }
  const AngleBasisCurve before = reused;
  const std::vector<double> badLength(reused.elementCount(), -1.0);
  EXPECT_THROW(reused.assign(Vec2(0, 0), 0.0, badLength, reused.coordinates()),
               std::invalid_argument);
  const std::vector<double> wrongCount(reused.coordinateCount() + 1, 0.0);
  EXPECT_THROW(reused.assign(Vec2(0, 0), 0.0, reused.lengths(), wrongCount), std::invalid_argument);
  std::vector<double> notFinite = reused.coordinates();
  if (!notFinite.empty()) {
    notFinite[0] = std::nan("");
    EXPECT_THROW(reused.assign(Vec2(0, 0), 0.0, reused.lengths(), notFinite),
                 std::invalid_argument);
  }
  EXPECT_EQ(reused.lengths(), before.lengths());
  EXPECT_EQ(reused.coordinates(), before.coordinates());
  EXPECT_EQ(reused.nodePositions().back(), before.nodePositions().back());
}

TEST(AngleBasisCurve, ConstantCurvatureIsACircleForEveryBasis) {
  // Radius 0.5, three quarters of a turn, as clothoid (equal nodal curvatures) and arcs.
  const double radius = 0.5, turn = 1.5 * M_PI, len = radius * turn;
  const AngleBasisCurve clothoid(CurveModel::Clothoid, Vec2(0, 0), 0.0, {len / 3, len / 3, len / 3},
                                 {2, 2, 2, 2});
  const AngleBasisCurve arcs(CurveModel::Arcs, Vec2(0, 0), 0.0, {len / 2, len / 2}, {2, 2});
  for (double s : {0.1, 0.9, 1.7, len}) {
    const Vec2 expect(radius * std::sin(s / radius), radius - radius * std::cos(s / radius));
    EXPECT_LE((clothoid.position(s) - expect).norm(), 1e-15);
    EXPECT_LE((arcs.position(s) - expect).norm(), 1e-15);
  }
}

TEST(AngleBasisCurve, PolylineJointsTurnTheSegments) {
  const AngleBasisCurve chain(CurveModel::Polyline, Vec2(0, 0), 0.0, {1, 1, 1},
                              {M_PI / 2, M_PI / 2});
  EXPECT_LE((chain.nodePosition(3) - Vec2(0, 1)).norm(), 1e-15);
  EXPECT_NEAR(chain.angle(2.5), M_PI, 1e-15);
  EXPECT_EQ(chain.curvature(1.5), 0.0);
}

TEST(AngleBasisCurve, MappingScalesAndFlips) {
  std::mt19937 rng(9);
  const AngleBasisCurve curve = randomCurve(CurveModel::Clothoid, 3, rng);
  const double scale = 0.001;
  const Vec2 offset(0.2, 0.6);
  const AngleBasisCurve m = curve.mapped(scale, true, offset);
  for (double f : {0.0, 0.3, 0.8, 1.0}) {
    const Vec2 p = curve.position(f * curve.length());
    const Vec2 expect(scale * p.x() + offset.x(), -scale * p.y() + offset.y());
    EXPECT_LE((m.position(f * m.length()) - expect).norm(), 1e-15);
    EXPECT_NEAR(m.curvature(f * m.length()), -curve.curvature(f * curve.length()) / scale, 1e-9);
  }
}

TEST(AngleBasisCurve, RejectsBadInput) {
  EXPECT_THROW(AngleBasisCurve(CurveModel::Clothoid, Vec2(0, 0), 0, {}, {}), std::invalid_argument);
  EXPECT_THROW(AngleBasisCurve(CurveModel::Clothoid, Vec2(0, 0), 0, {1.0}, {0.0}),
               std::invalid_argument);
  EXPECT_THROW(AngleBasisCurve(CurveModel::Arcs, Vec2(0, 0), 0, {-1.0}, {0.0}),
               std::invalid_argument);
  EXPECT_THROW(AngleBasisCurve(CurveModel::Arcs, Vec2(0, 0), NAN, {1.0}, {0.0}),
               std::invalid_argument);
}

}  // namespace
}  // namespace sc
