#include "support/study_compare.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>

#include "superclothoid/render/chart.h"
#include "support/study_common.h"
#include "support/study_fits.h"
#include "support/study_stability.h"
#include "support/study_swing.h"

namespace sc::study {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Grid {
  std::vector<int> elements;
  int referenceElements = 64;
  int referenceCheckElements = 48;
  double dt = 5e-4;
  double duration = 2.0;
  int repeatsBelow = 3;          // cheap runs are repeated this often (median CPU)
  double repeatCpuBelow = 0.5;   // s: runs cheaper than this are repeated
  std::vector<double> stabilitySteps;
  std::vector<double> stabilityGravityNumbers;
  int stabilityElements = 8;
  double stabilityDuration = 2.0;
  double stabilityBudget = 3.0;
  std::vector<double> fitTolerances;
  int fitMaxSegments = 48;
  bool fitBundled = true;
};

Grid makeGrid(bool quick) {
  Grid g;
  if (quick) {
    g.elements = {1, 2, 4, 8};
    g.referenceElements = 24;
    g.referenceCheckElements = 16;
    g.duration = 0.5;
    g.repeatsBelow = 1;
    g.stabilitySteps = {1e-3, 1e-2, 5e-2};
    g.stabilityGravityNumbers = {10.0, 0.1};
    g.stabilityElements = 4;
    g.stabilityDuration = 0.5;
    g.stabilityBudget = 1.0;
    g.fitTolerances = {1.0};
    g.fitMaxSegments = 24;
    g.fitBundled = false;
  } else {
    g.elements = {1, 2, 3, 4, 6, 8, 12, 16, 24, 32};
    g.stabilitySteps = {1e-4, 2e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2, 2.5e-2, 5e-2};
    g.stabilityGravityNumbers = {100.0, 30.0, 10.0, 3.0, 1.0, 0.3, 0.1};
    g.fitTolerances = {0.5, 1.0, 2.0};
  }
  return g;
}

// ----- swinging cantilever ---------------------------------------------------------------

struct SwingPoint {
  std::string scenario;  // "undamped" / "damped"
  RodModel model;
  int elements;
  double dt;
  SwingRun run;
  double medianCpu = 0.0;
  int repeats = 1;
  double error = kNaN;
};

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void runSwingPoint(SwingPoint& p, const SwingScenario& scenario, const Grid& grid) {
  p.run = runSwing(scenario, p.model, p.elements, p.dt);
  std::vector<double> cpu{p.run.cpuSeconds};
  if (p.run.ok && p.run.cpuSeconds < grid.repeatCpuBelow) {
    for (int r = 1; r < grid.repeatsBelow; ++r)
      cpu.push_back(runSwing(scenario, p.model, p.elements, p.dt).cpuSeconds);
  }
  p.repeats = static_cast<int>(cpu.size());
  p.medianCpu = median(cpu);
}

std::string modelLabel(RodModel m) { return std::string(rodModelName(m)); }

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

// ----- the report --------------------------------------------------------------------------

struct Report {
  std::ostringstream md;
};

std::string percent(double e) {
  if (!std::isfinite(e)) return "n/a";
  char b[32];
  std::snprintf(b, sizeof b, "%.3g%%", 100.0 * e);
  return b;
}

std::string shortNumber(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

std::string ms(double s) {
  if (!std::isfinite(s)) return "n/a";
  char b[32];
  std::snprintf(b, sizeof b, "%.3g ms", 1e3 * s);
  return b;
}

}  // namespace

void runCompare(const CompareOptions& options) {
  const auto wallStart = std::chrono::steady_clock::now();
  const double processCpuStart = double(std::clock()) / CLOCKS_PER_SEC;
  auto say = [&](const std::string& s) {
    if (options.progress) options.progress(s);
  };
  const std::filesystem::path out = options.output;
  std::filesystem::create_directories(out);
  const Grid grid = makeGrid(options.quick);

  SwingScenario undamped;
  undamped.duration = grid.duration;
  SwingScenario damped = undamped;
  damped.internalDamping = 0.01;

  // ---- 1. swinging cantilever: every (model, N), the reference and its checks ----------
  std::vector<SwingPoint> points;
  for (const char* name : {"undamped", "damped"}) {
    for (RodModel m : allModels())
      for (int n : grid.elements)
        if (n >= minimumElements(m)) points.push_back({name, m, n, grid.dt, {}, 0.0, 1, kNaN});
  }
  // References: super-clothoid at high N; checks at lower N and at half the step.
  struct RefRun {
    std::string scenario, what;
    int elements;
    double dt;
    SwingRun run;
  };
  std::vector<RefRun> refs;
  for (const char* name : {"undamped", "damped"}) {
    refs.push_back({name, "reference", grid.referenceElements, grid.dt, {}});
    refs.push_back({name, "check-N", grid.referenceCheckElements, grid.dt, {}});
  }
  refs.push_back({"undamped", "check-dt", grid.referenceElements, 0.5 * grid.dt, {}});
  refs.push_back({"undamped", "check-2dt", grid.referenceElements, 2.0 * grid.dt, {}});

  say("swinging cantilever: " + std::to_string(points.size()) + " runs + " +
      std::to_string(refs.size()) + " reference runs");
  {
    std::vector<std::function<void()>> jobs;
    for (RefRun& r : refs)
      jobs.push_back([&r, &undamped, &damped] {
        r.run = runSwing(r.scenario == "damped" ? damped : undamped, RodModel::SuperClothoid,
                         r.elements, r.dt);
      });
    // Expensive first, for a balanced schedule.
    std::vector<SwingPoint*> order;
    for (SwingPoint& p : points) order.push_back(&p);
    std::sort(order.begin(), order.end(),
              [](const SwingPoint* a, const SwingPoint* b) { return a->elements > b->elements; });
    for (SwingPoint* p : order)
      jobs.push_back([p, &undamped, &damped, &grid] {
        runSwingPoint(*p, p->scenario == "damped" ? damped : undamped, grid);
      });
    runParallel(jobs, options.threads);
  }
  auto findRef = [&](const std::string& scenario, const std::string& what) -> const RefRun& {
    for (const RefRun& r : refs)
      if (r.scenario == scenario && r.what == what) return r;
    throw std::logic_error("missing reference " + what);
  };
  for (SwingPoint& p : points)
    p.error = swingError(p.run, findRef(p.scenario, "reference").run, undamped.length);

  // Reference convergence.
  {
    CsvWriter csv(out / "reference_convergence.csv",
                  {"scenario", "run", "model", "N", "dt_s", "rms_error_over_L", "compared_to"});
    for (const RefRun& r : refs) {
      if (r.what == "reference") continue;
      const RefRun& ref = findRef(r.scenario, "reference");
      csv << r.scenario << r.what << modelLabel(RodModel::SuperClothoid) << r.elements << r.dt
          << swingError(r.run, ref.run, undamped.length)
          << ("super-clothoid N=" + std::to_string(ref.elements) + " dt=" + sci(ref.dt, 1));
      csv.endRow();
    }
  }
  {
    CsvWriter csv(out / "swing_convergence.csv",
                  {"scenario", "model", "N", "dt_s", "rms_error_over_L", "cpu_s_median",
                   "cpu_per_simulated_s", "repeats", "steps", "ok", "message"});
    for (const SwingPoint& p : points) {
      csv << p.scenario << modelLabel(p.model) << p.elements << p.dt << p.error << p.medianCpu
          << p.medianCpu / undamped.duration << p.repeats << p.run.steps
          << std::string(p.run.ok ? "1" : "0") << ("\"" + p.run.message + "\"");
      csv.endRow();
    }
  }
  say("swinging cantilever: charts");
  for (const char* name : {"undamped", "damped"}) {
    Chart byN, front;
    byN.title = std::string("swinging cantilever (") + name + "): error against N";
    byN.x.label = "elements N";
    byN.x.scale = AxisScale::Log;
    byN.y.label = "RMS centreline error / L";
    byN.y.scale = AxisScale::Log;
    front.title = std::string("speed-accuracy front (") + name + ", dt = " + sci(grid.dt, 0) +
                  " s)";
    front.x.label = "CPU s per simulated s (one thread)";
    front.x.scale = AxisScale::Log;
    front.y.label = "RMS centreline error / L";
    front.y.scale = AxisScale::Log;
    for (RodModel m : allModels()) {
      std::vector<double> ns, es, cs;
      for (const SwingPoint& p : points)
        if (p.scenario == name && p.model == m && std::isfinite(p.error) && p.error > 0) {
          ns.push_back(p.elements);
          es.push_back(p.error);
          cs.push_back(p.medianCpu / undamped.duration);
        }
      Series& a = byN.addLine(modelLabel(m), ns, es);
      a.marker = modelMarker(m);
      Series& b = front.addLine(modelLabel(m), cs, es);
      b.marker = modelMarker(m);
    }
    writeChart(byN, out, std::string("swing_") + name + "_error_vs_n");
    writeChart(front, out, std::string("swing_") + name + "_front");
  }

  // ---- 2. heavy cantilever statics ------------------------------------------------------
  say("heavy cantilever statics");
  struct StaticPoint {
    RodModel model;
    int elements;
    StaticsRun run;
  };
  std::vector<StaticPoint> statics;
  for (RodModel m : allModels())
    for (int n : grid.elements)
      if (n >= minimumElements(m)) statics.push_back({m, n, {}});
  StaticPoint staticRef{RodModel::SuperClothoid, grid.referenceElements, {}};
  StaticPoint staticCheck{RodModel::SuperClothoid, grid.referenceCheckElements, {}};
  {
    std::vector<std::function<void()>> jobs;
    for (StaticPoint* p : [&] {
           std::vector<StaticPoint*> v{&staticRef, &staticCheck};
           for (StaticPoint& s : statics) v.push_back(&s);
           return v;
         }())
      jobs.push_back([p, &undamped] { p->run = runHeavyCantilever(undamped, p->model, p->elements); });
    runParallel(jobs, options.threads);
  }
  auto staticError = [&](const StaticsRun& r) {
    if (!r.converged || !staticRef.run.converged) return kNaN;
    return rmsPointDistance(r.shape, staticRef.run.shape) / undamped.length;
  };
  {
    CsvWriter csv(out / "statics_convergence.csv",
                  {"model", "N", "rms_error_over_L", "tip_x_m", "tip_y_m", "converged",
                   "iterations", "cpu_s"});
    for (const StaticPoint* p : [&] {
           std::vector<const StaticPoint*> v{&staticCheck, &staticRef};
           for (const StaticPoint& s : statics) v.push_back(&s);
           return v;
         }()) {
      csv << modelLabel(p->model) << p->elements << staticError(p->run)
          << p->run.shape.back().x() << p->run.shape.back().y()
          << std::string(p->run.converged ? "1" : "0") << p->run.iterations << p->run.cpuSeconds;
      csv.endRow();
    }
    Chart chart;
    chart.title = "heavy cantilever statics: error against N";
    chart.x.label = "elements N";
    chart.x.scale = AxisScale::Log;
    chart.y.label = "RMS centreline error / L";
    chart.y.scale = AxisScale::Log;
    for (RodModel m : allModels()) {
      std::vector<double> ns, es;
      for (const StaticPoint& p : statics) {
        const double e = staticError(p.run);
        if (p.model == m && std::isfinite(e) && e > 0) {
          ns.push_back(p.elements);
          es.push_back(e);
        }
      }
      chart.addLine(modelLabel(m), ns, es).marker = modelMarker(m);
    }
    writeChart(chart, out, "statics_error_vs_n");
  }

  // ---- 3. stability maps -----------------------------------------------------------------
  std::vector<StabilityResult> stability;
  {
    std::vector<StabilityCase> cases;
    for (StabilityMotion motion : {StabilityMotion::Swing, StabilityMotion::Unroll, StabilityMotion::Flick})
      for (RodModel m : allModels())
        for (bool adaptive : {false, true})
          for (double dt : grid.stabilitySteps)
            for (double gn : grid.stabilityGravityNumbers) {
              StabilityCase c;
              c.motion = motion;
              c.model = m;
              c.adaptive = adaptive;
              c.elements = grid.stabilityElements;
              c.dt = dt;
              c.gravityNumber = gn;
              c.duration = grid.stabilityDuration;
              c.cpuBudget = grid.stabilityBudget;
              cases.push_back(c);
            }
    say("stability maps: " + std::to_string(cases.size()) + " runs");
    stability.resize(cases.size());
    std::vector<std::function<void()>> jobs;
    // Small steps first (the long runs), for a balanced schedule.
    std::vector<std::size_t> order(cases.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return cases[a].dt < cases[b].dt; });
    for (std::size_t i : order)
      jobs.push_back([i, &cases, &stability] { stability[i] = runStability(cases[i]); });
    runParallel(jobs, options.threads);
  }
  {
    CsvWriter csv(out / "stability.csv",
                  {"motion", "model", "stepping", "N", "dt_s", "gravity_number", "EI_Nm2",
                   "outcome", "max_energy_ratio", "final_energy_ratio", "steps", "retries",
                   "cpu_s", "message"});
    for (const StabilityResult& r : stability) {
      csv << std::string(stabilityMotionName(r.setup.motion)) << modelLabel(r.setup.model)
          << std::string(r.setup.adaptive ? "adaptive" : "fixed") << r.setup.elements
          << r.setup.dt << r.setup.gravityNumber << r.bendingStiffness
          << std::string(stabilityClassName(r.outcome)) << r.maxEnergyRatio
          << r.finalEnergyRatio << r.steps << r.retries << r.cpuSeconds
          << ("\"" + r.message.substr(0, 120) + "\"");
      csv.endRow();
    }
  }
  // Geometric cell edges between grid values.
  auto edges = [](std::vector<double> v) {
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
    return std::make_pair(v, e);
  };
  for (StabilityMotion motion : {StabilityMotion::Swing, StabilityMotion::Unroll, StabilityMotion::Flick})
    for (RodModel m : allModels())
      for (bool adaptive : {false, true}) {
        Chart chart;
        chart.title = std::string("stability, ") + stabilityMotionName(motion) + ", " +
                      modelLabel(m) + " N=" + std::to_string(grid.stabilityElements) + ", " +
                      (adaptive ? "adaptive" : "fixed") + " step";
        chart.x.label = adaptive ? "largest step (s)" : "step dt (s)";
        chart.x.scale = AxisScale::Log;
        chart.y.label = "EI (N m^2)";
        chart.y.scale = AxisScale::Log;
        chart.cellMin = 0.0;
        chart.cellMax = 3.0;
        chart.cellLabel = "0 stable  1 dissipated  2 diverged  3 too slow";
        std::vector<double> eis;
        for (const StabilityResult& r : stability)
          if (std::find(eis.begin(), eis.end(), r.bendingStiffness) == eis.end())
            eis.push_back(r.bendingStiffness);
        const auto [dts, dtEdges] = edges(grid.stabilitySteps);
        const auto [eiSorted, eiEdges] = edges(eis);
        for (const StabilityResult& r : stability) {
          if (r.setup.motion != motion || r.setup.model != m || r.setup.adaptive != adaptive)
            continue;
          const std::size_t i =
              std::find(dts.begin(), dts.end(), r.setup.dt) - dts.begin();
          const std::size_t j =
              std::find(eiSorted.begin(), eiSorted.end(), r.bendingStiffness) - eiSorted.begin();
          chart.addCell(dtEdges[i], dtEdges[i + 1], eiEdges[j], eiEdges[j + 1],
                        static_cast<double>(static_cast<int>(r.outcome)));
        }
        chart.legend = false;
        writeChart(chart, out,
                   std::string("stability_") + stabilityMotionName(motion) + "_" + modelKey(m) +
                       "_" + (adaptive ? "adaptive" : "fixed"),
                   760, 520);
      }

