#pragma once
// Section 2 of the comparison study: the heavy cantilever (clamped horizontal, bending under
// its own weight) at static equilibrium, for each rod model and element count, against a
// converged super-clothoid reference. Not an experiment of Bertails-Descoubes 2012: the
// forward statics its inverse statics (section 5) starts from, measured like Fig. 7's swing.

#include <limits>
#include <string>
#include <vector>

#include "superclothoid/physics/rod.h"
#include "superclothoid/study/common.h"
#include "superclothoid/study/swing.h"

namespace sc::study {
using namespace sc::geometry;
using namespace sc::physics;

struct StaticsRun {
  RodModel model = RodModel::SuperClothoid;
  int elements = 0;
  bool converged = false;
  std::string message;
  std::vector<Vec2> shape;  // samples uniform in arc length, m
  double cpuSeconds = 0.0;  // thread CPU of the solve
  int iterations = 0;
};

// The scenario's rod clamped horizontal at the origin, at equilibrium under self-weight
// (solveStatics, Newton).
StaticsRun runHeavyCantilever(const SwingScenario& scenario, RodModel model, int elements);

struct StaticsStudyOptions {
  SwingScenario scenario;  // the rod: length, massPerLength, gravity, gravityNumber, samples
  std::vector<int> elements = {1, 2, 3, 4, 6, 8, 12, 16, 24, 32};
  int referenceElements = 64;       // super-clothoid reference
  int referenceCheckElements = 48;  // its spatial check
  int threads = 2;
};

struct StaticsPoint {
  RodModel model = RodModel::SuperClothoid;
  int elements = 0;
  // RMS distance of the equilibrium shape to the reference's, over L; NaN unless both
  // converged.
  double error = std::numeric_limits<double>::quiet_NaN();
  Vec2 tip = Vec2::Zero();  // m, free end at equilibrium
  bool converged = false;
  int iterations = 0;
  double cpuSeconds = 0.0;
  std::string message;  // the solver's
};

struct StaticsStudy {
  StaticsStudyOptions options;
  StaticsPoint reference;            // error 0 when converged
  StaticsPoint check;                // the reference check
  std::vector<StaticsPoint> points;  // by model (allModels()), then N

  const StaticsPoint* find(RodModel model, int elements) const;
};

// Throws std::invalid_argument naming a bad option.
StaticsStudy runStaticsStudy(const StaticsStudyOptions& options, const Progress& progress = {});

}  // namespace sc::study
