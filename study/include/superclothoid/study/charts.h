#pragma once
// The charts of RESULTS.md, each as PNG and SVG (render's Chart): error against N and the
// speed-accuracy front of the swing (both variants), the statics error, one stability map
// per motion, model and stepping, the fit segment counts, and the Fig. 1 frames, fits,
// curvature jumps and curvature.

#include <filesystem>

#include "superclothoid/study/study.h"

namespace sc::study {
using namespace sc::geometry;
using namespace sc::fitting;
using namespace sc::physics;

// Throws std::runtime_error naming a file that cannot be written.
void writeCharts(const StudyResults& results, const std::filesystem::path& dir);

}  // namespace sc::study