  // ---- 4. fits: segments at equal tolerance, and the Fig. 1 case --------------------------
  std::vector<std::string> skippedSketches;
  std::vector<CorpusStroke> corpus = syntheticCorpus();
  std::size_t bundledCount = 0;
  if (grid.fitBundled) {
    std::vector<CorpusStroke> bundled = bundledCorpus(options.sketchDir, &skippedSketches);
    bundledCount = bundled.size();
    corpus.insert(corpus.end(), bundled.begin(), bundled.end());
  } else {
    corpus.resize(std::min<std::size_t>(corpus.size(), 3));
  }
  const std::vector<CurveModel> fitModels = {CurveModel::Clothoid, CurveModel::Arcs,
                                             CurveModel::Polyline};
  std::vector<FitCount> fits;
  {
    for (const CorpusStroke& s : corpus)
      for (double tol : grid.fitTolerances)
        for (CurveModel m : fitModels) {
          FitCount f;
          f.corpus = s.corpus;
          f.stroke = s.name;
          f.model = m;
          f.tolerance = tol;
          fits.push_back(f);
        }
    say("fits: " + std::to_string(fits.size()) + " fits over " + std::to_string(corpus.size()) +
        " strokes");
    std::vector<std::function<void()>> jobs;
    for (std::size_t i = 0; i < fits.size(); ++i)
      jobs.push_back([i, &fits, &corpus, &grid] {
        const CorpusStroke* s = nullptr;
        for (const CorpusStroke& c : corpus)
          if (c.corpus == fits[i].corpus && c.name == fits[i].stroke) s = &c;
        try {
          fits[i] = countSegments(*s, fits[i].model, fits[i].tolerance, grid.fitMaxSegments);
        } catch (const std::exception& e) {
          fits[i].status = FitStatus::Skipped;
          fits[i].segments = 0;
        }
      });
    runParallel(jobs, options.threads);
  }
  {
    CsvWriter csv(out / "fit_segments.csv",
                  {"corpus", "stroke", "model", "tolerance_px", "status", "segments", "rms_px",
                   "max_px", "length_px", "cpu_s"});
    for (const FitCount& f : fits) {
      csv << f.corpus << f.stroke << std::string(curveModelName(f.model)) << f.tolerance
          << std::string(fitStatusName(f.status)) << f.segments << f.rmsError << f.maxError
          << f.length << f.cpuSeconds;
      csv.endRow();
    }
    const double tol = grid.fitTolerances.size() > 1 ? grid.fitTolerances[1] : grid.fitTolerances[0];
    Chart chart;
    chart.title = "segments needed at " + fixed(tol, 1) + " px RMS (x: stroke index, see fit_segments.csv)";
    chart.x.label = "stroke";
    chart.y.label = "segments";
    chart.y.scale = AxisScale::Log;
    for (CurveModel m : fitModels) {
      std::vector<double> xs, ys;
      for (std::size_t i = 0; i < corpus.size(); ++i)
        for (const FitCount& f : fits)
          if (f.model == m && f.tolerance == tol && f.corpus == corpus[i].corpus &&
              f.stroke == corpus[i].name && f.segments > 0) {
            xs.push_back(double(i));
            ys.push_back(f.segments);
          }
      Series& s = chart.addMarkers(std::string(curveModelName(m)), xs, ys,
                                   m == CurveModel::Clothoid ? MarkerShape::Circle
                                   : m == CurveModel::Arcs  ? MarkerShape::Square
                                                            : MarkerShape::Triangle);
      s.markerSize = 7;
    }
    writeChart(chart, out, "fit_segments");
  }

