// Steps per second of one rod (semi-implicit Euler, one thread) for N = 1..32 elements and
// each model, and the super-clothoid / super-circle cost ratio (docs/performance/physics.md).
//
//   build/apps/bench/bench_physics --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// The rod is a heavy cantilever (rhoS g L^3 / EI = 10) released from horizontal; each
// benchmark iteration is one full step (assemble M, f, the step matrix, factor, solve,
// update) at h = 1 ms, restarting from the initial state every 2000 steps so the shapes stay
// representative.
#include <cstdio>
#include <map>
#include <string>

#include <benchmark/benchmark.h>

#include "superclothoid/physics/world.h"

// The libraries this program uses, under the sc:: names it writes.
namespace sc {
using namespace sc::geometry;
using namespace sc::physics;
}  // namespace sc

namespace {

sc::World makeWorld(sc::RodModel model, std::size_t N) {
  const sc::CurveModel cm = sc::toCurveModel(model);
  const sc::AngleBasisCurve shape(cm, sc::Vec2(0, 0), 0.0,
                                  std::vector<double>(N, 1.0 / static_cast<double>(N)),
                                  std::vector<double>(sc::geometry::coordinateCount(cm, N), 0.0));
  sc::World world(sc::Vec2(0, -9.81));
  sc::Material material{1.0, 10.0 / 9.81, 0.001, 0.0, 0.0};
  sc::Rod rod("bench", model, shape, material);
  rod.setRestCoordinates(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(rod.coordinateCount())));
  world.addRod(rod);
  world.options().adaptive = false;
  return world;
}

void stepRod(benchmark::State& state, sc::RodModel model) {
  const auto N = static_cast<std::size_t>(state.range(0));
  if (model == sc::RodModel::RigidChain && N < 1) return;
  const sc::World initial = makeWorld(model, N);
  sc::World world = initial;
  long long count = 0;
  for (auto _ : state) {
    if (!world.tryStep(1e-3, nullptr)) state.SkipWithError("step failed");
    if (++count % 2000 == 0) {
      state.PauseTiming();
      world = initial;
      state.ResumeTiming();
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_SuperClothoid(benchmark::State& s) { stepRod(s, sc::RodModel::SuperClothoid); }
void BM_SuperCircle(benchmark::State& s) { stepRod(s, sc::RodModel::SuperCircle); }
void BM_RigidChain(benchmark::State& s) { stepRod(s, sc::RodModel::RigidChain); }

#define SC_SIZES ->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Arg(10)->Arg(16)->Arg(32)
BENCHMARK(BM_SuperClothoid) SC_SIZES;
BENCHMARK(BM_SuperCircle) SC_SIZES;
BENCHMARK(BM_RigidChain) SC_SIZES;

// Prints the table of steps/s and the clothoid / circle ratio after the runs.
class TableReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      if (run.error_occurred) continue;
      if (run.run_type == Run::RT_Aggregate && run.aggregate_name != "median") continue;
      const std::string name = run.run_name.function_name;
      const std::string arg = run.run_name.args;
      const auto it = run.counters.find("steps_per_s");
      if (it != run.counters.end()) rates_[arg][name] = it->second.value;
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf(
        "\n| N | super-clothoid steps/s | super-circle steps/s | rigid chain steps/s | "
        "clothoid/circle cost |\n");
    std::printf("|---|---|---|---|---|\n");
    for (const char* n : {"1", "2", "4", "8", "10", "16", "32"}) {
      auto& r = rates_[n];
      const double c = r["BM_SuperClothoid"], a = r["BM_SuperCircle"], p = r["BM_RigidChain"];
      std::printf("| %s | %.0f | %.0f | %.0f | %.2f |\n", n, c, a, p, c > 0 ? a / c : 0.0);
    }
  }

 private:
  std::map<std::string, std::map<std::string, double>> rates_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  TableReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
