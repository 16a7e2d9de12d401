// The implicit midpoint integrator (docs/DESIGN.md, Time stepping) against the numbers of
// issue 15: energy of an undamped heavy swing, period and amplitude of mode 1, the damping
// one sets against the damping one sees, a free spinning ring, and the adaptive step on a stiff
// cantilever. Truths: the energy at t = 0 and the static equilibrium (solveStatics), the
// Euler-Bernoulli mode-1 frequency, the same run at a 20x smaller step, a 1e-4 s reference.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "superclothoid/physics/contact.h"
#include "superclothoid/physics/statics.h"
#include "superclothoid/physics/world.h"
#include "test_rods.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::physics;
namespace {

constexpr double kG = 9.81;
// The heavy cantilever: L = 0.4 m, rhoS = 0.02 kg/m, rhoS g L^3 / EI = 10, N = 4.
constexpr double kLength = 0.4;
constexpr double kRhoS = 0.02;
const double kHeavyEI = kRhoS * kG * std::pow(kLength, 3) / 10.0;

Rod cantilever(double EI, double damping = 0.0, std::size_t N = 4) {
  return Rod("cantilever", RodModel::SuperClothoid,
             test::straightShape(RodModel::SuperClothoid, N, kLength),
             Material{EI, kRhoS, damping, 0.0, 0.0});
}

double totalEnergy(const World& w) {
  const RodDynamics d = w.evaluate(0);
  return d.kineticEnergy + d.elasticEnergy + d.gravityEnergy;
}

World worldWith(Rod rod, Integrator integrator, double h, bool adaptive, double g = kG) {
  World w(Vec2(0.0, -g));
  w.addRod(std::move(rod));
  w.options().integrator = integrator;
  w.options().maxStep = h;
  w.options().adaptive = adaptive;
  return w;
}

// The largest |E(t) - E0| over 5 s at fixed steps of h, relative to the swing's energy scale
// E0 - E_equilibrium.
double swingEnergyError(Integrator integrator, double h) {
  Rod rest = cantilever(kHeavyEI);
  const StaticsResult eq = solveStatics(rest, Vec2(0.0, -kG));
  EXPECT_TRUE(eq.converged) << eq.message;
  World w = worldWith(cantilever(kHeavyEI), integrator, h, false);
  const double e0 = totalEnergy(w);
  const double scale = e0 - eq.potential;
  double worst = 0.0;
  for (int k = 1; k <= 300; ++k) {
    w.advanceTo(k / 60.0);
    worst = std::max(worst, std::abs(totalEnergy(w) - e0) / scale);
  }
  return worst;
}

TEST(Midpoint, UndampedHeavySwingKeepsItsEnergyAtOneSixtieth) {
  // Issue 15: within 2% of E0 - E_eq over 5 s at 1/60 s (measured 0.10%); the semi-implicit
  // scheme loses 93% of it (the table).
  constexpr double kEnergyTol = 0.02;
  const double midpoint = swingEnergyError(Integrator::Midpoint, 1.0 / 60.0);
  EXPECT_LT(midpoint, kEnergyTol);
  const double semi = swingEnergyError(Integrator::SemiImplicit, 1.0 / 60.0);
  EXPECT_GT(semi, 0.9);
  RecordProperty("midpoint_energy_error", std::to_string(midpoint));
  std::printf("heavy swing, 1/60 s, 5 s: energy error midpoint %.4f, semi-implicit %.4f\n",
              midpoint, semi);
}

// Mode 1 of the gravity-free cantilever, started from the shape of a uniform load (curvature
// ~ (L - s)^2, ~99% mode 1) with a tip deflection of 1e-3 L. Returns the period and the
// amplitude ratio (largest |tip y| over the last period / over the first).
struct ModeRun {
  double period = 0.0;
  double amplitudeRatio = 0.0;
  double decayRate = 0.0;  // 1/s, least-squares slope of ln |peaks|
};

ModeRun modeOne(Integrator integrator, double h, double damping, double duration) {
  Rod rod = cantilever(kHeavyEI, damping);
  Eigen::VectorXd q = rod.coordinates();
  const std::vector<double>& s = rod.nodeAbscissae();
  // Uniform load shape: kappa(s) = k (L - s)^2; tip deflection k L^4 / 4.
  const double k = 1e-3 * kLength / (0.25 * std::pow(kLength, 4));
  for (std::size_t j = 0; j < rod.coordinateCount(); ++j)
    q[static_cast<Eigen::Index>(j)] = k * std::pow(kLength - s[j], 2);
  rod.setState(q, rod.velocities());
  World w = worldWith(std::move(rod), integrator, h, false, 0.0);
  std::vector<double> crossings, peaks, peakTimes;
  double prev = w.rod(0).position(kLength).y(), prevPrev = prev, tPrev = 0.0;
  const int steps = static_cast<int>(std::lround(duration / h));
  for (int i = 1; i <= steps; ++i) {
    w.advanceTo(i * h);
    const double y = w.rod(0).position(kLength).y();
    if (prev > 0.0 && y <= 0.0) crossings.push_back(tPrev + h * prev / (prev - y));
    if (i >= 2 && std::abs(prev) >= std::abs(prevPrev) && std::abs(prev) > std::abs(y)) {
      // Parabola through the three samples around a peak of |y|.
      const double a = std::abs(prevPrev), b = std::abs(prev), c = std::abs(y);
      const double den = a - 2 * b + c;
      const double x = den != 0.0 ? 0.5 * (a - c) / den : 0.0;
      peaks.push_back(b - 0.25 * (a - c) * x);
      peakTimes.push_back(tPrev + x * h);
    }
    prevPrev = prev;
    prev = y;
    tPrev = w.time();
  }
  ModeRun r;
  if (crossings.size() >= 2)
    r.period = (crossings.back() - crossings.front()) / double(crossings.size() - 1);
  if (peaks.size() >= 4) {
    r.amplitudeRatio =
        std::max(peaks[peaks.size() - 1], peaks[peaks.size() - 2]) / std::max(peaks[0], peaks[1]);
    double st = 0, sy = 0, stt = 0, sty = 0;
    const double n = double(peaks.size());
    for (std::size_t i = 0; i < peaks.size(); ++i) {
      const double ly = std::log(peaks[i]);
      st += peakTimes[i];
      sy += ly;
      stt += peakTimes[i] * peakTimes[i];
      sty += peakTimes[i] * ly;
    }
    r.decayRate = -(n * sty - st * sy) / (n * stt - st * st);
  }
  return r;
}

TEST(Midpoint, ModeOnePeriodAndAmplitudeAtOneThirtieth) {
  // Euler-Bernoulli: omega_1 = 1.8751^2 sqrt(EI / (rhoS L^4)). Issue 15: period within 0.5%
  // (midpoint's phase error (omega h)^2 / 12 = 0.28% at omega h = 0.18, N = 4 adds ~0.1%),
  // amplitude after 10 s >= 90% (the midpoint rule does not damp a linear mode).
  constexpr double kPeriodTol = 0.005;
  constexpr double kAmplitudeMin = 0.9;
  const double omega =
      std::pow(1.875104068711961, 2) * std::sqrt(kHeavyEI / (kRhoS * std::pow(kLength, 4)));
  const double period = 2.0 * std::numbers::pi / omega;
  const ModeRun r = modeOne(Integrator::Midpoint, 1.0 / 30.0, 0.0, 10.0);
  std::printf("mode 1 at 1/30 s: period %.5f s (theory %.5f, %+.3f%%), amplitude after 10 s %.4f\n",
              r.period, period, 100 * (r.period / period - 1), r.amplitudeRatio);
  EXPECT_NEAR(r.period / period, 1.0, kPeriodTol);
  EXPECT_GE(r.amplitudeRatio, kAmplitudeMin);
}

TEST(Midpoint, TheDampingSetIsTheDampingSeen) {
  // Stiffness-proportional damping mu K: mode 1 decays at mu omega^2 / 2. Issue 15: the rate
  // at 1/60 s within 10% of the rate at 1/1200 s.
  constexpr double kRateTol = 0.10;
  const double omega =
      std::pow(1.875104068711961, 2) * std::sqrt(kHeavyEI / (kRhoS * std::pow(kLength, 4)));
  const double mu = 0.04 / omega;  // damping ratio 2%
  const ModeRun fine = modeOne(Integrator::Midpoint, 1.0 / 1200.0, mu, 5.0);
  const ModeRun coarse = modeOne(Integrator::Midpoint, 1.0 / 60.0, mu, 5.0);
  const ModeRun semi = modeOne(Integrator::SemiImplicit, 1.0 / 60.0, mu, 5.0);
  std::printf("decay rate set %.4f /s: seen %.4f (1/1200 s), %.4f (1/60 s), semi-implicit %.4f\n",
              0.5 * mu * omega * omega, fine.decayRate, coarse.decayRate, semi.decayRate);
  EXPECT_NEAR(coarse.decayRate / fine.decayRate, 1.0, kRateTol);
}

// A free ring of radius R spinning at omega about its centre of mass (at rest), no gravity.
TEST(Midpoint, FreeSpinningRingKeepsItsEnergyAndItsCentre) {
  constexpr double kEnergyTol = 0.01;  // issue 15
  constexpr double kCentreTol = 5e-3;  // m in 2 s, issue 15
  const double R = 0.1, omega = 10.0;
  const std::size_t N = 8;
  const double L = 2.0 * std::numbers::pi * R;
  const AngleBasisCurve shape(CurveModel::Clothoid, Vec2(0, 0), 0.0, std::vector<double>(N, L / N),
                              std::vector<double>(N + 1, 1.0 / R));
  Rod rod("ring", RodModel::SuperClothoid, shape, Material{1e-3, 0.01, 0.0, 0.0, 0.0},
          test::freeEnd());
  Eigen::VectorXd v = Eigen::VectorXd::Zero(rod.size());
  v[rod.angleIndex()] = omega;
  v[rod.xIndex()] = omega * R;  // the centre (0, R) at rest: r0' = -omega x (c - r0)
  rod.setState(rod.coordinates(), v);
  World w = worldWith(std::move(rod), Integrator::Midpoint, 1.0 / 30.0, false, 0.0);
  const double e0 = totalEnergy(w);
  // The centre as the mean of 4000 points uniform in arc length (independent of the
  // quadrature the integrator's correction uses; the ring is uniform).
  auto centreOf = [](const Rod& r) {
    const std::vector<Vec2> pts = r.sample(4001);
    Vec2 sum(0, 0);
    for (std::size_t k = 0; k + 1 < pts.size(); ++k) sum += 0.5 * (pts[k] + pts[k + 1]);
    return Vec2(sum / double(pts.size() - 1));
  };
  const Vec2 c0 = centreOf(w.rod(0));
  double energy = 0.0, centre = 0.0;
  for (int k = 1; k <= 60; ++k) {
    w.advanceTo(k / 30.0);
    energy = std::max(energy, std::abs(totalEnergy(w) / e0 - 1.0));
    centre = std::max(centre, (centreOf(w.rod(0)) - c0).norm());
  }
  std::printf("spinning ring, 1/30 s, 2 s: energy %.4f%%, centre moved %.3f mm\n", 100 * energy,
              1e3 * centre);
  EXPECT_LT(energy, kEnergyTol);
  EXPECT_LT(centre, kCentreTol);
}

TEST(Midpoint, ClosedLoopUnderConstraintsKeepsItsEnergy) {
  // The same ring closed by G2 loop constraints (constraints.h) and spinning: the constraint
  // solver acts on the mean velocity (SHAKE), its impulse is fed back into the midpoint
  // equation, and the end velocity is projected (RATTLE). Over 2 s at 1/30 s the energy stays
  // within 2% (measured 0.95%; 0.0027% at 1/100 s; the semi-implicit scheme loses 50%) and the
  // seam is closed to 1e-9 L.
  constexpr double kEnergyTol = 0.02;
  constexpr double kClosureTol = 1e-9;
  const double R = 0.1, omega = 10.0;
  const std::size_t N = 8;
  const double L = 2.0 * std::numbers::pi * R;
  const AngleBasisCurve shape(CurveModel::Clothoid, Vec2(0, 0), 0.0, std::vector<double>(N, L / N),
                              std::vector<double>(N + 1, 1.0 / R));
  Rod rod("ring", RodModel::SuperClothoid, shape, Material{1e-3, 0.01, 0.0, 0.0, 0.0},
          test::freeEnd());
  Eigen::VectorXd v = Eigen::VectorXd::Zero(rod.size());
  v[rod.angleIndex()] = omega;
  v[rod.xIndex()] = omega * R;
  rod.setState(rod.coordinates(), v);
  World w = worldWith(std::move(rod), Integrator::Midpoint, 1.0 / 30.0, false, 0.0);
  auto hook = std::make_shared<ConstraintContactHook>();
  for (const BilateralConstraint& c : loopConstraints(0, w.rod(0).curve(), 2))
    hook->addConstraint(c);
  hook->validate(w);
  w.addHook(hook);
  const double e0 = totalEnergy(w);
  double energy = 0.0, seam = 0.0;
  for (int k = 1; k <= 60; ++k) {
    w.advanceTo(k / 30.0);
    energy = std::max(energy, std::abs(totalEnergy(w) / e0 - 1.0));
    seam = std::max(seam, (w.rod(0).position(L) - w.rod(0).position(0.0)).norm());
  }
  std::printf("looped ring, 1/30 s, 2 s: energy %.4f%%, seam %.1e L\n", 100 * energy, seam / L);
  EXPECT_LT(energy, kEnergyTol);
  EXPECT_LT(seam, kClosureTol * L);
}

TEST(Midpoint, EnergyPassMatchesTheFullEvaluation) {
  // The energy guard's pass (Rod::motionEnergy: no Jacobians) against Rod::evaluate's
  // 1/2 v^T M v and gravity energy, the second velocity's 1/2 u^T M u against M from
  // evaluate, and the centroid against Rod::centerOfMass (16-point Gauss on the exact
  // positions), on bent rods of the three models with every coordinate moving. All are
  // quadratures of the same integrals (each within 1e-10 relative, rod.h), so they agree to
  // 1e-10 of the energy and 1e-10 L of the centre.
  constexpr double kRelTol = 1e-10;
  for (RodModel model : {RodModel::SuperClothoid, RodModel::SuperCircle, RodModel::RigidChain}) {
    Rod rod("bent", model, test::straightShape(model, 5, kLength), Material{kHeavyEI, kRhoS},
            test::freeEnd());
    Eigen::VectorXd q = rod.coordinates(), v = rod.velocities();
    for (Eigen::Index k = 0; k < q.size(); ++k) {
      q[k] += 0.7 * std::sin(1.3 * double(k) + 0.4);
      v[k] = 2.0 * std::cos(0.9 * double(k) + 0.1);
    }
    rod.setState(q, v);
    const Vec2 g(0.3, -kG);
    const RodDynamics full = rod.evaluate(g, 0.0);
    Eigen::VectorXd u = v;
    for (Eigen::Index k = 0; k < u.size(); ++k) u[k] = 1.5 * std::sin(0.6 * double(k) - 0.2);
    const MotionEnergy pass = rod.motionEnergy(g, &u);
    EXPECT_NEAR(pass.kinetic, full.kineticEnergy, kRelTol * full.kineticEnergy)
        << rodModelName(model);
    const double otherKinetic = 0.5 * u.dot(full.mass * u);
    EXPECT_NEAR(pass.otherKinetic, otherKinetic, kRelTol * otherKinetic) << rodModelName(model);
    EXPECT_NEAR((pass.centroid - rod.centerOfMass()).norm(), 0.0, kRelTol * kLength)
        << rodModelName(model);
    // Without the second velocity: the same numbers, bit for bit (one pass, two sums).
    const MotionEnergy alone = rod.motionEnergy(g);
    EXPECT_EQ(alone.kinetic, pass.kinetic);
    EXPECT_EQ(alone.gravity, pass.gravity);
    EXPECT_EQ(rod.kineticEnergy(), pass.kinetic);
    EXPECT_EQ(rod.gravityEnergy(g), pass.gravity);
    EXPECT_NEAR(pass.gravity, full.gravityEnergy,
                kRelTol * (std::abs(full.gravityEnergy) + rod.mass() * kG * kLength))
        << rodModelName(model);
  }
}

TEST(Midpoint, AdaptiveStepFollowsTheStiffCantilever) {
  // EI 100x the heavy cantilever, dt = 1/30 s, adaptive with the default tolerance: the tip
  // follows a 1e-4 s reference within 10% of its sag over 1 s (issue 15).
  constexpr double kFollowTol = 0.1;
  const double EI = 100.0 * kHeavyEI;
  Rod eqRod = cantilever(EI);
  const StaticsResult eq = solveStatics(eqRod, Vec2(0.0, -kG));
  ASSERT_TRUE(eq.converged);
  const double sag = -eqRod.position(kLength).y();
  World adaptive = worldWith(cantilever(EI), Integrator::Midpoint, 1.0 / 30.0, true);
  World reference = worldWith(cantilever(EI), Integrator::Midpoint, 1e-4, false);
  double worst = 0.0;
  for (int k = 1; k <= 300; ++k) {
    const double t = k / 300.0;
    adaptive.advanceTo(t);
    reference.advanceTo(t);
    worst = std::max(
        worst, (adaptive.rod(0).position(kLength) - reference.rod(0).position(kLength)).norm());
  }
  std::printf(
      "stiff cantilever, adaptive from 1/30 s: tip error %.4f of the sag (%lld steps, %lld "
      "rejected)\n",
      worst / sag, adaptive.stats().steps, adaptive.stats().retries);
  EXPECT_LT(worst / sag, kFollowTol);
  EXPECT_GT(adaptive.stats().retries, 0);
}

// A world of rods of every kind, stepped on `threads` threads: clamped blades in a gust (the
// meadow), free rods falling with point forces (the centre-of-mass correction), a driven base
// (no energy guard while driven) and, with `ground`, a contact hook (the semi-implicit
// redo). 40 rods: three tasks of at most 16 (World::forEachRod).
World mixedWorld(Integrator integrator, int threads, bool driven, bool ground) {
  World w(Vec2(0.0, -kG));
  w.options().integrator = integrator;
  w.options().maxStep = 5e-3;
  w.options().threads = threads;
  Material grass{4e-4, 0.01, 0.01, 0.05, 0.0};
  for (int k = 0; k < 40; ++k) {
    const double len = 0.08 + 0.04 * (1.0 + std::sin(1.7 * k));
    const double angle = 0.5 * std::numbers::pi + 0.2 * std::sin(0.37 * k);
    LeftEnd end;
    if (k % 5 == 1) end = test::freeEnd();
    if (driven && k == 7) {
      end.angle.mode = EndMode::Driven;
      end.angle.motion = Motion::sine(angle, 0.2, 2.0);
    }
    const AngleBasisCurve shape(CurveModel::Clothoid, Vec2(0.01 * k, 0.05 * (k % 5 == 1)), angle,
                                std::vector<double>(4, len / 4), std::vector<double>(5, 1.0));
    w.addRod(Rod("rod" + std::to_string(k), RodModel::SuperClothoid, shape, grass, end));
    w.addDistributedForce({static_cast<std::size_t>(k), Vec2(0.05, 0.005), 0.05, 0.2});
    if (k % 5 == 1) w.addPointForce({static_cast<std::size_t>(k), len, Vec2(0.0, 0.01), 1e-4});
  }
  if (ground) {
    auto hook = std::make_shared<ConstraintContactHook>();
    hook->addObstacle(Obstacle::ground(0.0, 0.5));
    hook->validate(w);
    w.addHook(hook);
  }
  return w;
}

TEST(Threads, OneAndTwoThreadsGiveIdenticalStates) {
  // The rods' per-step work on worker threads (StepOptions::threads): the states, the step
  // sequence and the counters must be bit-identical to one thread (no sum depends on the
  // order the tasks finish in; the shared step's accept/reject decision is taken on the
  // calling thread from per-rod values).
  struct Case {
    Integrator integrator;
    bool driven, ground;
  };
  for (const Case c :
       {Case{Integrator::Midpoint, false, false}, Case{Integrator::Midpoint, true, false},
        Case{Integrator::Midpoint, false, true}, Case{Integrator::SemiImplicit, false, true}}) {
    World one = mixedWorld(c.integrator, 1, c.driven, c.ground);
    World two = mixedWorld(c.integrator, 2, c.driven, c.ground);
    one.advanceTo(0.3);
    two.advanceTo(0.3);
    const std::string what = std::string(integratorName(c.integrator)) +
                             (c.driven ? ", driven" : "") + (c.ground ? ", ground" : "");
    EXPECT_GE(one.stats().steps, 60) << what;  // 0.3 s at most 5 ms
    if (c.ground && c.integrator == Integrator::Midpoint) {
      EXPECT_GT(one.stats().semiImplicitFallbacks, 0) << what;  // the contact's redo
    }
    std::printf("%s: %lld steps, %lld retries, %lld Newton iterations, %lld fallbacks\n",
                what.c_str(), one.stats().steps, one.stats().retries, one.stats().newtonIterations,
                one.stats().semiImplicitFallbacks);
    EXPECT_EQ(one.stats().steps, two.stats().steps) << what;
    EXPECT_EQ(one.stats().retries, two.stats().retries) << what;
    EXPECT_EQ(one.stats().newtonIterations, two.stats().newtonIterations) << what;
    EXPECT_EQ(one.stats().semiImplicitFallbacks, two.stats().semiImplicitFallbacks) << what;
    EXPECT_EQ(one.stats().energyFallbacks, two.stats().energyFallbacks) << what;
    EXPECT_EQ(one.stats().minStep, two.stats().minStep) << what;
    for (std::size_t i = 0; i < one.rods().size(); ++i) {
      EXPECT_EQ(one.rod(i).coordinates(), two.rod(i).coordinates()) << what << ", rod " << i;
      EXPECT_EQ(one.rod(i).velocities(), two.rod(i).velocities()) << what << ", rod " << i;
    }
  }
}

TEST(Threads, ZeroMeansEveryCoreAndACopyStepsOnItsOwn) {
  // threads = 0 (hardware concurrency) gives the one-thread states too; a copied World
  // (bench_physics copies one) makes its own workers and steps to the same states.
  World one = mixedWorld(Integrator::Midpoint, 1, false, false);
  World all = mixedWorld(Integrator::Midpoint, 0, false, false);
  one.advanceTo(0.05);
  all.advanceTo(0.05);
  World copy = all;
  one.advanceTo(0.1);
  all.advanceTo(0.1);
  copy.advanceTo(0.1);
  for (std::size_t i = 0; i < one.rods().size(); ++i) {
    EXPECT_EQ(one.rod(i).coordinates(), all.rod(i).coordinates()) << "rod " << i;
    EXPECT_EQ(one.rod(i).coordinates(), copy.rod(i).coordinates()) << "rod " << i;
  }
}

}  // namespace
}  // namespace sc