  say("Fig. 1: arcs + super-circle against clothoids + super-clothoid");
  // The paper's Fig. 1 / Fig. 6 subject is a cat's tail: the bundled cat sketch's tail when
  // present, else the synthetic curl.
  CorpusStroke fig1Stroke;
  for (const CorpusStroke& s : syntheticCorpus())
    if (s.name == "log-spiral-curl") fig1Stroke = s;
  for (const CorpusStroke& s : corpus)
    if (s.corpus == "cat.svg" && s.name == "tail") fig1Stroke = s;
  Fig1Options fig1Options;
  if (options.quick) fig1Options.duration = 0.3;
  Fig1Result fig1;
  {
    std::vector<std::function<void()>> jobs;
    jobs.push_back([&] { fig1.arcs = runFig1Track(fig1Stroke, CurveModel::Arcs, fig1Options); });
    jobs.push_back(
        [&] { fig1.clothoids = runFig1Track(fig1Stroke, CurveModel::Clothoid, fig1Options); });
    runParallel(jobs, options.threads);
    fig1.stroke = fig1Stroke;
  }
  {
    CsvWriter csv(out / "fig1_curvature_jumps.csv",
                  {"t_s", "model", "elements", "max_jump_times_L", "rms_jump_times_L"});
    for (const Fig1Track* t : {&fig1.arcs, &fig1.clothoids})
      for (std::size_t k = 0; k < t->times.size(); ++k) {
        csv << t->times[k] << modelLabel(t->rodModel) << t->segments << t->maxJump[k]
            << t->rmsJump[k];
        csv.endRow();
      }
    // Frames side by side: the super-circle on the left, the super-clothoid shifted right.
    Chart frames;
    frames.title = "Fig. 1 case: arcs + super-circle (left), clothoids + super-clothoid (right)";
    frames.equalAspect = true;
    frames.x.label = "x (m)";
    frames.y.label = "y (m)";
    frames.legend = true;
    double minX = 1e300, maxX = -1e300;
    for (const auto& f : fig1.arcs.frames)
      for (const Vec2& p : f) {
        minX = std::min(minX, p.x());
        maxX = std::max(maxX, p.x());
      }
    const double shift = (maxX - minX) * 1.15;
    const std::size_t nFrames = fig1.arcs.frames.size();
    const std::size_t stride = std::max<std::size_t>(1, nFrames / 8);
    for (int side = 0; side < 2; ++side) {
      const Fig1Track& t = side == 0 ? fig1.arcs : fig1.clothoids;
      for (std::size_t k = 0; k < t.frames.size(); k += stride) {
        std::vector<double> xs, ys;
        for (const Vec2& p : t.frames[k]) {
          xs.push_back(p.x() + side * shift);
          ys.push_back(p.y());
        }
        Series& s = frames.addLine(k == 0 ? modelLabel(t.rodModel) + " N=" +
                                                std::to_string(t.segments)
                                          : "",
                                   xs, ys);
        s.color = Chart::paletteColor(side);
        s.color.a = 0.35 + 0.65 * double(k) / double(std::max<std::size_t>(1, t.frames.size() - 1));
        std::vector<double> nx, ny;
        for (const Vec2& p : t.nodes[k]) {
          nx.push_back(p.x() + side * shift);
          ny.push_back(p.y());
        }
        Series& n = frames.addMarkers("", nx, ny, MarkerShape::Circle);
        n.color = s.color;
        n.markerSize = 3;
      }
    }
    writeChart(frames, out, "fig1_frames", 1200, 600);

    Chart jumps;
    jumps.title = "curvature jumps at the nodes along the motion";
    jumps.x.label = "t (s)";
    jumps.y.label = "max |kappa+ - kappa-| L over interior nodes";
    for (const Fig1Track* t : {&fig1.arcs, &fig1.clothoids})
      jumps.addLine(modelLabel(t->rodModel) + " N=" + std::to_string(t->segments), t->times,
                    t->maxJump);
    writeChart(jumps, out, "fig1_curvature_jumps");

    Chart kappa;
    kappa.title = "curvature along the rod at t = " + fixed(fig1.arcs.times.empty() ? 0 : fig1.arcs.times.back(), 2) + " s";
    kappa.x.label = "s (m)";
    kappa.y.label = "curvature (1/m)";
    for (const Fig1Track* t : {&fig1.arcs, &fig1.clothoids})
      kappa.addLine(modelLabel(t->rodModel), t->arcLength, t->curvature);
    writeChart(kappa, out, "fig1_curvature");

    // The two fits over the input stroke (pixels, y down), arcs left, clothoids right.
    // (render's plotFits is declared but not linked yet, so the Chart draws them.)
    Chart fitChart;
    fitChart.title = "Fig. 1 fits at " + fixed(fig1Options.tolerance, 1) + " px: arcs (left), clothoids (right), nodes marked";
    fitChart.equalAspect = true;
    fitChart.y.inverted = true;
    fitChart.x.label = "x (px)";
    fitChart.y.label = "y (px)";
    double pminX = 1e300, pmaxX = -1e300;
    for (const Vec2& p : fig1Stroke.points) {
      pminX = std::min(pminX, p.x());
      pmaxX = std::max(pmaxX, p.x());
    }
    const double pshift = (pmaxX - pminX) * 1.15;
    for (int side = 0; side < 2; ++side) {
      const Fig1Track& t = side == 0 ? fig1.arcs : fig1.clothoids;
      std::vector<double> ix, iy, fx, fy, nx, ny;
      for (const Vec2& p : fig1Stroke.points) {
        ix.push_back(p.x() + side * pshift);
        iy.push_back(p.y());
      }
      for (const Vec2& p : t.fit.sample(600)) {
        fx.push_back(p.x() + side * pshift);
        fy.push_back(p.y());
      }
      for (const Vec2& p : t.fit.nodePositions()) {
        nx.push_back(p.x() + side * pshift);
        ny.push_back(p.y());
      }
      Series& in = fitChart.addLine(side == 0 ? "input" : "", ix, iy);
      in.color = Rgba{0.6, 0.6, 0.6, 1.0};
      in.lineWidth = 4.0;
      fitChart.addLine(std::string(curveModelName(t.fitModel)) + " (" + std::to_string(t.segments) + ")", fx, fy)
          .color = Chart::paletteColor(side);
      Series& nodes = fitChart.addMarkers("", nx, ny, MarkerShape::Circle);
      nodes.color = Chart::paletteColor(side);
    }
    writeChart(fitChart, out, "fig1_fits", 1200, 600);
  }

