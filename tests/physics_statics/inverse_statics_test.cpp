// Inverse statics and its stability threshold (docs/DESIGN.md, Inverse statics), checked
// against Greenhill's column and by simulation.
#include "superclothoid/physics/inverse_statics.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "superclothoid/physics/world.h"
#include "test_rods.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::physics;
namespace {

const Vec2 kGravity(0.0, -9.81);
// Greenhill (1881): a straight upright column clamped at its foot buckles under its own
// weight at rhoS g L^3 / EI = 7.8373 (= (9/4) j^2, j the first zero of J_{-1/3}).
constexpr double kGreenhill = 7.837347;

double criticalLoad(RodModel model, std::size_t n) {
  const double L = 1.0;
  const Rod rod("column", model, test::straightShape(model, n, L, M_PI / 2), Material{1.0, 1.0});
  const StabilityReport report = analyzeStability(rod, kGravity);
  return 9.81 * L * L * L / report.threshold;  // rhoS g L^3 / EI at EI / rhoS = threshold
}

TEST(Greenhill, SuperClothoidThresholdConvergesToTheColumnBuckling) {
  // Within 0.1% of Greenhill's 7.8373 at N = 8.
  constexpr double kRelTol = 1e-3;
  const double n8 = criticalLoad(RodModel::SuperClothoid, 8);
  EXPECT_NEAR(n8, kGreenhill, kRelTol * kGreenhill);
  // And it converges: the error shrinks with N.
  double previous = 1e9;
  for (std::size_t n : {2, 4, 8, 16}) {
    const double err = std::abs(criticalLoad(RodModel::SuperClothoid, n) - kGreenhill);
    EXPECT_LT(err, previous) << "N = " << n;
    previous = err;
  }
  EXPECT_NEAR(criticalLoad(RodModel::SuperClothoid, 16), kGreenhill, 1e-4 * kGreenhill);
}

TEST(Greenhill, SuperCircleAndRigidChainConvergeMoreSlowly) {
  // The lower-order models converge to the same load, first order in 1/N; report the errors.
  for (RodModel model : {RodModel::SuperCircle, RodModel::RigidChain}) {
    double previous = 1e9;
    for (std::size_t n : {4, 8, 16, 32}) {
      const double err = std::abs(criticalLoad(model, n) - kGreenhill) / kGreenhill;
      RecordProperty(std::string(rodModelName(model)) + "_N" + std::to_string(n),
                     std::to_string(err));
      EXPECT_LT(err, previous) << rodModelName(model) << " N = " << n;
      previous = err;
    }
    EXPECT_LT(previous, 0.02) << rodModelName(model);  // N = 32 within 2%
  }
  // The paper's claim in this setting: at N = 8 the super-clothoid is >= 10x closer.
  const double clothoid = std::abs(criticalLoad(RodModel::SuperClothoid, 8) - kGreenhill);
  const double circle = std::abs(criticalLoad(RodModel::SuperCircle, 8) - kGreenhill);
  EXPECT_LT(10 * clothoid, circle);
}

TEST(Stability, PaperBoundIsSufficientAndNotSharper) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    const std::size_t n = 2 + trial % 5;
    std::vector<double> kappa(n + 1);
    for (double& k : kappa) k = 3 * uni(rng);
    const AngleBasisCurve drawn(CurveModel::Clothoid, Vec2(0, 0), 1.2 + 0.5 * uni(rng),
                                std::vector<double>(n, 0.3 / n), kappa);
    const Rod rod("r", RodModel::SuperClothoid, drawn, Material{1e-3, 0.01});
    const StabilityReport r = analyzeStability(rod, kGravity);
    EXPECT_GE(r.sufficientThreshold, r.threshold * (1 - 1e-12));
  }
}

// A random drawn curve (world metres): a stem of length ~0.3 m rising from the origin.
AngleBasisCurve randomDrawn(CurveModel model, std::size_t n, std::mt19937& rng) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::vector<double> lengths(n);
  for (double& l : lengths) l = (0.3 / n) * (1 + 0.3 * uni(rng));
  std::vector<double> coords(coordinateCount(model, n));
  for (double& c : coords) c = model == CurveModel::Polyline ? 0.4 * uni(rng) : 4 * uni(rng);
  return AngleBasisCurve(model, Vec2(0, 0), M_PI / 2 + 0.8 * uni(rng), lengths, coords);
}

