#include "superclothoid/study/charts.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "superclothoid/render/chart.h"
#include "superclothoid/study/format.h"

namespace sc::study {
using namespace sc::geometry;
using namespace sc::fitting;
using namespace sc::physics;
using namespace sc::render;
namespace {

std::string name(RodModel m) { return std::string(rodModelName(m)); }

MarkerShape modelMarker(RodModel m) {
  switch (m) {
    case RodModel::SuperClothoid: return MarkerShape::Circle;
    case RodModel::SuperCircle: return MarkerShape::Square;
    case RodModel::RigidChain: return MarkerShape::Triangle;
  }
  return MarkerShape::Circle;
}

void writeChart(const Chart& chart, const std::filesystem::path& dir, const std::string& stem,
                int width = 900, int height = 560) {
  chart.writePng(dir / (stem + ".png"), width, height);
  chart.writeSvg(dir / (stem + ".svg"), width, height);
}

void logLogAxes(Chart& chart, const std::string& xLabel) {
  chart.x.label = xLabel;
  chart.x.scale = AxisScale::Log;
  chart.y.label = "RMS centreline error / L";
  chart.y.scale = AxisScale::Log;
}

void swingCharts(const SwingStudy& study, const std::filesystem::path& dir) {
  for (SwingVariant variant : {SwingVariant::Undamped, SwingVariant::Damped}) {
    const std::string v = swingVariantName(variant);
    Chart byN, front;
    byN.title = "swinging cantilever (" + v + "): error against N";
    logLogAxes(byN, "elements N");
    front.title = "speed-accuracy front (" + v + ", dt = " + sci(study.options.dt, 0) + " s)";
    logLogAxes(front, "CPU s per simulated s (one thread)");
    for (RodModel m : allModels()) {
      std::vector<double> ns, es, cs;
      for (const SwingPoint& p : study.points)
        if (p.variant == variant && p.model == m && std::isfinite(p.error) && p.error > 0) {
          ns.push_back(p.elements);
          es.push_back(p.error);
          cs.push_back(study.cpuPerSimulatedSecond(p));
        }
      byN.addLine(name(m), ns, es).marker = modelMarker(m);
      front.addLine(name(m), cs, es).marker = modelMarker(m);
    }
    writeChart(byN, dir, "swing_" + v + "_error_vs_n");
    writeChart(front, dir, "swing_" + v + "_front");
  }
}

void staticsChart(const StaticsStudy& study, const std::filesystem::path& dir) {
  Chart chart;
  chart.title = "heavy cantilever statics: error against N";
  logLogAxes(chart, "elements N");
  for (RodModel m : allModels()) {
    std::vector<double> ns, es;
    for (const StaticsPoint& p : study.points)
      if (p.model == m && std::isfinite(p.error) && p.error > 0) {
        ns.push_back(p.elements);
        es.push_back(p.error);
      }
    chart.addLine(name(m), ns, es).marker = modelMarker(m);
  }
  writeChart(chart, dir, "statics_error_vs_n");
}

// The grid values sorted, and cell edges between them (geometric means; the outer edges
// mirror the first and last gaps).
std::pair<std::vector<double>, std::vector<double>> cellEdges(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  std::vector<double> e;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double lo = i == 0 ? v[0] * v[0] / std::sqrt(v[0] * (v.size() > 1 ? v[1] : v[0] * 10))
                             : std::sqrt(v[i - 1] * v[i]);
    e.push_back(lo);
  }
  const double last = v.back();
  const double prev = v.size() > 1 ? v[v.size() - 2] : last / 10;
  e.push_back(last * last / std::sqrt(prev * last));
  return {v, e};
}

void stabilityCharts(const StabilityStudy& study, const std::filesystem::path& dir) {
  std::vector<double> stiffnesses;
  for (const StabilityResult& r : study.results)
    if (std::find(stiffnesses.begin(), stiffnesses.end(), r.bendingStiffness) == stiffnesses.end())
      stiffnesses.push_back(r.bendingStiffness);
  const auto [dts, dtEdges] = cellEdges(study.options.steps);
  const auto [eis, eiEdges] = cellEdges(stiffnesses);
  for (StabilityMotion motion : study.options.motions)
    for (RodModel m : study.options.models)
      for (bool adaptive : {false, true}) {
        Chart chart;
        chart.title = std::string("stability, ") + stabilityMotionName(motion) + ", " + name(m) +
                      " N=" + std::to_string(study.options.elements) + ", " +
                      (adaptive ? "adaptive" : "fixed") + " step";
        chart.x.label = adaptive ? "largest step (s)" : "step dt (s)";
        chart.x.scale = AxisScale::Log;
        chart.y.label = "EI (N m^2)";
        chart.y.scale = AxisScale::Log;
        chart.cellMin = 0.0;
        chart.cellMax = 3.0;
        chart.cellLabel = "0 stable  1 dissipated  2 diverged  3 too slow";
        for (const StabilityResult& r : study.results) {
          if (r.setup.motion != motion || r.setup.model != m || r.setup.adaptive != adaptive)
            continue;
          const std::size_t i = std::find(dts.begin(), dts.end(), r.setup.dt) - dts.begin();
          const std::size_t j = std::find(eis.begin(), eis.end(), r.bendingStiffness) - eis.begin();
          chart.addCell(dtEdges[i], dtEdges[i + 1], eiEdges[j], eiEdges[j + 1],
                        static_cast<double>(static_cast<int>(r.outcome)));
        }
        chart.legend = false;
        writeChart(chart, dir,
                   std::string("stability_") + stabilityMotionName(motion) + "_" + modelKey(m) +
                       "_" + (adaptive ? "adaptive" : "fixed"),
                   760, 520);
      }
}

void fitChart(const FitStudy& study, const std::filesystem::path& dir) {
  const std::vector<double>& tolerances = study.options.tolerances;
  const double tol = tolerances.size() > 1 ? tolerances[1] : tolerances[0];
  Chart chart;
  chart.title =
      "segments needed at " + fixed(tol, 1) + " px RMS (x: stroke index, see fit_segments.csv)";
  chart.x.label = "stroke";
  chart.y.label = "segments";
  chart.y.scale = AxisScale::Log;
  for (CurveModel m : fitModels()) {
    std::vector<double> xs, ys;
    for (std::size_t i = 0; i < study.strokes.size(); ++i) {
      const FitCount* f = study.find(i, tol, m);
      if (f && f->segments > 0) {
        xs.push_back(double(i));
        ys.push_back(f->segments);
      }
    }
    Series& s = chart.addMarkers(std::string(curveModelName(m)), xs, ys,
                                 m == CurveModel::Clothoid ? MarkerShape::Circle
                                 : m == CurveModel::Arcs   ? MarkerShape::Square
                                                           : MarkerShape::Triangle);
    s.markerSize = 7;
  }
  writeChart(chart, dir, "fit_segments");
}

// Points shifted right by `shift`, as the x and y columns of a series.
std::pair<std::vector<double>, std::vector<double>> shifted(const std::vector<Vec2>& points,
                                                            double shift) {
  std::vector<double> xs, ys;
  for (const Vec2& p : points) {
    xs.push_back(p.x() + shift);
    ys.push_back(p.y());
  }
  return {xs, ys};
}

double width(const std::vector<Vec2>& points) {
  double lo = 1e300, hi = -1e300;
  for (const Vec2& p : points) {
    lo = std::min(lo, p.x());
    hi = std::max(hi, p.x());
  }
  return hi - lo;
}

void fig1Charts(const Fig1Study& study, const std::filesystem::path& dir) {
  const Fig1Track* tracks[2] = {&study.arcs, &study.clothoids};
  // Frames side by side: the super-circle on the left, the super-clothoid shifted right.
  Chart frames;
  frames.title = "Fig. 1 case: arcs + super-circle (left), clothoids + super-clothoid (right)";
  frames.equalAspect = true;
  frames.x.label = "x (m)";
  frames.y.label = "y (m)";
  frames.legend = true;
  std::vector<Vec2> allArcs;
  for (const auto& f : study.arcs.frames) allArcs.insert(allArcs.end(), f.begin(), f.end());
  const double shift = width(allArcs) * 1.15;
  const std::size_t stride = std::max<std::size_t>(1, study.arcs.frames.size() / 8);
  for (int side = 0; side < 2; ++side) {
    const Fig1Track& t = *tracks[side];
    for (std::size_t k = 0; k < t.frames.size(); k += stride) {
      auto [xs, ys] = shifted(t.frames[k], side * shift);
      Series& s = frames.addLine(
          k == 0 ? name(t.rodModel) + " N=" + std::to_string(t.segments) : "", xs, ys);
      s.color = Chart::paletteColor(side);
      s.color.a = 0.35 + 0.65 * double(k) / double(std::max<std::size_t>(1, t.frames.size() - 1));
      auto [nx, ny] = shifted(t.nodes[k], side * shift);
      Series& n = frames.addMarkers("", nx, ny, MarkerShape::Circle);
      n.color = s.color;
      n.markerSize = 3;
    }
  }
  writeChart(frames, dir, "fig1_frames", 1200, 600);

  Chart jumps;
  jumps.title = "curvature jumps at the nodes along the motion";
  jumps.x.label = "t (s)";
  jumps.y.label = "max |kappa+ - kappa-| L over interior nodes";
  for (const Fig1Track* t : tracks)
    jumps.addLine(name(t->rodModel) + " N=" + std::to_string(t->segments), t->times, t->maxJump);
  writeChart(jumps, dir, "fig1_curvature_jumps");

  Chart kappa;
  kappa.title = "curvature along the rod at t = " +
                fixed(study.arcs.times.empty() ? 0 : study.arcs.times.back(), 2) + " s";
  kappa.x.label = "s (m)";
  kappa.y.label = "curvature (1/m)";
  for (const Fig1Track* t : tracks) kappa.addLine(name(t->rodModel), t->arcLength, t->curvature);
  writeChart(kappa, dir, "fig1_curvature");

  // The two fits over the input stroke (pixels, y down), arcs left, clothoids right.
  Chart fits;
  fits.title = "Fig. 1 fits at " + fixed(study.options.simulation.tolerance, 1) +
               " px: arcs (left), clothoids (right), nodes marked";
  fits.equalAspect = true;
  fits.y.inverted = true;
  fits.x.label = "x (px)";
  fits.y.label = "y (px)";
  const double pixelShift = width(study.stroke.points) * 1.15;
  for (int side = 0; side < 2; ++side) {
    const Fig1Track& t = *tracks[side];
    auto [ix, iy] = shifted(study.stroke.points, side * pixelShift);
    auto [fx, fy] = shifted(t.fitSamples, side * pixelShift);
    auto [nx, ny] = shifted(t.fitNodes, side * pixelShift);
    Series& in = fits.addLine(side == 0 ? "input" : "", ix, iy);
    in.color = Rgba{0.6, 0.6, 0.6, 1.0};
    in.lineWidth = 4.0;
    fits.addLine(std::string(curveModelName(t.fitModel)) + " (" + std::to_string(t.segments) + ")",
                 fx, fy)
        .color = Chart::paletteColor(side);
    Series& nodes = fits.addMarkers("", nx, ny, MarkerShape::Circle);
    nodes.color = Chart::paletteColor(side);
  }
  writeChart(fits, dir, "fig1_fits", 1200, 600);
}

}  // namespace

