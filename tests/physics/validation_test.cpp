// Validation against the continuous elastica (docs/DESIGN.md, How claims are checked):
// end-moment circle, heavy cantilever (shooting BVP), natural frequencies measured from
// simulated motion, pendulum, free fall, energy behaviour.
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "superclothoid/physics/rod.h"
#include "superclothoid/physics/statics.h"
#include "superclothoid/physics/world.h"
#include "test_rods.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::physics;
namespace {

constexpr double kG = 9.81;

// ---- End moment: a uniform moment M rolls a clamped rod into an arc of radius EI / M. ----
TEST(Validation, EndMomentRollsClampedRodIntoExactCircle) {
  constexpr double kCircleTol = 1e-9;  // exact in the model: rounding plus Newton tolerance
  const double EI = 0.02, L = 1.0, moment = 0.05;  // radius 0.4: more than a full turn
  const double R = EI / moment;
  for (RodModel model : {RodModel::SuperClothoid, RodModel::SuperCircle})
    for (std::size_t N : {1u, 3u, 7u}) {
      Rod rod("r", model, test::straightShape(model, N, L), Material{EI, 0.1, 0, 0, 0});
      StaticsOptions options;
      options.loads.push_back({L, Vec2(0, 0), moment});
      const StaticsResult res = solveStatics(rod, Vec2(0, 0), 0.0, options);
      ASSERT_TRUE(res.converged) << res.message;
      for (double s : {0.25 * L, 0.5 * L, L}) {
        const Vec2 exact(R * std::sin(s / R), R * (1.0 - std::cos(s / R)));
        EXPECT_LT((rod.position(s) - exact).norm(), kCircleTol)
            << rodModelName(model) << " N=" << N << " s=" << s;
      }
    }
  // The rigid chain cannot represent a circle exactly; discretely each joint (and the root
  // spring) turns by M l_bar / EI.
  Rod chain("c", RodModel::RigidChain, test::straightShape(RodModel::RigidChain, 4, L),
            Material{EI, 0.1, 0, 0, 0});
  StaticsOptions options;
  options.loads.push_back({L, Vec2(0, 0), moment});
  ASSERT_TRUE(solveStatics(chain, Vec2(0, 0), 0.0, options).converged);
  for (Eigen::Index j = 0; j < 3; ++j)
    EXPECT_NEAR(chain.coordinates()[j], moment * 0.25 / EI, 1e-10);
  EXPECT_NEAR(chain.coordinates()[3], moment * 0.125 / EI, 1e-10);
}

// ---- Heavy cantilever: EI theta'' = rhoS g (L - s) cos theta, theta(0) = 0, theta'(L) = 0.
struct ElasticaTip {
  Vec2 tip;
  double rootCurvature;
};

// Shooting on theta'(0) with RK4 (4000 steps: error ~1e-13) and Newton on theta'(L).
ElasticaTip heavyCantilever(double alpha) {  // alpha = rhoS g L^3 / EI, L = 1
  auto integrate = [alpha](double k0, Vec2* tip) {
    using State = std::array<double, 4>;  // theta, theta', x, y
    auto rhs = [alpha](double s, const State& y) {
      return State{y[1], alpha * (1.0 - s) * std::cos(y[0]), std::cos(y[0]), std::sin(y[0])};
    };
    State y{0.0, k0, 0.0, 0.0};
    const int steps = 4000;
    const double h = 1.0 / steps;
    for (int i = 0; i < steps; ++i) {
      const double s = i * h;
      const State k1 = rhs(s, y);
      State t;
      for (int j = 0; j < 4; ++j) t[j] = y[j] + 0.5 * h * k1[j];
      const State k2 = rhs(s + 0.5 * h, t);
      for (int j = 0; j < 4; ++j) t[j] = y[j] + 0.5 * h * k2[j];
      const State k3 = rhs(s + 0.5 * h, t);
      for (int j = 0; j < 4; ++j) t[j] = y[j] + h * k3[j];
      const State k4 = rhs(s + h, t);
      for (int j = 0; j < 4; ++j) y[j] += h / 6.0 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    }
    if (tip) *tip = Vec2(y[2], y[3]);
    return y[1];
  };
  double k = -0.5 * alpha;  // the small-deflection root curvature
  for (int it = 0; it < 60; ++it) {
    const double f = integrate(k, nullptr);
    const double d = 1e-7 * (1 + std::abs(k));
    const double df = (integrate(k + d, nullptr) - integrate(k - d, nullptr)) / (2 * d);
    double step = f / df;
    if (std::abs(step) > 1.0) step = std::copysign(1.0, step);
    k -= step;
    if (std::abs(f) < 1e-14) break;
  }
  ElasticaTip out{};
  out.rootCurvature = k;
  integrate(k, &out.tip);
  return out;
}

Vec2 staticTip(RodModel model, std::size_t N, double alpha) {
  const double EI = 1.0, L = 1.0, rhoS = alpha * EI / (kG * L * L * L);
  Rod rod("cantilever", model, test::straightShape(model, N, L), Material{EI, rhoS, 0, 0, 0});
  rod.setRestCoordinates(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(rod.coordinateCount())));
  const StaticsResult res = solveStatics(rod, Vec2(0, -kG));
  EXPECT_TRUE(res.converged) << res.message;
  return rod.position(L);
}

