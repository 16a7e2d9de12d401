// Fitting time against the number of points of one stroke (issue 19: 1e6 points took 110 s;
// the bar is 5 s). Each stroke is one SVG path of n points, read by parseSvg and fitted by
// fitSketch at the default options, so the reader is timed too:
//   spiral:   a 3-turn spiral (radius 100-300 px) with Gaussian noise of 0.3 px per point,
//             a dense pen stroke (the points far closer than the noise);
//   clean:    the same spiral without noise (coordinates to 0.001 px);
//   sawtooth: a zigzag of n vertices 0.05 px apart and 5 px high, every vertex a corner
//             candidate (the case that was quadratic in the corner search).
// The table goes to docs/PERFORMANCE.md. Run: build/apps/bench/bench_fit_points
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>

#include <benchmark/benchmark.h>

#include "superclothoid/fitting/fit.h"
#include "superclothoid/fitting/sketch.h"

namespace {

using namespace sc::geometry;
using namespace sc::fitting;

std::string svgPath(int kind, std::size_t n) {
  std::mt19937 rng(19);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::string d = "M";
  d.reserve(n * 20);
  char buffer[64];
  for (std::size_t i = 0; i < n; ++i) {
    double x, y;
    if (kind == 0 || kind == 2) {
      const double t = static_cast<double>(i) / static_cast<double>(n - 1);
      const double a = 6.0 * std::numbers::pi * t, r = 100.0 + 200.0 * t;
      const double sigma = kind == 0 ? 1.0 : 0.0;
      x = 400.0 + r * std::cos(a) + sigma * noise(rng);
      y = 400.0 + r * std::sin(a) + sigma * noise(rng);
    } else {
      x = 0.05 * static_cast<double>(i);
      y = 5.0 * static_cast<double>(i % 2);
    }
    std::snprintf(buffer, sizeof buffer, " %.3f %.3f", x, y);
    d += buffer;
    if (i == 0) d += " L";
  }
  return "<svg xmlns=\"http://www.w3.org/2000/svg\"><path d=\"" + d +
         "\" fill=\"none\" stroke=\"black\"/></svg>";
}

void BM_FitPoints(benchmark::State& state) {
  const int kind = static_cast<int>(state.range(0));
  const auto n = static_cast<std::size_t>(state.range(1));
  const std::string svg = svgPath(kind, n);
  const FitOptions options;
  SketchFit fit;
  for (auto _ : state) {
    fit = fitSketch(parseSvg(svg, "bench.svg"), options);
    benchmark::DoNotOptimize(fit);
  }
  int segments = 0;
  for (const StrokeReport& r : fit.reports) segments += r.segments;
  state.counters["points"] = static_cast<double>(n);
  state.counters["segments"] = segments;
  state.counters["us_per_point"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate |
                                                     benchmark::Counter::kInvert);
  state.SetLabel(kind == 0 ? "spiral" : kind == 1 ? "sawtooth" : "clean spiral");
}
BENCHMARK(BM_FitPoints)
    ->ArgsProduct({{0, 2, 1}, {10'000, 100'000, 300'000, 1'000'000}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
