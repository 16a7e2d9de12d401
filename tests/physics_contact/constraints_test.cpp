// Bilateral constraints: gradients against finite differences, and loop closure of a ball
// (closed super-clothoid N = 4, G2 loop) through 10 s of large motion.
#include "superclothoid/physics/constraints.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "fixtures.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::physics;
namespace {

// Central differences with step 1e-6 on O(1) functions: truncation ~1e-12, rounding ~1e-10.
constexpr double kGradientTol = 1e-7;

TEST(Constraints, GradientsMatchFiniteDifferences) {
  for (CurveModel model : {CurveModel::Clothoid, CurveModel::Arcs}) {
    const std::size_t N = 3;
    const std::size_t m = coordinateCount(model, N);
    std::vector<double> c(m);
    for (std::size_t j = 0; j < m; ++j) c[j] = 0.7 * std::cos(1.3 * j + 0.2);
    const AngleBasisCurve curveA(model, Vec2(0.1, 0.2), 0.3, {0.4, 0.3, 0.5}, c);
    const AngleBasisCurve curveB(model, Vec2(-0.2, 0.5), -0.8, {0.2, 0.6, 0.3}, c);
    for (ConstraintQuantity qty :
         {ConstraintQuantity::Position, ConstraintQuantity::Angle, ConstraintQuantity::Curvature}) {
      const BilateralConstraint bc = jointConstraint(qty, {0, 0.55}, {1, 0.9}, 0.1);
      std::vector<const AngleBasisCurve*> curves{&curveA, &curveB};
      std::vector<ConstraintRow> rows;
      evaluateConstraint(bc, curves, true, rows);
      for (int rod = 0; rod < 2; ++rod) {
        const AngleBasisCurve& base = rod == 0 ? curveA : curveB;
        const Eigen::VectorXd q = base.generalizedCoordinates();
        for (Eigen::Index k = 0; k < q.size(); ++k) {
          const double eps = 1e-6;
          AngleBasisCurve plus = base, minus = base;
          Eigen::VectorXd qp = q, qm = q;
          qp[k] += eps;
          qm[k] -= eps;
          plus.setGeneralizedCoordinates(qp);
          minus.setGeneralizedCoordinates(qm);
          std::vector<const AngleBasisCurve*> cp = curves, cm = curves;
          cp[rod] = &plus;
          cm[rod] = &minus;
          std::vector<ConstraintRow> rp, rm;
          evaluateConstraint(bc, cp, false, rp);
          evaluateConstraint(bc, cm, false, rm);
          for (std::size_t r = 0; r < rows.size(); ++r) {
            const double fd = (rp[r].value - rm[r].value) / (2 * eps);
            const double an = rod == 0 ? rows[r].gradA[k] : rows[r].gradB[k];
            EXPECT_NEAR(an, fd, kGradientTol)
                << "quantity " << int(qty) << " rod " << rod << " coordinate " << k;
          }
        }
      }
    }
  }
}

TEST(Constraints, BadDefinitionsAreRejected) {
  std::vector<Rod> rods;
  rods.emplace_back("a", RodModel::RigidChain,
                    AngleBasisCurve(CurveModel::Polyline, Vec2(0, 0), 0, {0.5, 0.5}, {0.1}),
                    Material{});
  EXPECT_THROW(validateConstraint(positionConstraint(1, 0.5, Vec2(0, 0)), rods),
               std::invalid_argument);
  EXPECT_THROW(validateConstraint(positionConstraint(0, 1.5, Vec2(0, 0)), rods),
               std::invalid_argument);
  EXPECT_THROW(validateConstraint(curvatureConstraint(0, 0.5, 0.0), rods), std::invalid_argument);
  EXPECT_THROW(
      validateConstraint(jointConstraint(ConstraintQuantity::Angle, {0, 0.5}, {0, 0.5}), rods),
      std::invalid_argument);
  EXPECT_NO_THROW(validateConstraint(positionConstraint(0, 1.0, Vec2(0, 0)), rods));
}

// The ball of the paper, hung by one point of its seam and set spinning and swinging under
// gravity: the G2 loop must stay closed throughout.
class LoopUnderIntegrator : public ::testing::TestWithParam<Integrator> {};

TEST_P(LoopUnderIntegrator, LoopStaysClosedThroughLargeMotion) {
  const double R = 0.1;
  World world(Vec2(0.0, -9.81));
  Material mat;
  mat.bendingStiffness = 0.02;
  mat.massPerLength = 0.1;
  Rod ball("ball", RodModel::SuperClothoid, test::ring(4, R, Vec2(0.0, 0.0)), mat, test::freeEnd());
  // Thrown sideways and spinning fast: several turns and swings in 10 s.
  test::setRigidVelocity(ball, Vec2(1.5, 0.5), 12.0, Vec2(0.0, R));
  const double L = ball.length();
  world.addRod(std::move(ball));
  auto hook = std::make_shared<ConstraintContactHook>();
  for (const BilateralConstraint& c : loopConstraints(0, world.rod(0).curve(), 2))
    hook->addConstraint(c);
  // A pin at one point of the ring (an external position constraint) keeps it in view.
  hook->addConstraint(positionConstraint(0, 0.25 * L, world.rod(0).position(0.25 * L)));
  hook->validate(world);
  world.addHook(hook);
  world.options().adaptive = false;
  world.options().maxStep = 1e-3;
  world.options().integrator = GetParam();
  // |r(L) - r(0)| <= 1e-6 L and angle/curvature seams <= 1e-6 through the large motion.
  const double kClosureTol = 1e-6;
  double worstGap = 0.0, worstAngle = 0.0, worstCurvature = 0.0, travelled = 0.0;
  double lastAngle = world.rod(0).angle(0.0);
  for (int frame = 1; frame <= 1000; ++frame) {
    world.advanceTo(0.01 * frame);
    const Rod& r = world.rod(0);
    const AngleBasisCurve& c = r.curve();
    worstGap = std::max(worstGap, (c.position(L) - c.position(0.0)).norm());
    worstAngle = std::max(worstAngle, std::abs(c.angle(L) - c.angle(0.0) - 2.0 * std::numbers::pi));
    worstCurvature = std::max(worstCurvature, std::abs(c.curvature(L) - c.curvature(0.0)));
    travelled += std::abs(r.angle(0.0) - lastAngle);
    lastAngle = r.angle(0.0);
  }
  EXPECT_LE(worstGap, kClosureTol * L);
  EXPECT_LE(worstAngle, kClosureTol);
  EXPECT_LE(worstCurvature * R, kClosureTol);  // relative to the ring curvature 1/R
  // "Large motion": the seam turned through many radians.
  EXPECT_GT(travelled, 20.0);
  EXPECT_EQ(hook->stats().unconverged, 0);
  RecordProperty("worst_gap_over_L", std::to_string(worstGap / L));
  std::printf("loop: |r(L)-r(0)|/L %.2e, angle seam %.2e, curvature seam*R %.2e, turned %.1f rad\n",
              worstGap / L, worstAngle, worstCurvature * R, travelled);
}

INSTANTIATE_TEST_SUITE_P(BothIntegrators, LoopUnderIntegrator,
                         ::testing::Values(Integrator::SemiImplicit, Integrator::Midpoint),
                         [](const ::testing::TestParamInfo<Integrator>& info) {
                           return info.param == Integrator::Midpoint ? "Midpoint" : "SemiImplicit";
                         });

}  // namespace
}  // namespace sc