  // ---- 5. the model-choice table and RESULTS.md -------------------------------------------
  {
    std::ofstream inc(out / "model_choice_table.inc");
    if (!inc) throw std::runtime_error("cannot write " + (out / "model_choice_table.inc").string());
    inc.precision(6);
    inc << "// Generated by `superclothoid compare" << (options.quick ? " --quick" : "")
        << "`: the undamped swinging cantilever (L = " << undamped.length
        << " m, rhoS g L^3 / EI = " << undamped.gravityNumber << ", " << undamped.duration
        << " s), error = RMS centreline distance to the super-clothoid N=" << grid.referenceElements
        << " reference / L, cost = median thread CPU s per simulated s. Do not edit.\n";
    inc << "constexpr double kFrontTimeStep = " << grid.dt << ";\n";
    inc << "const FrontPoint kFront[] = {\n";
    for (const SwingPoint& p : points) {
      if (p.scenario != "undamped" || !std::isfinite(p.error)) continue;
      inc << "    {RodModel::"
          << (p.model == RodModel::SuperClothoid ? "SuperClothoid"
              : p.model == RodModel::SuperCircle ? "SuperCircle"
                                                 : "RigidChain")
          << ", " << p.elements << ", " << p.error << ", " << p.medianCpu / undamped.duration
          << "},\n";
    }
    inc << "};\n";
  }

