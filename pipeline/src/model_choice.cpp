#include "superclothoid/pipeline/model_choice.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace sc::pipeline {
using namespace sc::geometry;
using namespace sc::physics;
namespace {

// kFrontTimeStep and the rows of kFront, generated into the build tree from the study's
// model_choice.json (pipeline/CMakeLists.txt, cmake/model_choice_table.cmake).
#include "model_choice_table.inc"

}  // namespace

const std::vector<FrontPoint>& measuredFront() {
  static const std::vector<FrontPoint> front(std::begin(kFront), std::end(kFront));
  return front;
}

double measuredFrontTimeStep() { return kFrontTimeStep; }

ModelChoice chooseModel(double targetError, const std::vector<RodModel>& allowed,
                        const std::vector<FrontPoint>& front) {
  if (!std::isfinite(targetError) || targetError <= 0.0)
    throw std::invalid_argument("target error must be finite and > 0");
  auto isAllowed = [&](RodModel m) {
    return allowed.empty() || std::find(allowed.begin(), allowed.end(), m) != allowed.end();
  };
  const FrontPoint* cheapest = nullptr;
  const FrontPoint* mostAccurate = nullptr;
  int candidates = 0;
  for (const FrontPoint& p : front) {
    if (!isAllowed(p.model) || !std::isfinite(p.error)) continue;
    if (!mostAccurate || p.error < mostAccurate->error) mostAccurate = &p;
    if (p.error <= targetError) {
      ++candidates;
      if (!cheapest || p.cpuPerSimulatedSecond < cheapest->cpuPerSimulatedSecond) cheapest = &p;
    }
  }
  if (!mostAccurate) throw std::invalid_argument("no measured point for the allowed models");
  const FrontPoint& p = cheapest ? *cheapest : *mostAccurate;
  ModelChoice choice;
  choice.model = p.model;
  choice.elements = p.elements;
  choice.expectedError = p.error;
  choice.cpuPerSimulatedSecond = p.cpuPerSimulatedSecond;
  choice.met = cheapest != nullptr;
  char line[400];
  if (choice.met) {
    std::snprintf(line, sizeof line,
                  "%s N=%d: %.2g%% RMS error (of L) on the measured swinging cantilever, "
                  "%.3g ms CPU per simulated s, the cheapest of %d measured points within %.2g%%",
                  std::string(rodModelName(p.model)).c_str(), p.elements, 100.0 * p.error,
                  1e3 * p.cpuPerSimulatedSecond, candidates, 100.0 * targetError);
  } else {
    std::snprintf(line, sizeof line,
                  "%s N=%d: no measured point reaches %.2g%%; this is the most accurate "
                  "(%.2g%% RMS error of L, %.3g ms CPU per simulated s)",
                  std::string(rodModelName(p.model)).c_str(), p.elements, 100.0 * targetError,
                  100.0 * p.error, 1e3 * p.cpuPerSimulatedSecond);
  }
  choice.reason = line;
  return choice;
}

int elementsForRod(const ModelChoice& choice, int fitSegments) {
  return std::max(choice.elements, std::max(1, fitSegments));
}

}  // namespace sc::pipeline
