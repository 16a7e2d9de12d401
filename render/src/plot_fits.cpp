#include "superclothoid/render/plot_fits.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <system_error>

#include <cairo-svg.h>
#include <cairo.h>

#include "cairo_util.h"
#include "superclothoid/geometry/input_error.h"
#include "superclothoid/render/chart.h"

namespace sc::render {
using namespace sc::geometry;
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string defaultLabel(const FitPlotInput& fit) {
  if (!fit.label.empty()) return fit.label;
  if (fit.curves.curves.empty()) return "fit";
  return std::string(curveModelName(fit.curves.curves.front().curve.model()));
}

// The drawing panel of one fit: input polylines, the fitted curves, their nodes.
Chart drawingChart(const std::vector<std::vector<Vec2>>& strokes, const FitPlotInput& fit,
                   std::size_t colorIndex, const FitPlotOptions& options) {
  Chart c;
  c.title = defaultLabel(fit) + " fit";
  c.equalAspect = true;
  c.y.inverted = true;  // sketch units: y down
  // assign(n, ch): GCC 12 reports a false -Wrestrict for `= "x"` here (GCC bug 105651).
  c.x.label.assign(1, 'x');
  c.y.label.assign(1, 'y');
  bool firstStroke = true;
  for (const auto& stroke : strokes) {
    std::vector<double> xs, ys;
    for (const Vec2& p : stroke) {
      xs.push_back(p.x());
      ys.push_back(p.y());
    }
    Series& s = c.addLine(firstStroke ? "input" : "", xs, ys);
    s.color = {0.6, 0.6, 0.6, 1.0};
    s.lineWidth = 1.0;
    s.marker = MarkerShape::Circle;
    s.markerSize = 2.5;
    firstStroke = false;
  }
  bool firstCurve = true, firstNodes = true;
  const Rgba color = Chart::paletteColor(colorIndex);
  for (const CurveRecord& rec : fit.curves.curves) {
    std::vector<double> xs, ys;
    for (const Vec2& p : rec.curve.sample(400)) {
      xs.push_back(p.x());
      ys.push_back(p.y());
    }
    Series& s = c.addLine(firstCurve ? defaultLabel(fit) : "", xs, ys);
    s.color = color;
    s.lineWidth = 2.0;
    firstCurve = false;
    if (options.nodes) {
      std::vector<double> nx, ny;
      for (const Vec2& p : rec.curve.nodePositions()) {
        nx.push_back(p.x());
        ny.push_back(p.y());
      }
      Series& n = c.addMarkers(firstNodes ? "nodes" : "", nx, ny, MarkerShape::Square);
      n.color = {0.1, 0.1, 0.1, 1.0};
      n.markerSize = 5.0;
      firstNodes = false;
    }
  }
  return c;
}

// Curvature against arc length: within each element at interior abscissae, so a clothoid
// shows its continuous piecewise-linear profile and arcs their staircase.
void addCurvature(Chart& chart, const FitPlotInput& fit, std::size_t colorIndex) {
  std::vector<double> xs, ys;
  double offset = 0.0;
  for (const CurveRecord& rec : fit.curves.curves) {
    const AngleBasisCurve& c = rec.curve;
    const auto& nodes = c.nodeAbscissae();
    for (std::size_t e = 0; e < c.elementCount(); ++e) {
      constexpr int kPerElement = 12;
      const double a = nodes[e], b = nodes[e + 1];
      for (int i = 0; i <= kPerElement; ++i) {
        // Stay 1e-9 of the element inside its ends, so steps show as vertical jumps.
        const double s = a + (b - a) * (1e-9 + (1 - 2e-9) * i / kPerElement);
        xs.push_back(offset + s);
        ys.push_back(c.model() == CurveModel::Polyline ? 0.0 : c.curvature(s));
      }
    }
    offset += c.length();
    xs.push_back(kNaN);  // a gap between curves
    ys.push_back(kNaN);
  }
  Series& s = chart.addLine(defaultLabel(fit), xs, ys);
  s.color = Chart::paletteColor(colorIndex);
  s.lineWidth = 1.8;
}

}  // namespace

void plotFits(const std::vector<std::vector<Vec2>>& strokes, const std::vector<FitPlotInput>& fits,
              const std::filesystem::path& output, const FitPlotOptions& options) {
  if (fits.empty()) throw InputError(output.string(), "", "no fits to plot");
  const std::string ext = output.extension().string();
  if (ext != ".png" && ext != ".svg")
    throw InputError(output.string(), "", "unknown picture format \"" + ext + "\" (.png or .svg)");
  if (options.width < 200 || options.height < 200)
    throw InputError("plot options", "width/height", "expected at least 200 x 200 px");

  const double W = options.width, H = options.height;
  const double top = 0.62 * H;  // drawings above, curvature below
  const double panel = W / static_cast<double>(fits.size());
  detail::writePicture(
      output, ext == ".svg" ? detail::PictureFormat::Svg : detail::PictureFormat::Png,
      options.width, options.height,
      [&](cairo_t* cr) {
        cairo_set_source_rgb(cr, 1, 1, 1);
        cairo_paint(cr);
        Chart curvature;
        curvature.title = "curvature against arc length";
        curvature.x.label = "arc length s";
        curvature.y.label = "curvature";
        for (std::size_t i = 0; i < fits.size(); ++i) {
          drawingChart(strokes, fits[i], i, options).draw(cr, i * panel, 0, panel, top);
          addCurvature(curvature, fits[i], i);
        }
        curvature.draw(cr, 0, top, W, H - top);
      },
      "picture");
}

}  // namespace sc::render
