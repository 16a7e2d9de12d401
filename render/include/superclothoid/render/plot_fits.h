#pragma once
// Pictures of fits: the input polyline, each curves file's fit with node markers (side by
// side, e.g. the clothoid fit and the arc fit), and curvature against arc length for all of
// them (continuous piecewise linear for clothoids, a staircase for arcs).

#include <filesystem>
#include <string>
#include <vector>

#include "superclothoid/geometry/curves_file.h"
#include "superclothoid/geometry/types.h"

namespace sc::render {
using namespace sc::geometry;

struct FitPlotInput {
  std::string label;  // panel title, e.g. "clothoid" (default: the model of the curves)
  CurvesDocument curves;
};

struct FitPlotOptions {
  int width = 1400;  // px of the whole picture
  int height = 900;
  bool nodes = true;  // node markers
};

// Writes PNG or SVG by the extension of `output` (.png, .svg). `strokes` are the input
// polylines in the curves' units (may be empty). Throws InputError for an unknown
// extension or no fits, std::runtime_error when the file cannot be written.
void plotFits(const std::vector<std::vector<Vec2>>& strokes, const std::vector<FitPlotInput>& fits,
              const std::filesystem::path& output, const FitPlotOptions& options = {});

}  // namespace sc::render
