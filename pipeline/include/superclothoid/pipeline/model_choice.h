#pragma once
// "Model no more than a scene needs" (docs/DESIGN.md, From sketch to scene): choose the
// cheapest rod model and element count that meet a target error, from the speed-accuracy
// front measured by `superclothoid compare` on the swinging cantilever (docs/results/RESULTS.md).
//
//   sc::ModelChoice choice = sc::chooseModel(0.01);  // 1% of the rod length, RMS
//   // choice.model, choice.elements, choice.reason ("super-circle N=8: ...")
//   int n = sc::elementsForRod(choice, fitSegments);  // never fewer than the fit needs
//
// The table is data measured by the study: `superclothoid compare -o docs/results` writes
// docs/results/model_choice.json, from which the build generates the table model_choice.cpp
// compiles in (SUPERCLOTHOID_MODEL_FRONT chooses another file); rebuild to update.

#include <optional>
#include <string>
#include <vector>

#include "superclothoid/physics/rod.h"

namespace sc::pipeline {
using namespace sc::geometry;
using namespace sc::physics;

// One measured point of the front.
struct FrontPoint {
  RodModel model = RodModel::SuperClothoid;
  int elements = 1;
  double error = 0.0;                  // RMS centreline distance to the reference / L
  double cpuPerSimulatedSecond = 0.0;  // s of thread CPU per simulated s (at the study's dt)
};

// The table measured by the study (undamped swinging cantilever), as committed.
const std::vector<FrontPoint>& measuredFront();
// The time step and scene the table was measured with (for the reason text).
double measuredFrontTimeStep();

struct ModelChoice {
  RodModel model = RodModel::SuperClothoid;
  int elements = 1;
  double expectedError = 0.0;          // the measured error of that point
  double cpuPerSimulatedSecond = 0.0;  // its measured cost
  bool met = true;                     // false: no point meets the target; the most accurate
  std::string reason;                  // one line: what was chosen and why
};

// The cheapest point with error <= targetError (relative to L, > 0). `allowed` restricts the
// models (empty = all). When no point meets the target, the most accurate point is returned
// with met = false. Throws std::invalid_argument for a target that is not finite and > 0.
ModelChoice chooseModel(double targetError, const std::vector<RodModel>& allowed = {},
                        const std::vector<FrontPoint>& front = measuredFront());

// Elements for one rod: the chosen count, but never fewer than its fit needed (a fit at a
// tolerance already fixes the shape's element count; dynamics may need more, not fewer).
int elementsForRod(const ModelChoice& choice, int fitSegments);

}  // namespace sc::pipeline
