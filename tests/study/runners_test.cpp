// Each runner of the comparison study on a small configuration, against truths that do not
// come from the study: the closed-form cantilever frequency, the heavy elastica solved by
// shooting, energy conservation, the chord count of a polygon on a circle, the arc length of
// a logarithmic spiral, and G2 continuity. Every case runs in about a second or less.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "superclothoid/study/fig1.h"
#include "superclothoid/study/fits.h"
#include "superclothoid/study/stability.h"
#include "superclothoid/study/statics.h"
#include "superclothoid/study/study.h"
#include "superclothoid/study/swing.h"

namespace sc::study {
using namespace sc::geometry;
using namespace sc::fitting;
using namespace sc::physics;
using namespace sc::study;
namespace {

// ----- stability under the implicit midpoint (issue 15) ----------------------------------

// The runs of the study's stability maps (swing, unroll, flick; the three models; both
// stiffnesses; fixed and adaptive steps up to 0.05 s) with the implicit midpoint: no NaN, no
// failure and no energy growth beyond 1% (the study's energy ratio, E + 1/2 rhoS g L^2 over
// its value at t = 0), every run included. The fixed-step unroll, where the plain midpoint
// rule gained up to 46x on the whip of the free end, is held by the energy guard
// (docs/DESIGN.md, Time stepping): its energyTolerance is 0.5% of the same energy scale.
TEST(StabilityRunner, MidpointNeverDivergesNorGainsEnergy) {
  constexpr double kGrowthTol = 1.01;
  double worst = 0.0;
  for (StabilityMotion motion :
       {StabilityMotion::Swing, StabilityMotion::Unroll, StabilityMotion::Flick})
    for (RodModel model : {RodModel::SuperClothoid, RodModel::SuperCircle, RodModel::RigidChain})
      for (bool adaptive : {false, true})
        for (double dt : {1e-3, 1e-2, 5e-2})
          for (double gravityNumber : {10.0, 0.1}) {
            StabilityCase c;
            c.motion = motion;
            c.model = model;
            c.adaptive = adaptive;
            c.elements = 4;  // the study's
            c.dt = dt;
            c.gravityNumber = gravityNumber;
            c.duration = 0.5;
            c.cpuBudget = 1e9;  // a slow run is not a failure here
            c.integrator = Integrator::Midpoint;
            const StabilityResult r = runStability(c);
            const std::string what =
                std::string(stabilityMotionName(motion)) + " " + std::string(rodModelName(model)) +
                " dt " + std::to_string(dt) + (adaptive ? " adaptive" : " fixed") + " g-number " +
                std::to_string(gravityNumber) + ": " + r.message;
            EXPECT_NE(r.outcome, StabilityClass::Diverged) << what;
            EXPECT_TRUE(std::isfinite(r.maxEnergyRatio)) << what;
            EXPECT_LE(r.maxEnergyRatio, kGrowthTol) << what;
            worst = std::max(worst, r.maxEnergyRatio);
          }
  std::printf("implicit midpoint, 108 stability runs: largest energy ratio %.5f\n", worst);
}

// ----- integrators in time ------------------------------------------------------------

// The quick grid of section 4 (three steps, short runs): truths are the closed-form decay rate
// mu omega_1^2 / 2 (Euler-Bernoulli omega_1), the energy at t = 0 and the fine reference.
TEST(IntegratorStudy, TheMidpointKeepsEnergyAndTheDampingSet) {
  IntegratorStudyOptions o = quickStudyOptions(1).integrators;
  const IntegratorStudy study = runIntegratorStudy(o);
  ASSERT_EQ(study.front.size(), 2 * o.steps.size());
  ASSERT_EQ(study.decay.size(), 4 * o.steps.size());
  ASSERT_EQ(study.energy.size(), 2u);
  // The reference (1e-4 s, second order) against 2e-4 s: measured ~1e-7 L.
  EXPECT_LT(study.referenceCheck, 1e-5);
  const double h = 1.0 / 60;
  // Issue 15: the decay rate seen at 1/60 s within 10% of the one set (measured 0.5%); the
  // undamped mode does not decay: measured 2.7% of the set rate, the least-squares fit over
  // the four peaks of 2.5 s of a mode carrying ~1% of mode 2 (the semi-implicit scheme: 230%).
  constexpr double kRateTol = 0.10, kUndampedTol = 0.05;
  const DecayPoint* damped = study.findDecay(Integrator::Midpoint, h, true);
  const DecayPoint* undamped = study.findDecay(Integrator::Midpoint, h, false);
  const DecayPoint* semi = study.findDecay(Integrator::SemiImplicit, h, false);
  ASSERT_TRUE(damped && undamped && semi);
  EXPECT_NEAR(damped->rate / study.setRate, 1.0, kRateTol);
  EXPECT_LT(std::abs(undamped->rate), kUndampedTol * study.setRate);
  // The semi-implicit scheme damps the undamped mode (numerical damping) more than the set one.
  EXPECT_GT(semi->rate, study.setRate);
  // The undamped swing at 1/60 s: the midpoint's energy within 2% of E0 - E_eq (issue 15), the
  // semi-implicit's below its start.
  for (const EnergyTrace& trace : study.energy) {
    double worst = 0.0;
    for (double e : trace.energy) worst = std::max(worst, std::abs(e - 1.0));
    if (trace.integrator == Integrator::Midpoint) EXPECT_LT(worst, 0.02);
    else EXPECT_LT(trace.energy.back(), 1.0);
  }
  // At 1/60 s the midpoint rule is closer to the reference than the semi-implicit scheme.
  const FrontPoint* mid = study.find(Integrator::Midpoint, h);
  const FrontPoint* semiFront = study.find(Integrator::SemiImplicit, h);
  ASSERT_TRUE(mid && semiFront);
  EXPECT_LT(mid->error, semiFront->error);
  EXPECT_GT(mid->newtonIterations, 0);
  std::printf(
      "integrators, 1/60 s: error midpoint %.3g, semi-implicit %.3g; decay set %.4f, "
      "seen %.4f (midpoint), undamped %.2g; semi-implicit undamped %.4f\n",
      mid->error, semiFront->error, study.setRate, damped->rate, undamped->rate, semi->rate);
}

// ----- swing ----------------------------------------------------------------------------

// A small swing (rhoS g L^3 / EI = 0.1: static tip sag L / 80), where the linear
// Euler-Bernoulli closed form of SwingScenario::firstModePeriod holds.
SwingStudyOptions smallSwing() {
  SwingStudyOptions o;
  o.scenario.gravityNumber = 0.1;  // first-mode period 0.114 s
  o.scenario.duration = 0.6;       // about five periods
  o.scenario.frameInterval = 1e-3;
  o.scenario.samples = 9;
  o.dt = 1e-4;  // omega_1 dt = 0.0055: the integrator's period error is ~1e-6
  o.elements = {2, 8};
  o.referenceElements = 24;
  o.referenceCheckElements = 16;
  o.repeatsBelow = 1;
  o.threads = 1;
  return o;
}

// gtest_discover_tests runs every test in its own process, so the small study is run once
// per test: two tests, about a second each.

TEST(SwingStudy, PeriodMatchesTheClosedFormCantilever) {
  const SwingStudy study = runSwingStudy(smallSwing());
  const double closedForm = study.options.scenario.firstModePeriod();
  // N = 8 super-clothoids against 2 pi / (beta_1^2 sqrt(EI / rhoS L^4)): measured 5e-5
  // relative (upward crossings of a mode-1 swing carrying a little of mode 2, over five
  // periods).
  constexpr double kPeriodTol = 5e-4;
  const SwingPoint* clothoid = study.find(SwingVariant::Undamped, RodModel::SuperClothoid, 8);
  ASSERT_NE(clothoid, nullptr);
  EXPECT_NEAR(clothoid->tipPeriod / closedForm, 1.0, kPeriodTol);
  // At equal N the clothoids come closest to it (Fig. 7 of the paper: the arcs and the chain
  // need more elements): measured 0.3% for the super-circle, 0.7% for the rigid chain.
  for (RodModel m : {RodModel::SuperCircle, RodModel::RigidChain}) {
    const SwingPoint* other = study.find(SwingVariant::Undamped, m, 8);
    ASSERT_NE(other, nullptr);
    EXPECT_LT(std::abs(clothoid->tipPeriod / closedForm - 1.0),
              std::abs(other->tipPeriod / closedForm - 1.0))
        << rodModelName(m);
  }
}

TEST(SwingStudy, HoldsEveryPointConvergesAndAnswersQueries) {
  const SwingStudy study = runSwingStudy(smallSwing());
  // 2 variants x (super-clothoid 2, 8; super-circle 2, 8; rigid chain 2, 8).
  EXPECT_EQ(study.points.size(), 12u);
  ASSERT_EQ(study.checks.size(), 4u);
  EXPECT_EQ(study.checks[0].run, "check-N");
  EXPECT_EQ(study.checks[3].run, "check-2dt");
  for (const SwingPoint& p : study.points) {
    EXPECT_TRUE(p.ok) << p.message;
    EXPECT_TRUE(std::isfinite(p.error));
    EXPECT_GT(p.steps, 0);
  }
  for (RodModel m : allModels()) {
    const SwingPoint* coarse = study.find(SwingVariant::Undamped, m, 2);
    const SwingPoint* fine = study.find(SwingVariant::Undamped, m, 8);
    ASSERT_TRUE(coarse && fine);
    EXPECT_LT(fine->error, coarse->error) << rodModelName(m);
  }
  // The reference's own spatial error (N = 16 against N = 24) sits below every compared
  // point of its variant, or the study would measure the reference.
  for (const ReferenceCheck& check : study.checks) {
    if (check.run != "check-N") continue;
    for (const SwingPoint& p : study.points) {
      if (p.variant == check.variant) {
        EXPECT_LT(check.error, p.error);
      }
    }
  }
  const SwingPoint* few =
      fewestElementsWithin(study, SwingVariant::Undamped, RodModel::SuperClothoid, 1.0);
  ASSERT_NE(few, nullptr);
  EXPECT_EQ(few->elements, 2);  // every point is within 100% of L
  EXPECT_EQ(fewestElementsWithin(study, SwingVariant::Undamped, RodModel::SuperCircle, 0.0),
            nullptr);
  const SwingPoint* cheap = cheapestWithin(study, SwingVariant::Undamped, 1.0);
  ASSERT_NE(cheap, nullptr);
  for (const SwingPoint& p : study.points) {
    if (p.variant == SwingVariant::Undamped) {
      EXPECT_LE(cheap->medianCpu, p.medianCpu);
    }
  }
}

TEST(SwingStudyOptions, RejectsBadOptionsByName) {
  SwingStudyOptions o = smallSwing();
  o.dt = 0.0;
  try {
    runSwingStudy(o);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dt"), std::string::npos) << e.what();
  }
}

// ----- statics --------------------------------------------------------------------------

// The heavy elastica: a clamped rod under its own weight q = rhoS g, in s / L = u,
//   theta'' = G (1 - u) cos theta,  theta(0) = 0,  theta'(1) = 0   (G = q L^3 / EI)
// (moment balance of the part beyond u), solved by shooting on theta'(0) with classical
// Runge-Kutta. Returns the free end over L.
Vec2 heavyElasticaTip(double gravityNumber) {
  constexpr int kSteps = 4000;
  auto shoot = [&](double slope, Vec2* tip) {
    // y = (theta, theta', x, y)
    Eigen::Vector4d y(0.0, slope, 0.0, 0.0);
    auto f = [&](double u, const Eigen::Vector4d& v) {
      return Eigen::Vector4d(v[1], gravityNumber * (1.0 - u) * std::cos(v[0]), std::cos(v[0]),
                             std::sin(v[0]));
    };
    const double h = 1.0 / kSteps;
    for (int i = 0; i < kSteps; ++i) {
      const double u = i * h;
      const Eigen::Vector4d k1 = f(u, y);
      const Eigen::Vector4d k2 = f(u + 0.5 * h, y + 0.5 * h * k1);
      const Eigen::Vector4d k3 = f(u + 0.5 * h, y + 0.5 * h * k2);
      const Eigen::Vector4d k4 = f(u + h, y + h * k3);
      y += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    if (tip) *tip = Vec2(y[2], y[3]);
    return y[1];  // theta'(1), zero at the solution
  };
  // theta'(0) lies in [-G, 0] (the linear beam has -G / 2); theta'(1) grows with it.
  double lo = -gravityNumber, hi = 0.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (shoot(mid, nullptr) < 0.0 ? lo : hi) = mid;
  }
  Vec2 tip;
  shoot(0.5 * (lo + hi), &tip);
  return tip;
}

TEST(StaticsStudy, MatchesTheHeavyElastica) {
  StaticsStudyOptions o;  // L = 0.4 m, rhoS g L^3 / EI = 10: the tip sags to 0.7 L
  o.elements = {2, 4, 8};
  o.referenceElements = 16;
  o.referenceCheckElements = 12;
  o.threads = 1;
  const StaticsStudy study = runStaticsStudy(o);
  ASSERT_EQ(study.points.size(), 3u + 3u + 3u);
  const Vec2 elastica = heavyElasticaTip(o.scenario.gravityNumber) * o.scenario.length;
  ASSERT_TRUE(study.reference.converged) << study.reference.message;
  // Super-clothoid N = 16 against the shooting solution (RK4, 4000 steps, converged far
  // below this): measured 3e-7 L.
  constexpr double kReferenceTipTol = 2e-6;
  EXPECT_NEAR(study.reference.tip.x(), elastica.x(), kReferenceTipTol * o.scenario.length);
  EXPECT_NEAR(study.reference.tip.y(), elastica.y(), kReferenceTipTol * o.scenario.length);
  EXPECT_DOUBLE_EQ(study.reference.error, 0.0);
  // Every model converges towards it: the tip error at N = 8 is below that at N = 2.
  for (RodModel m : allModels()) {
    const StaticsPoint* coarse = study.find(m, 2);
    const StaticsPoint* fine = study.find(m, 8);
    ASSERT_TRUE(coarse && fine);
    EXPECT_TRUE(coarse->converged && fine->converged) << rodModelName(m);
    EXPECT_LT((fine->tip - elastica).norm(), (coarse->tip - elastica).norm()) << rodModelName(m);
    EXPECT_LT(fine->error, coarse->error) << rodModelName(m);
  }
  EXPECT_EQ(study.find(RodModel::RigidChain, 1), nullptr);  // below the chain's minimum
}

// ----- stability ------------------------------------------------------------------------

TEST(StabilityStudy, ConservesEnergyAtSmallStepsAndCountsEveryRun) {
  StabilityStudyOptions o;
  o.motions = {StabilityMotion::Swing};
  o.models = {RodModel::SuperClothoid, RodModel::RigidChain};
  o.steps = {1e-4, 5e-2};
  o.gravityNumbers = {10.0, 1.0};
  o.elements = 4;
  o.duration = 0.5;
  o.threads = 1;
  const StabilityStudy study = runStabilityStudy(o);
  ASSERT_EQ(study.results.size(), 1u * 2u * 2u * 2u * 2u);  // motions x models x stepping x dt x EI
  for (const StabilityResult& r : study.results) {
    // EI from the gravity number, rhoS g L^3 / EI, in closed form.
    EXPECT_NEAR(r.bendingStiffness * r.setup.gravityNumber,
                r.setup.massPerLength * 9.81 * std::pow(r.setup.length, 3), 1e-15);
    if (r.setup.dt == 1e-4) {
      // The undamped swing conserves energy; at dt = 1e-4 the semi-implicit scheme's
      // numerical damping is small: measured 0.1% lost over 0.5 s, no gain.
      constexpr double kEnergyTol = 0.01;
      EXPECT_EQ(r.outcome, StabilityClass::Stable);
      EXPECT_NEAR(r.finalEnergyRatio, 1.0, kEnergyTol);
      EXPECT_LT(r.maxEnergyRatio, 1.0 + kEnergyTol);
    }
  }
  for (RodModel m : o.models)
    for (bool adaptive : {false, true}) {
      for (double dt : o.steps) {
        const OutcomeCounts c = countOutcomes(study, StabilityMotion::Swing, m, adaptive, dt);
        EXPECT_EQ(c.stable + c.dissipated + c.diverged + c.tooSlow, 2);
      }
      EXPECT_GE(largestSafeStep(study, StabilityMotion::Swing, m, adaptive), 1e-4);
    }
}

// ----- fits -----------------------------------------------------------------------------

// Fewest chords of a polygon within RMS tolerance tau of a circular arc (radius R, sweep
// Phi): a chord over half-angle a deviates from its arc by the sagitta profile
// h (1 - u^2), h = R a^2 / 2; shifted to zero mean its RMS is 2 h / sqrt(45), so
// a <= (sqrt(45) tau / R)^(1/2) and N >= Phi / (2 a).
int fewestChords(double radius, double sweep, double tau) {
  const double halfAngle = std::sqrt(std::sqrt(45.0) * tau / radius);
  return static_cast<int>(std::ceil(sweep / (2.0 * halfAngle)));
}

TEST(FitStudy, CountsMatchClosedForms) {
  FitStudyOptions o;
  o.tolerances = {0.5, 1.0, 2.0};
  o.maxSegments = 24;
  o.includeBundled = false;
  o.maxStrokes = 2;  // the Euler spiral and the circular arc of syntheticCorpus()
  o.threads = 1;
  const FitStudy study = runFitStudy(o);
  ASSERT_EQ(study.strokes.size(), 2u);
  ASSERT_EQ(study.strokes[1].name, "circle-arc");
  EXPECT_EQ(study.fits.size(), 2u * 3u * 3u);
  for (double tol : o.tolerances) {
    // One clothoid is an Euler spiral, and a circle is a clothoid and an arc.
    EXPECT_EQ(study.find(0, tol, CurveModel::Clothoid)->segments, 1) << tol;
    EXPECT_EQ(study.find(1, tol, CurveModel::Clothoid)->segments, 1) << tol;
    EXPECT_EQ(study.find(1, tol, CurveModel::Arcs)->segments, 1) << tol;
    // Radius 150 px, sweep 1.5 pi. The bound is a floor; one more is allowed because the
    // fitted polyline keeps the stroke's end points, so its end chords cannot shift out
    // (measured: exactly the bound, 16, 12 and 8).
    const int chords = fewestChords(150.0, 1.5 * M_PI, tol);
    const FitCount* polyline = study.find(1, tol, CurveModel::Polyline);
    EXPECT_EQ(polyline->status, FitStatus::Ok) << tol;
    EXPECT_GE(polyline->segments, chords) << tol;
    EXPECT_LE(polyline->segments, chords + 1) << tol;
    // The fitter aims at max(tolerance, 1.25 x the noise it estimates on the stroke); the
    // 2 px sampling of the circle reads as a little noise: measured 0.6% above at 0.5 px.
    constexpr double kTargetSlack = 1.02;
    EXPECT_LE(polyline->rmsError, kTargetSlack * tol) << tol;
  }
}

// ----- Fig. 1 ---------------------------------------------------------------------------

TEST(Fig1Study, SyntheticCurlKeepsItsLengthAndItsSmoothness) {
  Fig1StudyOptions o;  // no sketch folder: the synthetic logarithmic curl
  o.simulation.duration = 0.1;
  o.threads = 1;
  const Fig1Study study = runFig1Study(o);
  EXPECT_EQ(study.stroke.name, "log-spiral-curl");
  // r = 260 e^(-t/4) px for t in [0, 2.5 pi]: arc length sqrt(1 + 1/16) 4 (r(0) - r(end)).
  const double k = 0.25;
  const double closedForm = std::sqrt(1.0 + k * k) / k * 260.0 * (1.0 - std::exp(-k * 2.5 * M_PI)) /
                            o.simulation.pixelsPerMeter;
  for (const Fig1Track* t : {&study.arcs, &study.clothoids}) {
    ASSERT_TRUE(t->ok) << t->message;
    // The 1 px RMS fit of the 922 px curve: measured 0.02% short.
    constexpr double kLengthTol = 1e-3;
    EXPECT_NEAR(t->length / closedForm, 1.0, kLengthTol);
    // Frame 0 is the fit as drawn, mapped p -> (x, -y) / (px per m).
    ASSERT_EQ(t->nodes.front().size(), t->fitNodes.size());
    constexpr double kMapped = 1e-12;  // m, round-off of the mapping
    for (std::size_t j = 0; j < t->fitNodes.size(); ++j) {
      const Vec2 expected =
          Vec2(t->fitNodes[j].x(), -t->fitNodes[j].y()) / o.simulation.pixelsPerMeter;
      EXPECT_NEAR((t->nodes.front()[j] - expected).norm(), 0.0, kMapped) << j;
    }
  }
  // G2 clothoids keep curvature continuous along the motion (round-off of evaluating
  // kappa at s_j +- 1e-9 L); the G1 arcs jump by O(1) in kappa L.
  constexpr double kContinuous = 1e-5;
  constexpr double kVisibleJump = 1e-2;
  for (double j : study.clothoids.maxJump) EXPECT_LT(j, kContinuous);
  for (double j : study.arcs.maxJump) EXPECT_GT(j, kVisibleJump);
}

}  // namespace
}  // namespace sc::study
