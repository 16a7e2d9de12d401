// Fitting speed and quality over a corpus of strokes: synthetic G2 clothoid splines (1-6
// segments, noise-free and noisy, 50-300 points) and the strokes of the bundled sketches.
// Prints a table per model (segments, RMS, time per stroke: median and mean); the numbers go
// to docs/performance/fitting.md. Each stroke's time is the median of kPasses fits of it
// (the fit is deterministic; the passes only filter this machine's noise).
// Run: build/apps/bench/bench_fitting
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "superclothoid/fitting/fit.h"
#include "superclothoid/fitting/sketch.h"

namespace {

using namespace sc::geometry;
using namespace sc::fitting;

struct CorpusStroke {
  std::vector<Vec2> points;
  bool closed = false;
  int kind = 3;  // 0, 1, 2: synthetic with noise 0 / 0.2% / 0.4% of the length; 3: sketch
};
constexpr const char* kKindNames[] = {"synthetic, no noise", "synthetic, noise 0.2%",
                                      "synthetic, noise 0.4%", "bundled sketches"};

std::vector<CorpusStroke> corpus() {
  static std::vector<CorpusStroke> strokes = [] {
    std::vector<CorpusStroke> out;
    std::mt19937 rng(2024);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int k = 0; k < 120; ++k) {
      const int segments = 1 + k % 6;
      const double length = 200.0 + 200.0 * unit(rng);
      std::vector<double> lengths, kappa;
      for (int e = 0; e < segments; ++e)
        lengths.push_back(length / segments * (0.6 + 0.8 * unit(rng)));
      for (int j = 0; j <= segments; ++j)
        kappa.push_back((j % 2 ? -1 : 1) * (0.3 + 0.7 * unit(rng)) * 5.0 / length);
      const AngleBasisCurve truth(CurveModel::Clothoid, Vec2(300, 300), 6.28 * unit(rng), lengths,
                                  kappa);
      const int count = 50 + static_cast<int>(250 * unit(rng));
      std::vector<Vec2> points = truth.sample(static_cast<std::size_t>(count));
      const double sigma = (k % 3) * 0.002 * length;  // 0, 0.2% and 0.4% of the length
      std::normal_distribution<double> noise(0.0, sigma > 0 ? sigma : 1.0);
      if (sigma > 0)
        for (Vec2& p : points) p += Vec2(noise(rng), noise(rng));
      out.push_back({points, false, k % 3});
    }
    // The bundled sketches, found from this source file (apps/bench/ -> samples/sketches/).
    const std::filesystem::path dir =
        std::filesystem::path(__FILE__).parent_path().parent_path().parent_path() / "samples" /
        "sketches";
    if (std::filesystem::exists(dir))
      for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        try {
          for (const SketchStroke& s : readSketch(entry.path()).strokes)
            out.push_back({s.points, s.closed, 3});
        } catch (const std::exception&) {
        }
      }
    return out;
  }();
  return strokes;
}

constexpr int kPasses = 5;

void printTable() {
  const auto strokes = corpus();
  std::printf(
      "\nCorpus: %zu strokes (120 synthetic G2 splines, 50-300 points, noise 0 / 0.2%% / 0.4%% of\n"
      "the length; plus the strokes of samples/sketches), tolerance 1 px, one thread; a stroke's\n"
      "time is the median of %d fits.\n\n",
      strokes.size(), kPasses);
  std::printf(
      "| model    | strokes | mean segments | mean RMS (px) | max RMS (px) | median ms/stroke | "
      "median ms, 50-300 pts | mean ms/stroke | p90 ms/stroke | LM steps/stroke |\n");
  std::printf(
      "|----------|--------:|--------------:|--------------:|-------------:|-----------------:|----"
      "------------------:|---------------:|--------------:|-----------------:|\n");
  auto median = [](std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::vector<double> byKind[4];
  for (CurveModel model : {CurveModel::Clothoid, CurveModel::Arcs, CurveModel::Polyline}) {
    FitOptions options;
    options.model = model;
    std::vector<double> times, midSized;
    double segments = 0, rms = 0, worst = 0, iterations = 0;
    int fitted = 0;
    for (const CorpusStroke& s : strokes) {
      StrokeFit fit;
      std::vector<double> passes;
      for (int pass = 0; pass < kPasses; ++pass) {
        const auto start = std::chrono::steady_clock::now();
        fit = fitStroke(s.points, options, s.closed);
        passes.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count());
      }
      times.push_back(median(passes));
      // The speed bar is over strokes of 50-300 points.
      if (s.points.size() >= 50 && s.points.size() <= 300) midSized.push_back(times.back());
      if (fit.status == FitStatus::Skipped) continue;
      ++fitted;
      segments += fit.segments;
      rms += fit.rmsError;
      worst = std::max(worst, fit.rmsError);
      iterations += fit.solverIterations;
    }
    if (model == CurveModel::Clothoid)
      for (std::size_t i = 0; i < strokes.size(); ++i) byKind[strokes[i].kind].push_back(times[i]);
    std::vector<double> sorted = times;
    std::sort(sorted.begin(), sorted.end());
    double mean = 0;
    for (double t : times) mean += t;
    std::printf(
        "| %-8s | %7d | %13.2f | %13.3f | %12.3f | %16.3f | %15.3f (%3zu) | %14.3f | %13.3f | "
        "%15.1f |\n",
        std::string(curveModelName(model)).c_str(), fitted, segments / fitted, rms / fitted, worst,
        median(times), median(midSized), midSized.size(), mean / static_cast<double>(times.size()),
        sorted[sorted.size() * 9 / 10], iterations / fitted);
  }
  std::printf(
      "\nClothoids by kind of stroke (all sizes):\n\n| strokes | count | median ms/stroke "
      "|\n|---|--:|--:|\n");
  for (int k = 0; k < 4; ++k)
    std::printf("| %s | %zu | %.3f |\n", kKindNames[k], byKind[k].size(), median(byKind[k]));
  std::printf("\n");
}

void BM_FitCorpus(benchmark::State& state) {
  const auto strokes = corpus();
  FitOptions options;
  options.model = static_cast<CurveModel>(state.range(0));
  for (auto _ : state)
    for (const CorpusStroke& s : strokes)
      benchmark::DoNotOptimize(fitStroke(s.points, options, s.closed));
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * strokes.size()));
  state.SetLabel(std::string(curveModelName(options.model)));
}
BENCHMARK(BM_FitCorpus)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

int main(int argc, char** argv) {
  printTable();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
