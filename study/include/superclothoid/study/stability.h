#pragma once
// Section 3 of the comparison study: where time stepping fails. Each model, fixed and
// adaptive step, over a grid of step sizes and bending stiffnesses, undamped (with a fixed
// step the paper's models diverge on large fast motions, Bertails-Descoubes 2012 section 6.1
// "Numerical robustness"; the adaptive step is that of section 3.4). Each run is
// classified by its mechanical energy E (kinetic + elastic + gravity, measured from the
// lowest gravity energy a rod of length L clamped at the origin can have, -rhoS g L^2 / 2,
// so E > 0):
//   stable       E stays below 10 E(0) and ends above E(0) / 2
//   dissipated   E ends below E(0) / 2 (the semi-implicit scheme's numerical damping)
//   diverged     E above 10 E(0) at some frame, a NaN, or the stepper gave up
//   too slow     the run used more CPU than its budget (adaptive steps shrinking without end)

#include <string>
#include <vector>

#include "superclothoid/physics/rod.h"
#include "superclothoid/physics/world.h"
#include "superclothoid/study/common.h"

namespace sc::study {
using namespace sc::geometry;
using namespace sc::physics;

enum class StabilityClass { Stable = 0, Dissipated = 1, Diverged = 2, TooSlow = 3 };
const char* stabilityClassName(StabilityClass c);  // "stable", ..., "too-slow"

enum class StabilityMotion {
  Swing,   // straight horizontal cantilever released under gravity (large, slow for low EI)
  Unroll,  // rolled into a half circle, straight at rest, released: large and fast
  Flick,   // straight, set bending fast (curvature rate 40 / L per s: tip at ~8 m/s)
};
const char* stabilityMotionName(StabilityMotion m);  // "swing", "unroll", "flick"

struct StabilityCase {
  StabilityMotion motion = StabilityMotion::Swing;
  RodModel model = RodModel::SuperClothoid;
  bool adaptive = false;
  int elements = 8;
  double dt = 1e-3;             // fixed step, or the adaptive driver's largest step (s)
  double gravityNumber = 10.0;  // rhoS g L^3 / EI
  double length = 0.4;          // m
  double massPerLength = 0.02;  // kg/m
  double duration = 2.0;        // s
  double cpuBudget = 4.0;       // s of thread CPU before the run is called too slow
  physics::Integrator integrator = physics::Integrator::SemiImplicit;
};

struct StabilityResult {
  StabilityCase setup;
  StabilityClass outcome = StabilityClass::Stable;
  double bendingStiffness = 0.0;  // EI, N m^2
  double maxEnergyRatio = 0.0;    // max_t E(t) / E(0)
  double finalEnergyRatio = 0.0;  // E(T) / E(0)
  long long steps = 0;
  long long retries = 0;
  double cpuSeconds = 0.0;
  std::string message;
};

StabilityResult runStability(const StabilityCase& setup);

struct StabilityStudyOptions {
  std::vector<StabilityMotion> motions = {StabilityMotion::Swing, StabilityMotion::Unroll,
                                          StabilityMotion::Flick};
  std::vector<RodModel> models = {RodModel::SuperClothoid, RodModel::SuperCircle,
                                  RodModel::RigidChain};
  std::vector<double> steps = {1e-4, 2e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2, 2.5e-2, 5e-2};  // s
  std::vector<double> gravityNumbers = {100.0, 30.0, 10.0, 3.0, 1.0, 0.3, 0.1};
  int elements = 8;
  double duration = 2.0;   // s simulated per run
  double cpuBudget = 3.0;  // s of thread CPU per run
  int threads = 2;
};

struct StabilityStudy {
  StabilityStudyOptions options;
  // Every case, by motion, model, stepping (fixed, then adaptive), step, gravity number.
  std::vector<StabilityResult> results;
};

// Throws std::invalid_argument naming a bad option.
StabilityStudy runStabilityStudy(const StabilityStudyOptions& options,
                                 const Progress& progress = {});

struct OutcomeCounts {
  int stable = 0, dissipated = 0, diverged = 0, tooSlow = 0;
};
// The classes of the runs of one motion, model, stepping and step, over the stiffnesses.
OutcomeCounts countOutcomes(const StabilityStudy& study, StabilityMotion motion, RodModel model,
                            bool adaptive, double dt);
// The largest step of the grid up to which (every smaller step included) no run diverged or
// ran out of CPU, over every stiffness; 0 when the smallest step already failed.
double largestSafeStep(const StabilityStudy& study, StabilityMotion motion, RodModel model,
                       bool adaptive);

}  // namespace sc::study