double maxDisplacement(const Rod& a, const AngleBasisCurve& drawn) {
  double worst = 0;
  for (int i = 0; i <= 50; ++i) {
    const double s = drawn.length() * i / 50.0;
    worst = std::max(worst, (a.position(s) - drawn.position(s)).norm());
  }
  return worst;
}

class StandsAsDrawn : public ::testing::TestWithParam<RodModel> {};

TEST_P(StandsAsDrawn, FiveSecondsFromRestMoveNoPointMoreThan1e6L) {
  // After inverse statics with a stable material, 5 s of simulation from rest moves no
  // point by more than 1e-6 L ("stands as drawn", docs/DESIGN.md, How claims are checked).
  constexpr double kStillTol = 1e-6;
  std::mt19937 rng(8);
  for (int trial = 0; trial < 4; ++trial) {
    const RodModel model = GetParam();
    const AngleBasisCurve drawn = randomDrawn(toCurveModel(model), 3 + trial, rng);
    Rod rod("stem", model, drawn, Material{2e-3, 0.01, 0.0});
    const InverseStaticsResult r = applyInverseStatics(rod, kGravity);
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_LT(r.relativeResidual, 1e-12);
    World world(kGravity);
    world.options().maxStep = 0.01;
    world.addRod(rod);
    world.advanceTo(5.0);
    EXPECT_LE(maxDisplacement(world.rod(0), drawn), kStillTol * drawn.length())
        << rodModelName(model) << " trial " << trial << ": " << r.message;
  }
}

TEST_P(StandsAsDrawn, AnImpulseDecaysBackToTheDrawnShape) {
  // An impulse applied to the rod decays back to the drawn shape within 1e-3 L.
  constexpr double kReturnTol = 1e-3;
  std::mt19937 rng(12);
  const RodModel model = GetParam();
  const AngleBasisCurve drawn = randomDrawn(toCurveModel(model), 4, rng);
  // Internal damping mu = 0.01 s: the first mode (omega ~ 3.5 sqrt(EI/(rhoS L^4)) ~ 50 rad/s)
  // has a damping ratio ~ mu omega / 2 ~ 0.25, so 6 s is many decay times.
  Rod rod("stem", model, drawn, Material{5e-3, 0.01, 0.01});
  ASSERT_TRUE(applyInverseStatics(rod, kGravity).ok);
  World world(kGravity);
  world.options().maxStep = 0.005;
  world.addRod(rod);
  PointForce kick;
  kick.s = drawn.length();
  kick.force = Vec2(0.05, 0.0);  // 0.05 N for 0.05 s at the tip: a visible swing
  kick.from = 0.0;
  kick.to = 0.05;
  world.addPointForce(kick);
  world.advanceTo(0.3);
  EXPECT_GT(maxDisplacement(world.rod(0), drawn), 0.01 * drawn.length()) << "the kick moved it";
  world.advanceTo(6.0);
  EXPECT_LE(maxDisplacement(world.rod(0), drawn), kReturnTol * drawn.length());
}

INSTANTIATE_TEST_SUITE_P(AllModels, StandsAsDrawn,
                         ::testing::Values(RodModel::SuperClothoid, RodModel::SuperCircle,
                                           RodModel::RigidChain),
                         [](const auto& info) {
                           std::string name(rodModelName(info.param));
                           std::erase(name, '-');
                           return name;
                         });

