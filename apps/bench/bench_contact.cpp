// Constraint and contact benchmarks: the falling ball of the super-clothoid paper (Table 1: a
// closed super-clothoid, N = 4, free left end, G2 loop constraints) dropped on the ground with
// Coulomb friction, fixed step h = 1 ms. One iteration = 1 s of simulated time (1000 steps:
// free fall, impact, bounces, rolling); items per second = steps per second.
//   build/apps/bench/bench_contact --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <memory>
#include <numbers>

#include <benchmark/benchmark.h>

#include "superclothoid/physics/contact.h"
#include "superclothoid/physics/world.h"

namespace {

using namespace sc::geometry;
using namespace sc::physics;

constexpr double kStep = 1e-3;
constexpr int kStepsPerIteration = 1000;

enum class Setup { Unconstrained, LoopOnly, LoopAndGround };

World makeBall(Setup setup, double friction, std::shared_ptr<ConstraintContactHook>* hookOut) {
  const double R = 0.1, L = 2.0 * std::numbers::pi * R;
  World world(Vec2(0.0, -9.81));
  Material mat;
  mat.bendingStiffness = 0.05;
  mat.massPerLength = 0.1;
  mat.internalDamping = 0.01;
  LeftEnd end;
  end.x.mode = end.y.mode = end.angle.mode = EndMode::Free;
  const AngleBasisCurve shape(CurveModel::Clothoid, Vec2(0.0, 0.3), 0.0,
                              std::vector<double>(4, L / 4), std::vector<double>(5, 1.0 / R));
  Rod ball("ball", RodModel::SuperClothoid, shape, mat, end);
  // Thrown sideways with some spin so that it bounces, slides and rolls.
  Eigen::VectorXd v = Eigen::VectorXd::Zero(8);
  v[5] = 0.8;
  v[4] = -2.0;
  ball.setState(ball.coordinates(), v);
  world.addRod(std::move(ball));
  world.options().adaptive = false;
  world.options().maxStep = kStep;
  if (setup != Setup::Unconstrained) {
    auto hook = std::make_shared<ConstraintContactHook>();
    for (const BilateralConstraint& c : loopConstraints(0, world.rod(0).curve(), 2))
      hook->addConstraint(c);
    if (setup == Setup::LoopAndGround) hook->addObstacle(Obstacle::ground(0.0, friction));
    world.addHook(hook);
    if (hookOut) *hookOut = hook;
  }
  return world;
}

void run(benchmark::State& state, Setup setup, double friction) {
  long long steps = 0, contactSteps = 0, fallbacks = 0;
  int maxContacts = 0;
  for (auto _ : state) {
    state.PauseTiming();
    std::shared_ptr<ConstraintContactHook> hook;
    World world = makeBall(setup, friction, &hook);
    state.ResumeTiming();
    for (int k = 0; k < kStepsPerIteration; ++k) {
      std::string why;
      if (!world.tryStep(kStep, &why)) {
        state.SkipWithError(why.c_str());
        return;
      }
    }
    steps += kStepsPerIteration;
    if (hook) {
      contactSteps += hook->stats().contactSolves;
      fallbacks += hook->stats().fallbacks;
      maxContacts = std::max(maxContacts, hook->stats().maxContacts);
    }
    benchmark::DoNotOptimize(world.rod(0).coordinates().data());
  }
  state.SetItemsProcessed(steps);
  state.counters["contact_steps_%"] = steps ? 100.0 * double(contactSteps) / double(steps) : 0.0;
  state.counters["max_contacts"] = maxContacts;
  state.counters["fallbacks_per_1000_steps"] =
      steps ? 1000.0 * double(fallbacks) / double(steps) : 0.0;
}

void BM_BallUnconstrained(benchmark::State& s) { run(s, Setup::Unconstrained, 0.0); }
void BM_BallLoopOnly(benchmark::State& s) { run(s, Setup::LoopOnly, 0.0); }
void BM_BallGroundMu0(benchmark::State& s) { run(s, Setup::LoopAndGround, 0.0); }
void BM_BallGroundMu05(benchmark::State& s) { run(s, Setup::LoopAndGround, 0.5); }

BENCHMARK(BM_BallUnconstrained)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BallLoopOnly)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BallGroundMu0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BallGroundMu05)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