  say("RESULTS.md");
  std::ostringstream md;
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
  const double processCpu = double(std::clock()) / CLOCKS_PER_SEC - processCpuStart;
  md << "# Comparison study: super-clothoid, super-circle, rigid chain\n\n";
  md << "Generated by `" << options.commandLine << "`"
     << (options.quick ? " (**quick grid**: not the published numbers)" : "") << " in "
     << fixed(wall, 0) << " s wall time (" << fixed(processCpu, 0) << " s CPU over "
     << options.threads << " threads). Every number below is measured by that run; the CSV "
     << "files beside this page hold every point.\n\n";

  auto swingLookup = [&](const std::string& scenario, RodModel m, int n) -> const SwingPoint* {
    for (const SwingPoint& p : points)
      if (p.scenario == scenario && p.model == m && p.elements == n) return &p;
    return nullptr;
  };
  md << "## 1. Swinging cantilever: accuracy and cost\n\n";
  md << "A cantilever of length L = " << undamped.length << " m, rhoS = "
     << undamped.massPerLength << " kg/m, EI = " << sci(undamped.bendingStiffness(), 3)
     << " N m^2 (rhoS g L^3 / EI = " << undamped.gravityNumber
     << ", a large swing), clamped at its left end, straight and horizontal at rest, released "
        "under gravity at t = 0 and simulated for "
     << undamped.duration << " s (small-amplitude first-mode period "
     << fixed(undamped.firstModePeriod(), 2)
     << " s). Undamped, and lightly damped with internal damping mu = "
     << damped.internalDamping
     << " s. Every model steps with the same fixed step dt = " << sci(grid.dt, 0)
     << " s (semi-implicit Euler), so the error isolates the spatial discretisation; the "
        "reference is the super-clothoid at N = "
     << grid.referenceElements << " with the same step. Error = RMS over "
     << int(std::lround(undamped.duration / undamped.frameInterval)) << " frames (every "
     << undamped.frameInterval << " s) and " << undamped.samples
     << " points uniform in arc length of the distance to the reference, divided by L. Cost = "
        "thread CPU time (CLOCK_THREAD_CPUTIME_ID) of the stepping per simulated second, the "
        "median of "
     << grid.repeatsBelow << " repeats for runs under " << grid.repeatCpuBelow
     << " s; two runs were in flight at a time on the 2 cores (each timed on its own thread), "
        "and other engineers were using the machine, so costs carry some noise.\n\n";
  md << "Reference convergence (reference_convergence.csv):\n\n| scenario | run | N | dt (s) | error "
        "against the reference |\n|---|---|---|---|---|\n";
  for (const RefRun& r : refs) {
    if (r.what == "reference") continue;
    md << "| " << r.scenario << " | " << r.what << " | " << r.elements << " | " << sci(r.dt, 1)
       << " | " << percent(swingError(r.run, findRef(r.scenario, "reference").run, undamped.length))
       << " |\n";
  }
  md << "\nThe N check bounds the reference's own spatial error; the dt checks show the time "
        "discretisation error, which is common to all models in the comparison (they use the "
        "same step) and therefore not part of the error below.\n\n";
  md << "![error vs N](swing_undamped_error_vs_n.png)\n![front](swing_undamped_front.png)\n\n";
  md << "![error vs N, damped](swing_damped_error_vs_n.png)\n![front, damped](swing_damped_front.png)\n\n";
  md << "| model | N | error (undamped) | error (damped) | CPU per simulated s |\n|---|---|---|---|---|\n";
  for (RodModel m : allModels())
    for (int n : grid.elements) {
      const SwingPoint* u = swingLookup("undamped", m, n);
      const SwingPoint* d = swingLookup("damped", m, n);
      if (!u) continue;
      md << "| " << modelLabel(m) << " | " << n << " | " << percent(u->error) << " | "
         << (d ? percent(d->error) : "n/a") << " | " << ms(u->medianCpu / undamped.duration)
         << " |\n";
    }
  md << "\n### Elements and CPU time for 1% and 0.1% error\n\n"
        "The smallest measured N whose error is at or below the target (no interpolation), "
        "and its CPU time per simulated second:\n\n"
        "| model | scenario | 1%: N | 1%: CPU/sim s | 0.1%: N | 0.1%: CPU/sim s |\n|---|---|---|---|---|---|\n";
  std::map<std::pair<std::string, int>, std::pair<int, double>> need;  // (model,target)->(N,cpu)
  for (const char* sc : {"undamped", "damped"})
    for (RodModel m : allModels()) {
      md << "| " << modelLabel(m) << " | " << sc;
      for (double target : {1e-2, 1e-3}) {
        const SwingPoint* best = nullptr;
        for (const SwingPoint& p : points)
          if (p.scenario == sc && p.model == m && std::isfinite(p.error) && p.error <= target &&
              (!best || p.elements < best->elements))
            best = &p;
        if (best) {
          md << " | " << best->elements << " | " << ms(best->medianCpu / undamped.duration);
          if (std::string(sc) == "undamped")
            need[{modelLabel(m), target == 1e-2 ? 2 : 3}] = {best->elements, best->medianCpu / undamped.duration};
        } else {
          md << " | not reached (N <= " << grid.elements.back() << ") | n/a";
        }
      }
      md << " |\n";
    }
  md << "\nSpeed: cost ratios at equal target (undamped), from the table above:\n\n";
  for (int t : {2, 3}) {
    auto sc = need.find({modelLabel(RodModel::SuperClothoid), t});
    for (RodModel m : {RodModel::SuperCircle, RodModel::RigidChain}) {
      auto o = need.find({modelLabel(m), t});
      if (sc != need.end() && o != need.end())
        md << "- " << (t == 2 ? "1%" : "0.1%") << ": " << modelLabel(m) << " N=" << o->second.first
           << " costs " << fixed(o->second.second / sc->second.second, 2)
           << "x the super-clothoid N=" << sc->second.first << ".\n";
    }
  }
  md << "\nThe paper's Fig. 7 claim (4 super-clothoid elements match 8 super-circle and 20 "
        "rigid-chain elements), measured here (undamped):";
  for (auto [m, n] : std::vector<std::pair<RodModel, int>>{{RodModel::SuperClothoid, 4},
                                                          {RodModel::SuperCircle, 8},
                                                          {RodModel::RigidChain, 16},
                                                          {RodModel::RigidChain, 24}}) {
    const SwingPoint* p = swingLookup("undamped", m, n);
    if (p) md << " " << modelLabel(m) << " N=" << n << ": " << percent(p->error) << ", " << ms(p->medianCpu / undamped.duration) << " CPU/sim s;";
  }
  md << " (20 is not on our grid; 16 and 24 bracket it).\n";
  {
    const SwingPoint* a = swingLookup("undamped", RodModel::SuperClothoid, 8);
    const SwingPoint* b = swingLookup("undamped", RodModel::SuperCircle, 8);
    const SwingPoint* c = swingLookup("undamped", RodModel::RigidChain, 8);
    if (a && b && c)
      md << "\nPer-step cost at equal N = 8: super-clothoid " << ms(a->medianCpu / a->run.steps)
         << ", super-circle " << ms(b->medianCpu / b->run.steps) << ", rigid chain "
         << ms(c->medianCpu / c->run.steps)
         << " per step (the paper's 300x came from hand-coded super-circle integrals; ours "
            "share one quadrature-based implementation, so the models cost about the same per "
            "coordinate).\n";
  }

