// Geometry benchmarks: Fresnel, generalized Fresnel and clothoid point evaluation.
//   build/apps/bench/bench_geometry --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "superclothoid/geometry/curve.h"
#include "superclothoid/geometry/fresnel.h"

// The libraries this program uses, under the sc:: names it writes.
namespace sc {
using namespace sc::geometry;
}  // namespace sc

namespace {

// Arguments cycle through a fixed table so that branch prediction does not learn one case.
struct Args {
  std::vector<double> a, b, c;
};

Args makeArgs(double aScale, double bScale) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  Args args;
  for (int i = 0; i < 1024; ++i) {
    args.a.push_back(aScale * uni(rng));
    args.b.push_back(bScale * uni(rng));
    args.c.push_back(3.0 * uni(rng));
  }
  return args;
}

void BM_Fresnel(benchmark::State& state) {
  const double range = static_cast<double>(state.range(0));
  std::vector<double> xs;
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> uni(0.0, range);
  for (int i = 0; i < 1024; ++i) xs.push_back(uni(rng));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sc::fresnel(xs[i++ & 1023]));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Fresnel)->Arg(1)->Arg(5)->Arg(100);

// Generalized Fresnel in the regimes of the project: a = curvature slope * l^2, b = k l.
void BM_GeneralizedFresnel(benchmark::State& state, double aScale, double bScale) {
  const Args args = makeArgs(aScale, bScale);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 1023;
    benchmark::DoNotOptimize(sc::generalizedFresnel(args.a[k], args.b[k], args.c[k]));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(BM_GeneralizedFresnel, small_slope_a1e-3_b1, 1e-3, 1.0);
BENCHMARK_CAPTURE(BM_GeneralizedFresnel, rod_a0.5_b1, 0.5, 1.0);
BENCHMARK_CAPTURE(BM_GeneralizedFresnel, curly_a10_b10, 10.0, 10.0);
BENCHMARK_CAPTURE(BM_GeneralizedFresnel, extreme_a1e4_b1e4, 1e4, 1e4);

void BM_ClothoidCurvePosition(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  std::vector<double> lengths(n, 1.0 / static_cast<double>(n));
  std::vector<double> kappa(n + 1);
  for (std::size_t j = 0; j <= n; ++j) kappa[j] = 2.0 * std::sin(1.0 + static_cast<double>(j));
  const sc::AngleBasisCurve curve(sc::CurveModel::Clothoid, sc::Vec2(0, 0), 0.3, lengths, kappa);
  double s = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(curve.position(s));
    s += 0.0137;
    if (s > 1.0) s -= 1.0;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ClothoidCurvePosition)->Arg(4)->Arg(32);

void BM_ClothoidCurveRebuild(benchmark::State& state) {
  // Setting new coordinates recomputes every node (what a simulator step costs in geometry).
  const auto n = static_cast<std::size_t>(state.range(0));
  std::vector<double> lengths(n, 1.0 / static_cast<double>(n));
  std::vector<double> kappa(n + 1, 0.5);
  sc::AngleBasisCurve curve(sc::CurveModel::Clothoid, sc::Vec2(0, 0), 0.3, lengths, kappa);
  double phase = 0.0;
  for (auto _ : state) {
    for (std::size_t j = 0; j <= n; ++j) kappa[j] = std::sin(phase + static_cast<double>(j));
    curve.setCoordinates(kappa);
    phase += 0.01;
    benchmark::DoNotOptimize(curve.nodePositions().back());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ClothoidCurveRebuild)->Arg(10);

}  // namespace

BENCHMARK_MAIN();
