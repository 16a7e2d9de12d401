#pragma once
// The data files beside RESULTS.md: one CSV per section (every point of the run) and
// model_choice.json (model_front.h), the front the model-choice table is built from.
//
//   reference_convergence.csv  swing_convergence.csv  statics_convergence.csv
//   stability.csv  fit_segments.csv  fig1_curvature_jumps.csv  model_choice.json

#include <filesystem>

#include "superclothoid/study/study.h"

namespace sc::study {
using namespace sc::geometry;
using namespace sc::fitting;
using namespace sc::physics;

// Throws std::runtime_error naming a file that cannot be written.
void writeTables(const StudyResults& results, const std::filesystem::path& dir);

}  // namespace sc::study