  md << "\n## 2. Heavy cantilever statics\n\nThe same rod at static equilibrium under its own "
        "weight (solveStatics, Newton), against the super-clothoid N = "
     << grid.referenceElements << " (statics_convergence.csv). Reference check: N = "
     << grid.referenceCheckElements << " differs by " << percent(staticError(staticCheck.run))
     << "; reference tip at (" << fixed(staticRef.run.shape.back().x(), 4) << ", "
     << fixed(staticRef.run.shape.back().y(), 4) << ") m.\n\n![statics](statics_error_vs_n.png)\n\n"
     << "| model | ";
  for (int n : grid.elements) md << "N=" << n << " | ";
  md << "\n|---|";
  for (std::size_t i = 0; i < grid.elements.size(); ++i) md << "---|";
  md << "\n";
  for (RodModel m : allModels()) {
    md << "| " << modelLabel(m) << " | ";
    for (int n : grid.elements) {
      const StaticPoint* f = nullptr;
      for (const StaticPoint& p : statics)
        if (p.model == m && p.elements == n) f = &p;
      md << (f ? (f->run.converged ? percent(staticError(f->run)) : std::string("no conv.")) : std::string("-")) << " | ";
    }
    md << "\n";
  }

  md << "\n## 3. Stability: which step sizes each model survives\n\n"
        "Undamped, N = "
     << grid.stabilityElements << ", over " << stability.size()
     << " runs of " << grid.stabilityDuration
     << " s (stability.csv). Three motions: *swing* (the horizontal release above), *unroll* "
        "(the rod starts rolled into a half circle with a straight rest shape and is released "
        "under gravity: large and fast, the case where the paper saw fixed steps diverge) and "
        "*flick* (straight, given a uniform curvature rate of 40/L per s, tip speed about 8 m/s). "
        "EI covers three decades, rhoS g L^3 / EI from "
     << grid.stabilityGravityNumbers.front() << " to " << grid.stabilityGravityNumbers.back()
     << ". Classes: stable (energy stays below 10x and keeps over half), dissipated (keeps "
        "less than half: numerical damping), diverged (energy x10, NaN, or the stepper gave "
        "up), too slow (adaptive steps shrank until the "
     << grid.stabilityBudget << " s CPU budget ran out). Energy is measured above the lowest "
        "possible gravity energy, -rhoS g L^2 / 2.\n\n";
  std::vector<double> sortedSteps = grid.stabilitySteps;
  std::sort(sortedSteps.begin(), sortedSteps.end());
  auto isBad = [](const StabilityResult& r) {
    return r.outcome == StabilityClass::Diverged || r.outcome == StabilityClass::TooSlow;
  };
  md << "Largest step (s) up to which no run diverged, over all " << grid.stabilityGravityNumbers.size()
     << " stiffnesses:\n\n| model | stepping | swing | unroll | flick |\n|---|---|---|---|---|\n";
  for (RodModel m : allModels())
    for (bool adaptive : {false, true}) {
      md << "| " << modelLabel(m) << " | " << (adaptive ? "adaptive" : "fixed");
      for (StabilityMotion motion : {StabilityMotion::Swing, StabilityMotion::Unroll, StabilityMotion::Flick}) {
        double survive = 0.0;
        for (double dt : sortedSteps) {
          bool bad = false;
          for (const StabilityResult& r : stability)
            if (r.setup.motion == motion && r.setup.model == m && r.setup.adaptive == adaptive &&
                r.setup.dt == dt && isBad(r))
              bad = true;
          if (bad) break;
          survive = dt;
        }
        md << " | " << (survive > 0 ? shortNumber(survive) : std::string("none"));
      }
      md << " |\n";
    }
  md << "\nEvery run, as counts over the stiffnesses: stable / dissipated / diverged (+ too slow):\n\n";
  for (StabilityMotion motion : {StabilityMotion::Swing, StabilityMotion::Unroll, StabilityMotion::Flick}) {
    md << "*" << stabilityMotionName(motion) << "*\n\n| model | stepping |";
    for (double dt : sortedSteps) md << " " << shortNumber(dt) << " |";
    md << "\n|---|---|";
    for (std::size_t i = 0; i < sortedSteps.size(); ++i) md << "---|";
    md << "\n";
    for (RodModel m : allModels())
      for (bool adaptive : {false, true}) {
        md << "| " << modelLabel(m) << " | " << (adaptive ? "adaptive" : "fixed") << " |";
        for (double dt : sortedSteps) {
          int c[4] = {0, 0, 0, 0};
          for (const StabilityResult& r : stability)
            if (r.setup.motion == motion && r.setup.model == m && r.setup.adaptive == adaptive &&
                r.setup.dt == dt)
              ++c[static_cast<int>(r.outcome)];
          md << " " << c[0] << "/" << c[1] << "/" << c[2];
          if (c[3]) md << "+" << c[3];
          md << " |";
        }
        md << "\n";
      }
    md << "\n";
  }
  md << "Which stiffness diverged where is in stability.csv and the heat maps (x: step, y: EI).\n\n";
  for (StabilityMotion motion : {StabilityMotion::Swing, StabilityMotion::Unroll, StabilityMotion::Flick})
    for (bool adaptive : {false, true})
      for (RodModel m : allModels())
        md << "![" << stabilityMotionName(motion) << " " << modelKey(m) << "](stability_"
           << stabilityMotionName(motion) << "_" << modelKey(m) << "_"
           << (adaptive ? "adaptive" : "fixed") << ".png)\n";

