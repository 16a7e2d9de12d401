#pragma once
// Section 1 of the comparison study: the swinging cantilever (horizontal, straight at rest,
// released under gravity) for each rod model and element count, against a converged
// super-clothoid reference: the experiment of Fig. 7 and section 6.1 ("Motion accuracy") of
// Bertails-Descoubes 2012.
//
//   SwingStudyOptions options;            // the published grid
//   options.elements = {2, 4, 8};
//   SwingStudy study = runSwingStudy(options);
//   const SwingPoint* p = study.find(SwingVariant::Undamped, RodModel::SuperCircle, 8);

#include <limits>
#include <string>
#include <vector>

#include "superclothoid/physics/rod.h"
#include "superclothoid/study/common.h"

namespace sc::study {
using namespace sc::geometry;
using namespace sc::physics;

struct SwingScenario {
  double length = 0.4;           // L, m
  double massPerLength = 0.02;   // rhoS, kg/m
  double gravity = 9.81;         // m/s^2, along -y
  double gravityNumber = 10.0;   // rhoS g L^3 / EI: 10 is a large swing (static tip sag 0.7 L)
  double internalDamping = 0.0;  // mu, s
  double duration = 2.0;         // simulated s
  double frameInterval = 0.01;   // s between compared frames
  int samples = 41;              // points per frame, uniform in arc length

  double bendingStiffness() const {
    return massPerLength * gravity * length * length * length / gravityNumber;
  }
  Material material() const;
  // Small-amplitude period of the first bending mode of a uniform cantilever:
  // omega_1 = beta_1^2 sqrt(EI / (rhoS L^4)), beta_1 = 1.875104 (first root of
  // cos b cosh b = -1).
  double firstModePeriod() const;
  int frameCount() const;  // duration / frameInterval, rounded
};

// One simulated swing: the centreline at every frame.
struct SwingRun {
  RodModel model = RodModel::SuperClothoid;
  int elements = 0;
  double dt = 0.0;
  bool ok = true;
  std::string message;                    // why it stopped, when !ok
  std::vector<std::vector<Vec2>> frames;  // frame k at t = (k+1) frameInterval
  std::vector<double> totalEnergy;        // J per frame (kinetic + elastic + gravity)
  double cpuSeconds = 0.0;                // thread CPU time of the stepping only
  long long steps = 0;
};

// Fixed steps of dt (dt should divide frameInterval).
SwingRun runSwing(const SwingScenario& scenario, RodModel model, int elements, double dt,
                  const QuadratureRule& rule = {});

// RMS over frames and samples of the centreline distance to the reference, divided by L.
// NaN when either run failed.
double swingError(const SwingRun& run, const SwingRun& reference, double length);

// The swing period of the free end: the mean interval between successive upward crossings
// of the tip height's mean over the run (crossing times interpolated linearly between
// frames). NaN when the tip crosses upward fewer than twice.
double tipPeriod(const SwingRun& run, double frameInterval);

enum class SwingVariant { Undamped, Damped };
const char* swingVariantName(SwingVariant variant);  // "undamped", "damped"

struct SwingStudyOptions {
  SwingScenario scenario;               // the undamped cantilever (internalDamping ignored)
  double dampedInternalDamping = 0.01;  // s: mu of the lightly damped variant
  // Compared element counts; each model runs those it supports (minimumElements).
  std::vector<int> elements = {1, 2, 3, 4, 6, 8, 12, 16, 24, 32};
  int referenceElements = 64;       // the super-clothoid reference of each variant
  int referenceCheckElements = 48;  // a coarser super-clothoid: the reference's spatial error
  double dt = 5e-4;                 // s, the one fixed step of every compared run
  int repeatsBelow = 3;             // runs cheaper than repeatCpuBelow are repeated this often
  double repeatCpuBelow = 0.5;      // s of thread CPU
  int threads = 2;                  // independent runs in parallel (each timed on its thread)

  SwingScenario variant(SwingVariant v) const;
};

struct SwingPoint {
  SwingVariant variant = SwingVariant::Undamped;
  RodModel model = RodModel::SuperClothoid;
  int elements = 0;
  double dt = 0.0;                                          // s
  double error = std::numeric_limits<double>::quiet_NaN();  // RMS distance to reference / L
  double medianCpu = 0.0;  // s of thread CPU for the whole run, median over the repeats
  int repeats = 1;
  long long steps = 0;
  bool ok = true;
  std::string message;                                          // why the run stopped, when !ok
  double tipPeriod = std::numeric_limits<double>::quiet_NaN();  // s, see tipPeriod()
};

// A super-clothoid run against the reference of its variant: "check-N" (referenceCheck
// elements, same step), "check-dt" (reference N, half the step), "check-2dt" (twice).
struct ReferenceCheck {
  SwingVariant variant = SwingVariant::Undamped;
  std::string run;
  int elements = 0;
  double dt = 0.0;
  double error = std::numeric_limits<double>::quiet_NaN();  // RMS distance to reference / L
};

struct SwingStudy {
  SwingStudyOptions options;
  std::vector<ReferenceCheck> checks;  // undamped check-N, damped check-N, check-dt, check-2dt
  std::vector<SwingPoint> points;      // by variant, then model (allModels()), then N

  const SwingPoint* find(SwingVariant variant, RodModel model, int elements) const;
  // Cost: thread CPU s per simulated s.
  double cpuPerSimulatedSecond(const SwingPoint& p) const;
};

// Runs every point and the references. Throws std::invalid_argument naming a bad option.
SwingStudy runSwingStudy(const SwingStudyOptions& options, const Progress& progress = {});

// The fewest elements of `model` whose error is at or below `target` (nullptr when none).
const SwingPoint* fewestElementsWithin(const SwingStudy& study, SwingVariant variant,
                                       RodModel model, double target);
// The cheapest point of any model whose error is at or below `target` (nullptr when none):
// the rule chooseModel applies to the measured front.
const SwingPoint* cheapestWithin(const SwingStudy& study, SwingVariant variant, double target);

}  // namespace sc::study
