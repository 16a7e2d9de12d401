// `superclothoid plot CURVES... -o fit.png [--sketch SKETCH]`: a picture of fits — the input
// polylines, each curves file's fit with node markers side by side (e.g. the clothoid fit and
// the arc fit), and curvature against arc length for all of them.
#include <iostream>
#include <memory>

#include "command.h"
#include "superclothoid/fitting/sketch.h"
#include "superclothoid/geometry/curves_file.h"
#include "superclothoid/render/plot_fits.h"
#include "support/checks.h"

namespace sc::app {
using namespace sc::geometry;
using namespace sc::fitting;
using namespace sc::render;
namespace {

struct PlotOptions {
  std::vector<std::string> curves;
  std::string sketch;
  std::string output = "fit.png";
  int width = 1400;
  int height = 900;
  bool noNodes = false;
};

int runPlot(const PlotOptions& o) {
  std::vector<std::vector<Vec2>> strokes;
  if (!o.sketch.empty())
    for (const SketchStroke& s : readSketch(o.sketch).strokes) strokes.push_back(s.points);
  std::vector<FitPlotInput> fits;
  for (const std::string& file : o.curves) {
    FitPlotInput fit;
    fit.curves = readCurvesFile(file);
    fits.push_back(std::move(fit));
  }
  FitPlotOptions options;
  options.width = o.width;
  options.height = o.height;
  options.nodes = !o.noNodes;
  plotFits(strokes, fits, o.output, options);
  std::cout << o.output << "\n";
  return kExitOk;
}

const CommandRegistration kPlot{
    "plot", "Picture of fits: input, fitted curves with nodes, curvature against arc length", 45,
    [](CLI::App& sub) -> CommandRun {
      auto o = std::make_shared<PlotOptions>();
      sub.add_option("curves", o->curves, "Curves files (as written by fit), one panel each")
          ->required();
      sub.add_option("--sketch", o->sketch,
                     "The input sketch (JSON or SVG) to draw under the fits");
      sub.add_option("-o,--output", o->output, "Picture to write (.png or .svg)")
          ->capture_default_str();
      sub.add_option("--width", o->width, "Picture width (px)")
          ->capture_default_str()
          ->check(numberIn(200, 16384));
      sub.add_option("--height", o->height, "Picture height (px)")
          ->capture_default_str()
          ->check(numberIn(200, 16384));
      sub.add_flag("--no-nodes", o->noNodes, "Leave out the node markers");
      return [o] { return runPlot(*o); };
    }};

}  // namespace
}  // namespace sc::app
