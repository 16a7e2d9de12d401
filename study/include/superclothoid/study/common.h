#pragma once
// Shared pieces of the comparison study: honest CPU timing, a small job runner, the
// cantilever rods of the three models, point-set distances.
//
// CPU time is the calling thread's (CLOCK_THREAD_CPUTIME_ID), so a run timed on one worker
// thread is not charged for what another worker (or another process) does at the same time
// (docs/performance/study.md, "Timing method").

#include <functional>
#include <string>
#include <vector>

#include "superclothoid/physics/rod.h"

namespace sc::study {
using namespace sc::geometry;
using namespace sc::physics;

// Progress of a long study: one short line per stage. Runners call it from the calling
// thread only; it may be empty.
using Progress = std::function<void(const std::string&)>;

// CPU seconds consumed by the calling thread so far.
double threadCpuSeconds();

// Runs every job on `threads` worker threads (jobs must be independent); rethrows the first
// exception a job threw after all workers have finished.
void runParallel(const std::vector<std::function<void()>>& jobs, int threads);

// The three models in the study's order.
const std::vector<RodModel>& allModels();
// The model's name as used in file names and tables ("super-clothoid", ...).
std::string modelKey(RodModel model);
// Fewest elements a model supports (the rigid chain needs a joint: N >= 2).
int minimumElements(RodModel model);

// A straight rod of length L along +x from the origin, N equal elements, all coordinates 0.
AngleBasisCurve straightCurve(RodModel model, int elements, double length);
// A cantilever: clamped at s = 0 (position and angle), straight and at rest, rest shape
// straight. `rule` chooses the quadrature.
Rod makeCantilever(RodModel model, int elements, double length, const Material& material,
                   const QuadratureRule& rule = {});

// RMS over matching points of |a_i - b_i|. Throws std::invalid_argument when the sizes differ
// or are zero.
double rmsPointDistance(const std::vector<Vec2>& a, const std::vector<Vec2>& b);

// The median (mean of the middle two for an even count); NaN for no values.
double median(std::vector<double> values);

}  // namespace sc::study