TEST(Validation, ElasticaReferenceMatchesSmallDeflectionLimit) {
  // Tip sag rhoS g L^4 / (8 EI) for small alpha; relative correction O(alpha^2).
  const ElasticaTip tip = heavyCantilever(1e-4);
  EXPECT_NEAR(-tip.tip.y() / (1e-4 / 8.0), 1.0, 1e-6);
}

TEST(Validation, HeavyCantileverSuperClothoidN5WithinTenThousandthOfLength) {
  constexpr double kTipTol = 1e-4;  // x L: the N = 5 super-clothoid's tip against the elastica BVP
  for (double alpha : {1.0, 10.0}) {
    const ElasticaTip ref = heavyCantilever(alpha);
    const Vec2 tip = staticTip(RodModel::SuperClothoid, 5, alpha);
    const double err = (tip - ref.tip).norm();
    std::printf("alpha %4.1f: elastica tip (%.9f, %.9f), N=5 clothoid error %.3e L\n", alpha,
                ref.tip.x(), ref.tip.y(), err);
    EXPECT_LT(err, kTipTol) << "alpha " << alpha;
  }
}

TEST(Validation, SuperClothoidTenTimesMoreAccurateThanSuperCircle) {
  // The claim of the paper (section 5, Fig. 7) as a test: at N = 2..8 the super-clothoid tip
  // error is at least 10x smaller than the super-circle's.
  constexpr double kRatio = 10.0;
  for (double alpha : {1.0, 10.0}) {
    const ElasticaTip ref = heavyCantilever(alpha);
    for (std::size_t N = 2; N <= 8; ++N) {
      const double eClothoid = (staticTip(RodModel::SuperClothoid, N, alpha) - ref.tip).norm();
      const double eCircle = (staticTip(RodModel::SuperCircle, N, alpha) - ref.tip).norm();
      const double eChain = (staticTip(RodModel::RigidChain, N, alpha) - ref.tip).norm();
      std::printf("alpha %4.1f N=%zu tip error: clothoid %.3e circle %.3e chain %.3e ratio %.1f\n",
                  alpha, N, eClothoid, eCircle, eChain, eCircle / eClothoid);
      EXPECT_GT(eCircle, kRatio * eClothoid) << "alpha " << alpha << " N=" << N;
    }
  }
}

TEST(Validation, DampedCantileverSettlesOnTheStaticState) {
  // Released straight with internal damping, the rod must come to rest on the equilibrium
  // found by the static solve.
  constexpr double kSettleTol = 1e-6;  // m: residual motion after 4 s, decay e^-30
  const double alpha = 1.0, EI = 1.0, L = 1.0, rhoS = alpha * EI / (kG * L * L * L);
  const Vec2 ref = staticTip(RodModel::SuperClothoid, 5, alpha);
  World world(Vec2(0, -kG));
  Rod rod("cantilever", RodModel::SuperClothoid, test::straightShape(RodModel::SuperClothoid, 5, L),
          Material{EI, rhoS, 0.15, 0, 0});
  world.addRod(rod);
  world.options().maxStep = 1e-3;
  world.advanceTo(4.0);
  EXPECT_LT((world.rod(0).position(L) - ref).norm(), kSettleTol);
}

// ---- Natural frequencies measured from the motion. ----
// Times where a sampled signal crosses zero (linear interpolation).
std::vector<double> zeroCrossings(const std::vector<double>& t, const std::vector<double>& y) {
  std::vector<double> out;
  for (std::size_t i = 1; i < y.size(); ++i)
    if ((y[i - 1] < 0) != (y[i] < 0))
      out.push_back(t[i - 1] + (t[i] - t[i - 1]) * y[i - 1] / (y[i - 1] - y[i]));
  return out;
}

