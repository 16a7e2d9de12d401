// Contact at the scale of hair and grass (issue 16; docs/PERFORMANCE.md, Contact at scale):
//   BM_Head/S      S strands of 0.22 m (super-clothoid, N = 4, clamped at their roots spread
//                  over the upper half of a head: a circle obstacle of radius 0.1 m, mu 0.3),
//                  strand-strand contact on (radius 0.5 mm, mu 0.2), the scene's stepping
//                  (implicit midpoint, adaptive, dt = 1 ms), 1 s of animation for S = 10, 30,
//                  100 and 0.5 s for 300 (the cost chart; the strands drape from 0.2 s on) and
//                  4 s for S = 60 (the target: <= 60 s CPU, no strand point deeper than
//                  1e-3 L inside the head);
//   BM_Meadow/blades:1000/threads:T 1,000 grass blades (0.08-0.16 m, N = 4, clamped) in a
//                  gust, no rod-rod contact, 4 s of animation at the grass sample's dt = 5 ms,
//                  stepped on T threads (StepOptions::threads; Time is wall time); with
//                  BENCH_STATE=file set, the blades' final q and v are written to file (17
//                  digits: identical files, identical trajectories).
// One iteration is the whole run; the counters are the CPU seconds of stepping and per
// simulated second, steps, retries, contact solves, Newton-to-Gauss-Seidel fallbacks,
// unconverged solves, the matrix-free Gauss-Seidel sweeps, the largest island and the
// deepest point inside the head. BENCH_HEAD_SECONDS=T simulates T seconds of every BM_Head
// (profiling, or 300 strands over a shorter time; the counters stay per simulated second).
//   build/apps/bench/bench_contact_hair [--benchmark_filter=Head/60]
// With BENCH_CHART=file.png set, the BM_Head runs are also drawn as the
// cost chart (CPU per simulated second against strands, log-log; render's chart module),
// written as file.png and file.svg (docs/performance/contact.md); with BENCH_CHART_DATA=file
// as well, the chart is drawn from that file's lines "strands cpu_per_simulated_s" (a saved
// run, docs/performance/contact_hair_cost.txt; # starts a comment) and no benchmark runs.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>

#include <benchmark/benchmark.h>

#include "superclothoid/physics/contact.h"
#include "superclothoid/physics/world.h"
#include "superclothoid/render/chart.h"