void integratorCharts(const IntegratorStudy& study, const std::filesystem::path& dir) {
  auto label = [](Integrator i) { return std::string(integratorName(i)); };
  auto marker = [](Integrator i) {
    return i == Integrator::Midpoint ? MarkerShape::Circle : MarkerShape::Square;
  };
  Chart front;
  front.title =
      "speed-accuracy front in time (heavy swing, N = " + std::to_string(study.options.elements) +
      ", over the step size)";
  logLogAxes(front, "CPU s per simulated s (one thread)");
  for (Integrator i : allIntegrators()) {
    std::vector<double> cs, es;
    for (const FrontPoint& p : study.front)
      if (p.integrator == i && std::isfinite(p.error) && p.error > 0 && p.cpuPerSecond > 0) {
        cs.push_back(p.cpuPerSecond);
        es.push_back(p.error);
      }
    front.addLine(label(i), cs, es).marker = marker(i);
  }
  writeChart(front, dir, "integrators_front");

  Chart energy;
  energy.title = "undamped heavy swing at dt = " + sci(study.options.energyStep, 2) + " s";
  energy.x.label = "t (s)";
  energy.y.label = "(E - E_eq) / (E0 - E_eq)";
  for (const EnergyTrace& trace : study.energy)
    energy.addLine(label(trace.integrator), trace.t, trace.energy);
  writeChart(energy, dir, "integrators_energy");

  Chart decay;
  decay.title = "decay rate of mode 1 seen, over the step size";
  decay.x.label = "step dt (s)";
  decay.x.scale = AxisScale::Log;
  decay.y.label = "decay rate (1/s)";
  for (Integrator i : allIntegrators())
    for (bool damped : {true, false}) {
      std::vector<double> ds, rs;
      for (const DecayPoint& p : study.decay)
        if (p.integrator == i && p.damped == damped && std::isfinite(p.rate)) {
          ds.push_back(p.dt);
          rs.push_back(p.rate);
        }
      Series& line = decay.addLine(
          label(i) +
              (damped ? ", damping ratio " + general(study.options.dampingRatio) : ", undamped"),
          ds, rs);
      line.marker = marker(i);
      line.dashed = !damped;
    }
  const auto [lo, hi] = std::minmax_element(study.options.steps.begin(), study.options.steps.end());
  Series& set = decay.addLine("set: mu omega_1^2 / 2", {*lo, *hi}, {study.setRate, study.setRate});
  set.lineWidth = 2.5;
  writeChart(decay, dir, "integrators_decay");
}

void writeCharts(const StudyResults& results, const std::filesystem::path& dir) {
  swingCharts(results.swing, dir);
  staticsChart(results.statics, dir);
  stabilityCharts(results.stability, dir);
  integratorCharts(results.integrators, dir);
  fitChart(results.fits, dir);
  fig1Charts(results.fig1, dir);
}

}  // namespace sc::study