double measuredFrequency(int mode, double h, double periods) {
  const double EI = 1.0, rhoS = 1.0, L = 1.0;
  Rod rod("beam", RodModel::SuperClothoid, test::straightShape(RodModel::SuperClothoid, 4, L),
          Material{EI, rhoS, 0, 0, 0});
  // The mode shape of the linearized discrete system (K x = lambda M x at rest) as the
  // initial shape; the frequency itself is measured from the simulated motion.
  const auto m = static_cast<Eigen::Index>(rod.coordinateCount());
  const Eigen::MatrixXd M = rod.evaluate(Vec2(0, 0)).mass.topLeftCorner(m, m);
  const Eigen::MatrixXd K = rod.stiffness().topLeftCorner(m, m);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(K, M);
  Eigen::VectorXd shape = eig.eigenvectors().col(mode);
  shape *= 1e-4 / shape.cwiseAbs().maxCoeff();  // small amplitude: linear regime
  Eigen::VectorXd q = rod.coordinates();
  q.head(m) = shape;
  rod.setState(q, Eigen::VectorXd::Zero(q.size()));
  rod.setRestCoordinates(Eigen::VectorXd::Zero(m));
  World world(Vec2(0, 0));
  world.addRod(rod);
  world.options().adaptive = false;
  world.options().maxStep = h;
  const double period = 2 * std::numbers::pi / std::sqrt(eig.eigenvalues()[mode]);
  std::vector<double> ts, ys;
  const int steps = static_cast<int>(periods * period / h);
  for (int i = 0; i < steps; ++i) {
    std::string why;
    EXPECT_TRUE(world.tryStep(h, &why)) << why;
    ts.push_back(world.time());
    ys.push_back(world.rod(0).coordinates()[0]);  // root curvature
  }
  const std::vector<double> z = zeroCrossings(ts, ys);
  EXPECT_GE(z.size(), 3u);
  // Half a period between consecutive crossings.
  return std::numbers::pi * static_cast<double>(z.size() - 1) / (z.back() - z.front());
}

TEST(Validation, CantileverNaturalFrequenciesFromSimulatedMotion) {
  constexpr double kMode1Tol = 5e-4;  // 0.05% for beta_1 at N = 4 (the stepping's share: below)
  constexpr double kMode2Tol = 5e-3;  // 0.5% for beta_2
  const double w1 = 1.875104 * 1.875104, w2 = 4.694091 * 4.694091;  // EI = rhoS = L = 1
  // Backward-Euler-like stiffness: frequency error (omega h)^2 / 3 = 4e-7 and 7e-6.
  const double f1 = measuredFrequency(0, 2e-4, 3.0);
  const double f2 = measuredFrequency(1, 5e-5, 3.0);
  std::printf("omega_1 %.6f (theory %.6f, rel %.2e), omega_2 %.6f (theory %.6f, rel %.2e)\n", f1,
              w1, f1 / w1 - 1, f2, w2, f2 / w2 - 1);
  EXPECT_NEAR(f1 / w1, 1.0, kMode1Tol);
  EXPECT_NEAR(f2 / w2, 1.0, kMode2Tol);
}

// ---- Pendulum: a stiff rod hanging from a pivot with a free angle. ----
double pendulumPeriod(RodModel model, std::size_t N) {
  const double L = 1.0;
  LeftEnd pivot;
  pivot.angle.mode = EndMode::Free;
  const double amplitude = 0.02;
  Rod rod("pendulum", model, test::straightShape(model, N, L, -0.5 * std::numbers::pi + amplitude),
          Material{1e3, 0.1, 0, 0, 0}, pivot);
  World world(Vec2(0, -kG));
  world.addRod(rod);
  world.options().adaptive = false;
  const double h = 5e-4;
  std::vector<double> ts, ys;
  for (int i = 0; i < 8000; ++i) {  // 4 s: about 2.4 periods
    std::string why;
    EXPECT_TRUE(world.tryStep(h, &why)) << why;
    ts.push_back(world.time());
    ys.push_back(world.rod(0).position(L).x());
  }
  const std::vector<double> z = zeroCrossings(ts, ys);
  return 2.0 * (z.back() - z.front()) / static_cast<double>(z.size() - 1);
}

TEST(Validation, PendulumSwingsWithRigidRodPeriod) {
  constexpr double kPeriodTol = 5e-3;  // 0.5% of the period; amplitude correction 2.5e-5
  const double T = 2 * std::numbers::pi * std::sqrt(2.0 / (3.0 * kG));
  for (auto [model, N] : {std::pair{RodModel::RigidChain, std::size_t{1}},
                          std::pair{RodModel::SuperClothoid, std::size_t{3}},
                          std::pair{RodModel::SuperCircle, std::size_t{3}}}) {
    const double measured = pendulumPeriod(model, N);
    std::printf("%s pendulum period %.6f s (rigid %.6f, rel %.2e)\n",
                std::string(rodModelName(model)).c_str(), measured, T, measured / T - 1);
    EXPECT_NEAR(measured / T, 1.0, kPeriodTol) << rodModelName(model);
  }
}