  md << "\n## 4. Fits: segments at equal tolerance\n\nEvery stroke of the corpus ("
     << corpus.size() << " strokes: the synthetic corpus"
     << (grid.fitBundled ? std::string(" and the bundled sketches under ") + options.sketchDir.string() +
                               " (" + std::to_string(bundledCount) + " strokes found)"
                         : std::string(""))
     << ") fitted by fitStroke with clothoids, arcs and polylines at the same RMS tolerance, "
        "model selection picking the fewest segments (at most "
     << grid.fitMaxSegments << "; fit_segments.csv)."
     << (skippedSketches.empty() ? "" : " Sketches that could not be read:");
  for (const std::string& s : skippedSketches) md << " `" << s << "`;";
  md << "\n\n![segments](fit_segments.png)\n\n| stroke | tol (px) | clothoids | arcs | polyline |\n|---|---|---|---|---|\n";
  std::map<double, std::array<double, 3>> totals;
  std::map<double, std::array<int, 3>> missed;
  for (const CorpusStroke& s : corpus)
    for (double tol : grid.fitTolerances) {
      md << "| " << s.corpus << ": " << s.name << " | " << tol;
      for (std::size_t k = 0; k < fitModels.size(); ++k) {
        for (const FitCount& f : fits)
          if (f.corpus == s.corpus && f.stroke == s.name && f.tolerance == tol &&
              f.model == fitModels[k]) {
            md << " | " << f.segments << (f.status == FitStatus::Ok ? "" : f.status == FitStatus::Skipped ? " (failed)" : " (tol. not met)");
            totals[tol][k] += f.segments;
            if (f.status != FitStatus::Ok) missed[tol][k]++;
          }
      }
      md << " |\n";
    }
  md << "\nTotals over the corpus:\n\n";
  for (const auto& [tol, t] : totals) {
    md << "- " << tol << " px: clothoids " << t[0] << ", arcs " << t[1] << ", polylines " << t[2];
    if (t[0] > 0) md << " (arcs/clothoids = " << fixed(t[1] / t[0], 2) << ", polylines/clothoids = " << fixed(t[2] / t[0], 2) << ")";
    const auto& ms_ = missed[tol];
    if (ms_[0] + ms_[1] + ms_[2] > 0)
      md << "; fits that missed the tolerance at the segment cap (counted at the cap): clothoids "
         << ms_[0] << ", arcs " << ms_[1] << ", polylines " << ms_[2];
    md << ".\n";
  }

