// `superclothoid fit SKETCH -o curves.json`: fit every stroke of a sketch (JSON or SVG) with a
// G2 clothoid spline (or G1 arcs, or a polyline) and write the curves file (docs/DESIGN.md,
// Fitting). One line per stroke on stdout: segments, RMS and max distance, time.
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "command.h"
#include "superclothoid/fitting/fit.h"
#include "superclothoid/fitting/sketch.h"
#include "superclothoid/geometry/curves_file.h"
#include "support/checks.h"

namespace sc::app {
using namespace sc::geometry;
using namespace sc::fitting;
namespace {

struct FitCommandOptions {
  std::string input;
  std::string output;
  std::string model = "clothoid";
  double tolerance = 1.0;
  int segments = 0;
  double cornerAngle = 60.0;
  double closedThreshold = 2.0;
  bool noCorners = false;
  bool compare = false;
};

std::string line(const StrokeReport& r) {
  std::ostringstream out;
  out << std::left << std::setw(16) << r.name << std::right;
  if (r.status == FitStatus::Skipped) {
    out << "  skipped: " << r.message;
    return out.str();
  }
  out << "  segments " << std::setw(3) << r.segments;
  if (r.pieces > 1) out << " in " << r.pieces << " pieces";
  out << std::fixed << std::setprecision(3) << "  rms " << r.rmsError << "  max " << r.maxError
      << "  noise " << r.noiseLevel << std::setprecision(2) << "  time " << r.seconds * 1e3
      << " ms";
  if (r.status == FitStatus::ToleranceNotMet || r.status == FitStatus::NotConverged)
    out << "  (" << r.message << ")";
  return out.str();
}

int runFit(const FitCommandOptions& o) {
  FitOptions options;
  const auto model = parseCurveModel(o.model);
  if (!model) {
    std::cerr << "error: --model must be clothoid, arcs or polyline, got '" << o.model << "'\n";
    return kExitUsage;
  }
  options.model = *model;
  options.tolerance = o.tolerance;
  options.segments = o.segments;
  options.cornerAngleDegrees = o.cornerAngle;
  options.closedThreshold = o.closedThreshold;
  options.detectCorners = !o.noCorners;
  if (const std::string problem = options.validate(); !problem.empty()) {
    std::cerr << "error: " << problem << "\n";
    return kExitUsage;
  }
  const Sketch sketch = readSketch(o.input);
  const SketchFit fit = fitSketch(sketch, options);
  if (o.compare) {
    FitOptions arcs = options;
    arcs.model = options.model == CurveModel::Arcs ? CurveModel::Clothoid : CurveModel::Arcs;
    const SketchFit other = fitSketch(sketch, arcs);
    std::cout << "# stroke  " << curveModelName(options.model) << " vs "
              << curveModelName(arcs.model) << " at tolerance " << options.tolerance
              << " px: segments (rms px)\n";
    for (std::size_t i = 0; i < fit.reports.size(); ++i) {
      const StrokeReport& a = fit.reports[i];
      const StrokeReport& b = other.reports[i];
      std::ostringstream out;
      out << std::left << std::setw(16) << a.name << std::right << std::fixed
          << std::setprecision(3);
      if (a.status == FitStatus::Skipped) {
        out << "  skipped: " << a.message;
      } else {
        out << "  " << curveModelName(options.model) << " " << std::setw(3) << a.segments << " ("
            << a.rmsError << ")  " << curveModelName(arcs.model) << " " << std::setw(3)
            << b.segments << " (" << b.rmsError << ")";
      }
      std::cout << out.str() << "\n";
    }
  } else {
    for (const StrokeReport& r : fit.reports) std::cout << line(r) << "\n";
  }
  if (!o.output.empty()) writeCurvesFile(o.output, fit.curves);
  return kExitOk;
}

const CommandRegistration kFit{
    "fit", "Fit the strokes of a sketch (JSON or SVG) with clothoid splines, arcs or polylines", 10,
    [](CLI::App& sub) -> CommandRun {
      auto o = std::make_shared<FitCommandOptions>();
      sub.add_option("sketch", o->input, "Sketch file (.json or .svg)")->required();
      sub.add_option("-o,--output", o->output, "Curves file to write (JSON)");
      sub.add_option("--model", o->model, "clothoid | arcs | polyline")
          ->capture_default_str()
          ->group("Fit");
      sub.add_option("--tolerance", o->tolerance, "Target RMS distance to the stroke (px)")
          ->capture_default_str()
          ->check(positive())
          ->group("Fit");
      sub.add_option("--segments", o->segments, "Force this many segments per piece (0: choose)")
          ->capture_default_str()
          ->check(numberIn(0, 1000))
          ->group("Fit");
      sub.add_option("--corner-angle", o->cornerAngle,
                     "Turn (degrees) above which a vertex is a corner")
          ->capture_default_str()
          ->check(numberIn(1.0, 180.0))
          ->group("Fit");
      sub.add_flag("--no-corners", o->noCorners, "Never split strokes at corners")->group("Fit");
      sub.add_option("--closed-threshold", o->closedThreshold,
                     "Ends closer than this (px) close a stroke")
          ->capture_default_str()
          ->check(nonNegative())
          ->group("Fit");
      sub.add_flag("--compare", o->compare,
                   "Fit clothoids and arcs at the same tolerance, print both counts")
          ->group("Output");
      return [o] { return runFit(*o); };
    }};

}  // namespace
}  // namespace sc::app
