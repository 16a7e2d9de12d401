// The limits of a run (physics/limits.h; docs/DESIGN.md, Errors and failures): the sizes are
// checked before any work, the memory of the record is what the inputs predict, and a run that
// stops at a bound keeps its frames, marked incomplete.
#include "superclothoid/physics/limits.h"

#include <cmath>

#include <gtest/gtest.h>

#include "superclothoid/geometry/input_error.h"
#include "superclothoid/physics/scene.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::physics;
namespace {

SceneDef cantilever(double duration, double dt, double fps) {
  SceneDef scene;
  scene.source = "test.json";
  scene.duration = duration;
  scene.dt = dt;
  scene.fps = fps;
  RodDef rod;
  rod.name = "cantilever";
  rod.where = "$.rods[0]";
  rod.points = {{0.0, 0.0}, {0.4, 0.0}};
  rod.elements = 4;
  rod.material.bendingStiffness = 0.02 * 9.81 * 0.064 / 10.0;  // rhoS g L^3 / EI = 10
  rod.material.massPerLength = 0.02;
  rod.rest = RestShape::Straight;
  scene.rods.push_back(rod);
  return scene;
}

TEST(ReadableNumber, WritesNumbersAsAPersonDoes) {
  EXPECT_EQ(readableNumber(1e308), "1e308");
  EXPECT_EQ(readableNumber(-2.5e-9), "-2.5e-9");
  EXPECT_EQ(readableNumber(0.1 + 0.2), "0.3");
  EXPECT_EQ(readableNumber(100000), "100000");
  EXPECT_EQ(readableNumber(1e6), "1e6");
  EXPECT_EQ(readableNumber(std::numeric_limits<double>::max()), "1.798e308");
  EXPECT_EQ(readableNumber(std::nan("")), "nan");
  EXPECT_EQ(readableNumber(-INFINITY), "-inf");
}

TEST(RunLimits, FramesStepsAndElementsAreCheckedWithTheKeyAndTheFlag) {
  const RunLimits limits;
  EXPECT_EQ(checkRunLimits(cantilever(4.0, 1.0 / 60, 30), 32, limits), "");
  const std::string frames = checkRunLimits(cantilever(1e4, 0.01, 30), 32, limits);
  EXPECT_NE(frames.find("test.json"), std::string::npos) << frames;
  EXPECT_NE(frames.find("300002 frames"), std::string::npos) << frames;
  EXPECT_NE(frames.find("--max-frames"), std::string::npos) << frames;
  const std::string steps = checkRunLimits(cantilever(4.0, 1e-8, 30), 32, limits);
  EXPECT_NE(steps.find("4e8 steps"), std::string::npos) << steps;
  EXPECT_NE(steps.find("--max-steps"), std::string::npos) << steps;
  SceneDef many = cantilever(1.0, 0.01, 30);
  many.rods[0].elements = 501;
  const std::string elements = checkRunLimits(many, 32, limits);
  EXPECT_NE(elements.find("$.rods[0].elements"), std::string::npos) << elements;
  EXPECT_NE(elements.find("--max-elements"), std::string::npos) << elements;
  RunLimits raised;
  raised.elements = 501;
  EXPECT_EQ(checkRunLimits(many, 32, raised), "");
  // simulateScene refuses it too, before any work, as bad input.
  EXPECT_THROW(simulateScene(many), InputError);
}

// The prediction of the record's memory against what a run records: the payload (every
// double of every frame) is below it, and the prediction is not far above (the 80 bytes per
// rod and frame of vector headers and the energies are the difference).
TEST(RunLimits, TheRecordsMemoryIsPredictedFromTheInputs) {
  const SceneDef scene = cantilever(0.5, 0.005, 30);
  TrajectoryOptions options;
  options.samples = 24;
  const SimulationRecord run = simulateScene(scene, options);
  double payload = 0.0;
  for (const FrameRecord& f : run.frames)
    for (const RodFrame& r : f.rods)
      payload += 8.0 * (2.0 * double(r.points.size()) + double(r.q.size()) + 3.0);
  const double predicted = recordBytes(scene, options.samples);
  EXPECT_LE(payload, predicted);
  EXPECT_LE(predicted, 1.5 * payload);
  EXPECT_LE(double(run.frames.size()), double(frameCount(scene)));
}

TEST(RunLimits, AStepBudgetStopsTheRunAndKeepsItsFrames) {
  SceneDef scene = cantilever(1.0, 0.01, 100);
  scene.adaptive = false;
  TrajectoryOptions options;
  options.limits.attempts = 25;  // 25 steps of 0.01 s: the run stops at t = 0.25 s
  EXPECT_THROW(simulateScene(scene, options), RunStopped);
  options.keepPartial = true;
  const SimulationRecord run = simulateScene(scene, options);
  EXPECT_FALSE(run.complete);
  EXPECT_NE(run.stopped.find("25 attempted steps"), std::string::npos) << run.stopped;
  // Frames every 0.01 s up to 0.25 s: t = 0 and 25 more.
  ASSERT_EQ(run.frames.size(), 26u);
  EXPECT_NEAR(run.frames.back().t, 0.25, 1e-12);
  EXPECT_EQ(run.stats.attempts, 25);
  ASSERT_FALSE(run.notes.empty());
  EXPECT_NE(run.notes.back().find("incomplete"), std::string::npos) << run.notes.back();
}

TEST(RunLimits, ATimeLimitStopsTheRunAtItsDeadline) {
  SceneDef scene = cantilever(1e5, 0.01, 0.5);  // far longer than the limit lets it run
  TrajectoryOptions options;
  options.timeLimit = 0.2;  // s
  options.keepPartial = true;
  const SimulationRecord run = simulateScene(scene, options);
  EXPECT_FALSE(run.complete);
  EXPECT_NE(run.stopped.find("time limit"), std::string::npos) << run.stopped;
  EXPECT_LT(run.frames.back().t, 1e5);
  for (const RodFrame& r : run.frames.back().rods)
    for (const Vec2& p : r.points) EXPECT_TRUE(p.allFinite());
}

}  // namespace
}  // namespace sc
