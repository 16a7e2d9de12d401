#pragma once
// Part 1 of the comparison study: the swinging cantilever (horizontal, straight at rest,
// released under gravity) and the heavy cantilever statics, for each rod model and element
// count, against a converged super-clothoid reference (the paper's Fig. 7 experiment,
// section 6.1 of Bertails-Descoubes 2012).

#include <string>
#include <vector>

#include "superclothoid/physics/rod.h"

namespace sc::study {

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
  // omega_1 = beta_1^2 sqrt(EI / (rhoS L^4)), beta_1 = 1.875104 (small-amplitude period).
  double firstModePeriod() const;
};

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

// Fixed steps of dt (dt must divide frameInterval).
SwingRun runSwing(const SwingScenario& scenario, RodModel model, int elements, double dt,
                  const QuadratureRule& rule = {});

// RMS over frames and samples of the centreline distance to the reference, divided by L.
// NaN when either run failed.
double swingError(const SwingRun& run, const SwingRun& reference, double length);

struct StaticsRun {
  RodModel model = RodModel::SuperClothoid;
  int elements = 0;
  bool converged = false;
  std::string message;
  std::vector<Vec2> shape;  // samples uniform in arc length
  double cpuSeconds = 0.0;
  int iterations = 0;
};

// The heavy cantilever of the scenario (clamped horizontal, self-weight) at equilibrium.
StaticsRun runHeavyCantilever(const SwingScenario& scenario, RodModel model, int elements);

}  // namespace sc::study
