#pragma once
// Section 4 of the comparison study: the two time integrators in time (docs/DESIGN.md, Time
// stepping). On the issue-15 heavy cantilever (L = 0.4 m, rhoS = 0.02 kg/m,
// rhoS g L^3 / EI = 10, N super-clothoids, undamped), for the semi-implicit scheme and the
// implicit midpoint rule:
//   - the speed-accuracy front in time: the RMS centreline error of the swing against a
//     fine-step reference, and the CPU time per simulated second, over the step size;
//   - the energy of the undamped swing against time at one step (1/60 s), as a fraction of
//     the swing's energy scale E0 - E_equilibrium;
//   - the damping seen against the damping set: the decay rate of mode 1 (no gravity, small
//     amplitude, stiffness-proportional damping mu K, closed-form rate mu omega_1^2 / 2) over
//     the step size.

#include <vector>

#include "superclothoid/physics/world.h"
#include "superclothoid/study/common.h"

namespace sc::study {
using namespace sc::geometry;
using namespace sc::physics;

struct IntegratorStudyOptions {
  int elements = 4;
  double length = 0.4;          // m
  double massPerLength = 0.02;  // kg/m
  double gravityNumber = 10.0;  // rhoS g L^3 / EI
  // The front: fixed steps (each a divisor of frameInterval), a reference at referenceStep.
  std::vector<double> steps = {1e-3, 2e-3, 5e-3, 1.0 / 120, 1.0 / 60, 1.0 / 30, 0.05};
  double referenceStep = 1e-4;
  double duration = 2.0;         // s of swing per front run
  double frameInterval = 0.1;    // s between the compared frames
  int samples = 9;               // points along the rod compared per frame
  int repeats = 3;               // CPU time: the median of this many runs
  double energyStep = 1.0 / 60;  // s
  double energyDuration = 5.0;   // s
  double dampingRatio = 0.02;    // mode 1 (sets mu = 2 zeta / omega_1)
  double decayDuration = 5.0;    // s
  int threads = 2;
};

struct FrontPoint {
  Integrator integrator = Integrator::SemiImplicit;
  double dt = 0.0;
  double error = 0.0;         // RMS over frames and samples of the centreline distance / L
  double cpuPerSecond = 0.0;  // CPU s per simulated s (one thread, median)
  long long newtonIterations = 0;
  long long fallbacks = 0;
};

struct EnergyTrace {
  Integrator integrator = Integrator::SemiImplicit;
  std::vector<double> t, energy;  // energy: (E - E_eq) / (E0 - E_eq)
};

struct DecayPoint {
  Integrator integrator = Integrator::SemiImplicit;
  double dt = 0.0;
  bool damped = false;
  double rate = 0.0;  // 1/s, the slope of ln |tip peaks|
};

struct IntegratorStudy {
  IntegratorStudyOptions options;
  double referenceCheck = 0.0;  // the reference against one at twice its step (error / L)
  double setRate = 0.0;         // 1/s, mu omega_1^2 / 2 (Euler-Bernoulli omega_1)
  std::vector<FrontPoint> front;
  std::vector<EnergyTrace> energy;
  std::vector<DecayPoint> decay;
  const FrontPoint* find(Integrator integrator, double dt) const;
  const DecayPoint* findDecay(Integrator integrator, double dt, bool damped) const;
};

// Throws std::invalid_argument naming a bad option.
IntegratorStudy runIntegratorStudy(const IntegratorStudyOptions& options,
                                   const Progress& progress = {});

const std::vector<Integrator>& allIntegrators();

}  // namespace sc::study