// Perturb the curvatures of a rod standing by inverse statics at EI = factor x threshold and
// return (final deviation) / (initial deviation) after `seconds`.
double perturbationGrowth(double factor, double seconds) {
  // An upright stem leaning a little, 4 clothoid elements.
  const AngleBasisCurve drawn(CurveModel::Clothoid, Vec2(0, 0), M_PI / 2 - 0.2,
                              {0.1, 0.1, 0.1, 0.1}, {0.5, 1.0, 0.5, 0.0, -0.5});
  Rod probe("stem", RodModel::SuperClothoid, drawn, Material{1.0, 0.01});
  const double threshold = analyzeStability(probe, kGravity).threshold;
  // Light internal damping: with it, a stable equilibrium visibly decays within the run,
  // while an unstable one still grows (damping cannot stabilise a negative stiffness).
  Rod rod("stem", RodModel::SuperClothoid, drawn, Material{factor * threshold * 0.01, 0.01, 0.02});
  InverseStaticsOptions strict;
  strict.strict = true;
  const InverseStaticsResult r = applyInverseStatics(rod, kGravity, strict);
  EXPECT_EQ(r.ok, factor > 1.0) << r.message;
  if (!r.ok) {  // strict refused: apply the rest shape with the same material anyway
    InverseStaticsOptions loose;
    loose.safety = 1.0 + 1e-9;
    // Build the equilibrium by hand at the unstable stiffness: c_rest = c_d - K^-1 f_g.
    const Eigen::VectorXd f = rod.evaluate(kGravity, 0.0).force;
    const auto m = static_cast<Eigen::Index>(rod.coordinateCount());
    const Eigen::VectorXd rest =
        rod.coordinates().head(m) - rod.stiffness().topLeftCorner(m, m).ldlt().solve(f.head(m));
    rod.setRestCoordinates(rest);
  }
  Eigen::VectorXd q = rod.coordinates();
  const Eigen::VectorXd qd = q;
  q[2] += 1e-3;  // perturb the middle nodal curvature by 1e-3 / m
  rod.setState(q, Eigen::VectorXd::Zero(q.size()));
  World world(kGravity);
  world.options().maxStep = 0.002;
  world.addRod(rod);
  const double start = maxDisplacement(world.rod(0), drawn);
  world.advanceTo(seconds);
  return maxDisplacement(world.rod(0), drawn) / start;
}

TEST(Stability, ThresholdIsSharpInSimulation) {
  // At 1.1x the computed threshold a small perturbation decays, at 0.9x it grows.
  EXPECT_LT(perturbationGrowth(1.1, 6.0), 0.5);
  EXPECT_GT(perturbationGrowth(0.9, 6.0), 2.0);
}

TEST(InverseStatics, RaisesStiffnessWithTheSafetyFactorOrRefusesWhenStrict) {
  const AngleBasisCurve drawn(CurveModel::Clothoid, Vec2(0, 0), M_PI / 2, {0.25, 0.25},
                              {0.0, 1.0, 2.0});
  Rod soft("soft", RodModel::SuperClothoid, drawn, Material{1e-7, 0.01});
  const InverseStaticsResult raised = applyInverseStatics(soft, kGravity);
  ASSERT_TRUE(raised.ok);
  EXPECT_TRUE(raised.stiffnessRaised);
  EXPECT_NEAR(soft.material().bendingStiffness, 1.5 * raised.stability.threshold * 0.01, 1e-15);
  EXPECT_NEAR(analyzeStability(soft, kGravity).margin, 1.5, 1e-9);
  Rod soft2("soft", RodModel::SuperClothoid, drawn, Material{1e-7, 0.01});
  InverseStaticsOptions strict;
  strict.strict = true;
  const InverseStaticsResult refused = applyInverseStatics(soft2, kGravity, strict);
  EXPECT_FALSE(refused.ok);
  EXPECT_NE(refused.message.find("threshold"), std::string::npos);
  EXPECT_DOUBLE_EQ(soft2.material().bendingStiffness, 1e-7);
}

TEST(InverseStatics, RejectsAFreeBase) {
  const AngleBasisCurve drawn(CurveModel::Clothoid, Vec2(0, 0), 1.0, {0.25}, {0.0, 1.0});
  LeftEnd free;
  free.angle.mode = EndMode::Free;
  Rod rod("r", RodModel::SuperClothoid, drawn, Material{}, free);
  EXPECT_THROW(applyInverseStatics(rod, kGravity), std::invalid_argument);
}

}  // namespace
}  // namespace sc
