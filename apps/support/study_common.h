#pragma once
// Shared pieces of the comparison study (`superclothoid compare`, issue 8): honest CPU timing,
// a two-thread job runner, the cantilever rods of the three models, CSV output.
//
// CPU time is the calling thread's (CLOCK_THREAD_CPUTIME_ID), so a run timed on one worker
// thread is not charged for what the other worker (or another process) does at the same time.

#include <atomic>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "superclothoid/physics/rod.h"

namespace sc::study {

// CPU seconds consumed by the calling thread so far.
double threadCpuSeconds();

// Runs every job on `threads` worker threads (jobs must be independent); rethrows the first
// exception a job threw after all workers have finished.
void runParallel(const std::vector<std::function<void()>>& jobs, int threads);

// The three models in the study's order, and short names for files ("sc", "scirc", "rc").
const std::vector<RodModel>& allModels();
std::string modelKey(RodModel model);
// Fewest elements a model supports (the rigid chain needs a joint: N >= 2).
int minimumElements(RodModel model);

// A straight rod of length L along +x from the origin, N equal elements, all coordinates 0.
AngleBasisCurve straightCurve(RodModel model, int elements, double length);
// A cantilever: clamped at s = 0 (position and angle), straight and at rest, rest shape
// straight. `rule` chooses the quadrature.
Rod makeCantilever(RodModel model, int elements, double length, const Material& material,
                   const QuadratureRule& rule = {});

// RMS over matching points of |a_i - b_i| (same sizes).
double rmsPointDistance(const std::vector<Vec2>& a, const std::vector<Vec2>& b);

// A CSV file written row by row; the header is written on construction. Throws
// std::runtime_error naming the file when it cannot be opened.
class CsvWriter {
 public:
  CsvWriter(const std::filesystem::path& file, const std::vector<std::string>& header);
  CsvWriter& operator<<(const std::string& cell);
  CsvWriter& operator<<(double value);
  CsvWriter& operator<<(long long value);
  CsvWriter& operator<<(int value) { return *this << static_cast<long long>(value); }
  void endRow();

 private:
  void separator();
  std::ofstream out_;
  bool rowStarted_ = false;
};

// "1.23e-04" style short numbers for reports.
std::string sci(double value, int digits = 2);
std::string fixed(double value, int digits = 2);

}  // namespace sc::study