  md << "\n## 5. The paper's Fig. 1 case\n\nThe `" << fig1Stroke.corpus << ": " << fig1Stroke.name
     << "` stroke fitted at " << fig1Options.tolerance << " px RMS with arcs ("
     << fig1.arcs.segments << " segments, RMS " << fixed(fig1.arcs.fitRms, 2) << " px) and with clothoids ("
     << fig1.clothoids.segments << " segments, RMS " << fixed(fig1.clothoids.fitRms, 2)
     << " px), mapped at " << fig1Options.pixelsPerMeter << " px/m, clamped at its first point, rest "
        "shape as drawn, rhoS g L^3 / EI = "
     << fig1Options.gravityNumber << ", mu = " << fig1Options.internalDamping << " s, dt = "
     << sci(fig1Options.dt, 0) << " s, " << fig1Options.duration
     << " s; simulated as a super-circle and a super-clothoid. Curvature jumps at the interior "
        "nodes, |kappa(s_j+) - kappa(s_j-)| L, evaluated on the simulated curve at every frame "
        "(fig1_curvature_jumps.csv):\n\n";
  for (const Fig1Track* t : {&fig1.arcs, &fig1.clothoids}) {
    double mx = 0.0, mean = 0.0;
    for (double j : t->maxJump) {
      mx = std::max(mx, j);
      mean += j;
    }
    if (!t->maxJump.empty()) mean /= double(t->maxJump.size());
    md << "- " << modelLabel(t->rodModel) << " (N = " << t->segments << "): largest jump "
       << sci(mx, 2) << ", mean over frames of the per-frame largest " << sci(mean, 2)
       << (t->ok ? "" : " (run stopped: " + t->message + ")") << ".\n";
  }
  md << "\n![frames](fig1_frames.png)\n![fits](fig1_fits.png)\n![jumps](fig1_curvature_jumps.png)\n![curvature](fig1_curvature.png)\n";

  md << "\n## 6. Model no more than a scene needs\n\n"
        "`apps/support/model_choice.h` answers `chooseModel(targetError)` with the cheapest "
        "(model, N) of the undamped front above whose measured error is at or below the "
        "target, and a one-line reason; the table it uses is `model_choice_table.inc` in this "
        "directory, written by this command and compiled into the tool (re-run `superclothoid "
        "compare -o docs/results` and rebuild to update it). With this run's table:\n\n";
  {
    // Mirror chooseModel on the fresh numbers (the compiled table may be older).
    for (double target : {0.05, 0.01, 0.001}) {
      const SwingPoint* best = nullptr;
      for (const SwingPoint& p : points)
        if (p.scenario == "undamped" && std::isfinite(p.error) && p.error <= target &&
            (!best || p.medianCpu < best->medianCpu))
          best = &p;
      md << "- target " << percent(target) << ": "
         << (best ? modelLabel(best->model) + " N=" + std::to_string(best->elements) + " (" +
                        percent(best->error) + ", " + ms(best->medianCpu / undamped.duration) +
                        " CPU per simulated s)"
                  : std::string("not reached"))
         << "\n";
    }
  }
  md << "\nHow the element count follows from the fit tolerance: a stroke fitted at a tolerance "
        "(FitOptions::tolerance, px RMS) gets the fewest segments of its model that meet it "
        "(section 4 counts them per model); "
        "each segment becomes one element, so the fit fixes the rod's N for the drawn shape. "
        "The dynamics may need more: `elementsForRod(choice, fitSegments)` returns max(N of "
        "the choice, N of the fit), never fewer than the fit, so the rod stays as drawn and "
        "moves within the target error. A scene's relative target error is its tolerance "
        "over the rod length (e.g. 1 px on a 500 px stroke is 0.2%).\n";
  md << "\n## What is not measured here\n\n"
        "- Costs use one shared quadrature implementation for the three models; there are no "
        "hand-coded super-circle integrals, so the paper's 300x is not reproduced or refuted "
        "by these numbers.\n"
        "- Errors isolate the spatial discretisation at one step (dt = "
     << sci(grid.dt, 0) << " s); the time-step error is shown separately for the reference.\n";

  std::ofstream file(out / "RESULTS.md");
  if (!file) throw std::runtime_error("cannot write " + (out / "RESULTS.md").string());
  file << md.str();
  say("done in " + fixed(wall, 0) + " s");
}

}  // namespace sc::study