namespace {

using namespace sc::geometry;
using namespace sc::physics;

constexpr double kHeadRadius = 0.1, kStrand = 0.22, kHairRadius = 5e-4;

// Strands -> CPU seconds per simulated second, for the chart.
std::map<int, double>& headCosts() {
  static std::map<int, double> costs;
  return costs;
}

Material hair() {
  Material m;
  m.bendingStiffness = 2e-5;  // N m^2 (the hair_on_table sample's strand)
  m.massPerLength = 0.003;    // kg/m
  m.internalDamping = 0.02;
  m.airDrag = 0.002;
  return m;
}

void BM_Head(benchmark::State& state) {
  const auto strands = static_cast<int>(state.range(0));
  double duration = strands == 60 ? 4.0 : strands >= 300 ? 0.5 : 1.0;
  // BENCH_HEAD_SECONDS=T simulates T seconds instead (profiling; the counters stay per second).
  if (const char* t = std::getenv("BENCH_HEAD_SECONDS"); t && std::atof(t) > 0.0)
    duration = std::atof(t);
  for (auto _ : state) {
    World world(Vec2(0.0, -9.81));
    world.options().integrator = Integrator::Midpoint;
    world.options().maxStep = 1e-3;
    const Obstacle head = Obstacle::circle(Vec2(0.0, 0.0), kHeadRadius, 0.3);
    for (int k = 0; k < strands; ++k) {
      // Roots from 10 to 170 degrees, the strands drawn straight out of the head.
      const double phi = (10.0 + 160.0 * (k + 0.5) / strands) * std::numbers::pi / 180.0;
      const Vec2 root = (kHeadRadius + kHairRadius) * unitVector(phi);
      const AngleBasisCurve shape(CurveModel::Clothoid, root, phi,
                                  std::vector<double>(4, kStrand / 4), std::vector<double>(5, 0.0));
      world.addRod(
          Rod("strand" + std::to_string(k), RodModel::SuperClothoid, shape, hair(), LeftEnd{}));
    }
    auto hook = std::make_shared<ConstraintContactHook>();
    hook->addObstacle(head);
    hook->options().radius = kHairRadius;
    hook->options().rodContact = true;
    hook->options().rodFriction = 0.2;
    hook->validate(world);
    world.addHook(hook);
    double deepest = 0.0;  // m, centre line inside the head (negative gap)
    const int frames = static_cast<int>(std::lround(30 * duration));
    for (int f = 1; f <= frames; ++f) {
      world.advanceTo(f / 30.0);
      for (const Rod& r : world.rods())
        for (const Vec2& p : r.sample(64))
          deepest = std::min(deepest, obstacleGap(head, p, nullptr));
    }
    const ContactStatsSink& cs = hook->stats();
    state.counters["cpu_s"] = world.stats().cpuSeconds;
    state.counters["cpu_per_sim_s"] = world.stats().cpuSeconds / duration;
    state.counters["steps"] = static_cast<double>(world.stats().steps);
    state.counters["retries"] = static_cast<double>(world.stats().retries);
    state.counters["contact_solves"] = static_cast<double>(cs.contactSolves);
    state.counters["fallbacks"] = static_cast<double>(cs.fallbacks);
    state.counters["gs_sweeps"] = static_cast<double>(cs.gaussSeidelSweeps);
    state.counters["unconverged"] = static_cast<double>(cs.unconverged);
    state.counters["max_contacts"] = cs.maxContacts;
    state.counters["max_residual"] = cs.maxResidual;
    state.counters["deepest_L"] = -deepest / kStrand;
    headCosts()[strands] = world.stats().cpuSeconds / duration;
  }
}

void BM_Meadow(benchmark::State& state) {
  const auto blades = static_cast<int>(state.range(0));
  const double duration = 4.0;
  for (auto _ : state) {
    World world(Vec2(0.0, -9.81));
    world.options().threads = static_cast<int>(state.range(1));
    world.options().integrator = Integrator::Midpoint;
    world.options().maxStep = 5e-3;
    Material grass;
    grass.bendingStiffness = 4e-4;
    grass.massPerLength = 0.01;
    grass.internalDamping = 0.01;
    grass.airDrag = 0.05;
    for (int k = 0; k < blades; ++k) {
      const double len = 0.08 + 0.08 * (0.5 + 0.5 * std::sin(1.7 * k));
      const double lean = 0.25 * std::sin(0.37 * k);
      const AngleBasisCurve shape(CurveModel::Clothoid, Vec2(0.01 * k, 0.0),
                                  0.5 * std::numbers::pi + lean, std::vector<double>(4, len / 4),
                                  std::vector<double>(5, -lean / len));
      world.addRod(
          Rod("blade" + std::to_string(k), RodModel::SuperClothoid, shape, grass, LeftEnd{}));
      world.addDistributedForce({static_cast<std::size_t>(k), Vec2(0.05, 0.005), 0.4, 2.4});
    }
    world.advanceTo(duration);
    if (const char* dump = std::getenv("BENCH_STATE")) {
      // The final coordinates and velocities of every blade, at full precision: two builds
      // (or thread counts) follow the same trajectory when these files are identical.
      std::ofstream out(dump);
      out.precision(17);
      for (const Rod& r : world.rods()) {
        const Eigen::VectorXd &q = r.coordinates(), &v = r.velocities();
        for (Eigen::Index k = 0; k < q.size(); ++k) out << q[k] << ' ';
        for (Eigen::Index k = 0; k < v.size(); ++k) out << v[k] << ' ';
        out << '\n';
      }
    }
    state.counters["cpu_s"] = world.stats().cpuSeconds;
    state.counters["cpu_per_sim_s"] = world.stats().cpuSeconds / duration;
    state.counters["steps"] = static_cast<double>(world.stats().steps);
    state.counters["retries"] = static_cast<double>(world.stats().retries);
  }
}

BENCHMARK(BM_Head)->Arg(10)->Arg(30)->Arg(60)->Arg(100)->Arg(300)->Iterations(1)->Unit(
    benchmark::kSecond);
BENCHMARK(BM_Meadow)
    ->ArgNames({"blades", "threads"})
    ->Args({1000, 1})
    ->Args({1000, 2})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

void writeChart(const std::filesystem::path& file) {
  sc::render::Chart chart;
  chart.title = "Hair on a head: CPU per simulated second";
  chart.x.label = "strands";
  chart.y.label = "CPU s per simulated s";
  chart.x.scale = chart.y.scale = sc::render::AxisScale::Log;
  std::vector<double> xs, ys, linear;
  for (const auto& [strands, cost] : headCosts()) {
    xs.push_back(strands);
    ys.push_back(cost);
    linear.push_back(headCosts().begin()->second * strands / headCosts().begin()->first);
  }
  sc::render::Series& measured = chart.addLine("measured", xs, ys);
  measured.marker = sc::render::MarkerShape::Circle;
  chart.addLine("linear in the strands", xs, linear).dashed = true;
  chart.addLine("real time", {xs.front(), xs.back()}, {1.0, 1.0}).dashed = true;
  chart.writePng(file, 800, 500);
  std::filesystem::path svg = file;
  chart.writeSvg(svg.replace_extension(".svg"), 800, 500);
}

}  // namespace

int main(int argc, char** argv) {
  const char* chart = std::getenv("BENCH_CHART");
  if (const char* data = std::getenv("BENCH_CHART_DATA"); chart && data) {
    std::ifstream in(data);
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream fields(line);
      int strands = 0;
      double cost = 0.0;
      if (fields >> strands >> cost) headCosts()[strands] = cost;
    }
    if (headCosts().size() < 2) return 1;
    writeChart(chart);
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (chart && headCosts().size() >= 2) writeChart(chart);
  return 0;
}