// ---- Free fall: the centre of mass accelerates at g. ----
TEST(Validation, FreeFallCentreOfMassAcceleratesAtG) {
  const Vec2 g(0.7, -kG);
  // Rigid motion (rest = drawn): gravity is exactly M times the uniform acceleration.
  {
    constexpr double kExactTol = 1e-9;
    World world(g);
    world.addRod(Rod("falling", RodModel::SuperClothoid,
                     test::curvedShape(RodModel::SuperClothoid, 4), Material{0.01, 0.1, 0, 0, 0},
                     test::freeEnd()));
    world.options().adaptive = false;
    world.options().maxStep = 1e-3;
    const Vec2 c0 = world.rod(0).centerOfMass();
    const int steps = 200;
    for (int i = 0; i < steps; ++i) ASSERT_TRUE(world.tryStep(1e-3, nullptr));
    // Symplectic Euler: c_n = c_0 + g h^2 n (n + 1) / 2.
    const Vec2 expected = c0 + g * (1e-6 * steps * (steps + 1) / 2.0);
    EXPECT_LT((world.rod(0).centerOfMass() - expected).norm(), kExactTol);
  }
  // A flexing rod (rest straight, drawn curved): internal forces do not move the centre of
  // mass; a quadratic fit of its path gives g to O(h).
  {
    constexpr double kFitTol = 2e-3;  // relative; h = 1e-4 over 0.3 s
    World world(g);
    Rod rod("flexing", RodModel::SuperClothoid, test::curvedShape(RodModel::SuperClothoid, 4),
            Material{0.01, 0.1, 0, 0, 0}, test::freeEnd());
    rod.setRestCoordinates(Eigen::VectorXd::Zero(5));
    world.addRod(rod);
    world.options().adaptive = false;
    const double h = 1e-4;
    Eigen::MatrixXd A(3000, 3);
    Eigen::MatrixXd Y(3000, 2);
    for (int i = 0; i < 3000; ++i) {
      ASSERT_TRUE(world.tryStep(h, nullptr));
      const double t = world.time();
      A.row(i) << 1.0, t, t * t;
      Y.row(i) = world.rod(0).centerOfMass().transpose();
    }
    const Eigen::MatrixXd coef = A.colPivHouseholderQr().solve(Y);
    const Vec2 acc(2 * coef(2, 0), 2 * coef(2, 1));
    EXPECT_LT((acc - g).norm() / g.norm(), kFitTol) << acc.transpose();
  }
}

// ---- Energy: without damping or forcing, total energy never increases. ----
TEST(Validation, TotalEnergyNeverIncreasesWithoutDamping) {
  for (RodModel model : {RodModel::SuperClothoid, RodModel::SuperCircle, RodModel::RigidChain}) {
    const double alpha = 10.0, EI = 1.0, L = 1.0, rhoS = alpha * EI / (kG * L * L * L);
    World world(Vec2(0, -kG));
    world.addRod(
        Rod("cantilever", model, test::straightShape(model, 4, L), Material{EI, rhoS, 0, 0, 0}));
    world.options().adaptive = false;
    const double h = 1e-3;
    auto total = [&] {
      const RodDynamics d = world.evaluate(0);
      return d.kineticEnergy + d.elasticEnergy + d.gravityEnergy;
    };
    double previous = total();
    const double scale = rhoS * kG * L * L;  // J: the gravity energy scale
    double worstIncrease = -1e300, e0 = previous, highest = previous;
    for (int i = 0; i < 10000; ++i) {  // 10 s of large motion (tip swings ~0.8 L)
      ASSERT_TRUE(world.tryStep(h, nullptr));
      const double e = total();
      worstIncrease = std::max(worstIncrease, e - previous);
      highest = std::max(highest, e);
      previous = e;
    }
    std::printf("%s: energy %.6e -> %.6e J, largest one-step change %.3e J\n",
                std::string(rodModelName(model)).c_str(), e0, previous, worstIncrease);
    // Never above the starting energy (rounding of energies of size `scale`: 1e-12).
    EXPECT_LE(highest - e0, 1e-12 * scale) << rodModelName(model);
    if (model == RodModel::RigidChain) {
      // The chain's joints are weak next to gravity here, so its motion is mostly the
      // explicit (symplectic-Euler) part of the scheme, whose energy oscillates by O(h) from
      // step to step while decreasing overall: measured 4.7e-6 J at h = 1e-3.
      EXPECT_LE(worstIncrease, 2e-5 * scale);
    } else {
      // Super-clothoid and super-circle: every single step dissipates (measured <= -2e-6 J).
      EXPECT_LE(worstIncrease, 1e-12 * scale) << rodModelName(model);
    }
    EXPECT_LT(previous, e0);
  }
}

}  // namespace
}  // namespace sc
