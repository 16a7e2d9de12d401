// One step of each integrator (docs/DESIGN.md, Time stepping) at N = 10, super-clothoid:
// the cost of the implicit midpoint against the semi-implicit step (issue 15: at most 3x).
//
//   build/apps/bench/bench_integrator --benchmark_repetitions=7 --benchmark_report_aggregates_only=true
//
// The rod is the undamped heavy cantilever (L = 0.4 m, rhoS = 0.02 kg/m,
// rhoS g L^3 / EI = 10) released from horizontal, stepped at fixed h (1/60 s: the animation
// step; 1 ms: a fine step), restarting from the initial state every 300 steps (5 s of swing
// at 1/60 s) so the shapes stay representative.
#include <benchmark/benchmark.h>

#include "superclothoid/physics/world.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::physics;
}  // namespace sc

namespace {

sc::World makeWorld(sc::Integrator integrator) {
  constexpr std::size_t N = 10;
  const double L = 0.4, rhoS = 0.02, EI = rhoS * 9.81 * L * L * L / 10.0;
  const sc::AngleBasisCurve shape(sc::CurveModel::Clothoid, sc::Vec2(0, 0), 0.0,
                                  std::vector<double>(N, L / N), std::vector<double>(N + 1, 0.0));
  sc::World world(sc::Vec2(0, -9.81));
  world.addRod(
      sc::Rod("bench", sc::RodModel::SuperClothoid, shape, sc::Material{EI, rhoS, 0.0, 0.0, 0.0}));
  world.options().adaptive = false;
  world.options().integrator = integrator;
  return world;
}

void step(benchmark::State& state, sc::Integrator integrator, double h) {
  const sc::World initial = makeWorld(integrator);
  sc::World world = initial;
  long long count = 0;
  for (auto _ : state) {
    std::string why;
    if (!world.tryStep(h, &why)) state.SkipWithError(why.c_str());
    if (++count % 300 == 0) {
      state.PauseTiming();
      world = initial;
      state.ResumeTiming();
    }
  }
  state.counters["newton_per_step"] =
      static_cast<double>(world.stats().newtonIterations) /
      static_cast<double>(std::max<long long>(1, world.stats().steps));
}

void BM_SemiImplicit_h60(benchmark::State& s) { step(s, sc::Integrator::SemiImplicit, 1.0 / 60); }
void BM_Midpoint_h60(benchmark::State& s) { step(s, sc::Integrator::Midpoint, 1.0 / 60); }
void BM_SemiImplicit_h1ms(benchmark::State& s) { step(s, sc::Integrator::SemiImplicit, 1e-3); }
void BM_Midpoint_h1ms(benchmark::State& s) { step(s, sc::Integrator::Midpoint, 1e-3); }
BENCHMARK(BM_SemiImplicit_h60);
BENCHMARK(BM_Midpoint_h60);
BENCHMARK(BM_SemiImplicit_h1ms);
BENCHMARK(BM_Midpoint_h1ms);

}  // namespace

BENCHMARK_MAIN();
