// Scene files: what is written reads back as the same scene (the same motion, bit for bit),
// for every bundled physics scene.
#include "superclothoid/io/scene_io.h"

#include <filesystem>

#include <gtest/gtest.h>

namespace sc {
using namespace sc::geometry;
using namespace sc::physics;
using namespace sc::io;
namespace {

namespace fs = std::filesystem;

const fs::path kSamples = fs::path(SUPERCLOTHOID_SOURCE_DIR) / "samples";

// Every frame's points and coordinates equal (not close: the same doubles).
void expectSameMotion(const SimulationRecord& a, const SimulationRecord& b,
                      const std::string& what) {
  ASSERT_EQ(a.frames.size(), b.frames.size()) << what;
  for (std::size_t f = 0; f < a.frames.size(); ++f)
    for (std::size_t r = 0; r < a.frames[f].rods.size(); ++r) {
      EXPECT_EQ(a.frames[f].rods[r].points, b.frames[f].rods[r].points) << what << " frame " << f;
      EXPECT_EQ(a.frames[f].rods[r].q, b.frames[f].rods[r].q) << what << " frame " << f;
    }
}

TEST(SceneFile, WrittenScenesRunTheSameMotion) {
  int scenes = 0;
  for (const char* name :
       {"ball/scene.json", "ball/slippery.json", "cantilever/scene.json", "pendulum/scene.json",
        "rope/scene.json", "slope/scene.json", "hair_on_table/scene.json"}) {
    SceneDef scene = io::loadScene(kSamples / name);
    scene.duration = 0.2;  // short: the suite stays fast; every feature is active from t = 0
    const nlohmann::json written = io::sceneToJson(scene);
    const SceneDef again = io::parseScene(JsonView(written, (kSamples / name).string()));
    expectSameMotion(simulateScene(scene), simulateScene(again), name);
    ++scenes;
  }
  EXPECT_EQ(scenes, 7);
}

TEST(SceneFile, CommentsAreAllowedEverywhere) {
  const auto doc = JsonView::parseString(R"({"comment": "a note", "rods": [
      {"comment": "the rod", "points": [[0, 0], [1, 0]], "material": {"comment": "soft", "EI": 1}}]})",
                                         "c.json");
  const SceneDef scene = io::parseScene(doc.root());
  EXPECT_DOUBLE_EQ(scene.rods[0].material.bendingStiffness, 1.0);
}

TEST(SceneFile, ThreadsAreReadWrittenAndDoNotChangeTheMotion) {
  // "threads" (StepOptions::threads): read, written back when not the default 0, refused
  // outside [0, 256] with the key named; 40 blades in a gust (three tasks of 16 rods) run the
  // same motion, bit for bit, on 1 and 2 threads.
  std::string rods;
  for (int k = 0; k < 40; ++k)
    rods += std::string(k ? "," : "") + R"({"name": "b)" + std::to_string(k) +
            R"(", "points": [[)" + std::to_string(0.01 * k) + R"(, 0], [)" +
            std::to_string(0.01 * k + 0.01) +
            R"(, 0.1]], "elements": 4, "material": {"EI": 4e-4, "rhoS": 0.01}})";
  std::string forces;
  for (int k = 0; k < 40; ++k)
    forces += std::string(k ? "," : "") + R"({"type": "gust", "rod": "b)" + std::to_string(k) +
              R"(", "force": [0.05, 0.0], "from": 0, "to": 1})";
  const std::string text = R"({"duration": 0.1, "dt": 0.005, "threads": 2, "rods": [)" + rods +
                           R"(], "forces": [)" + forces + "]}";
  const auto doc = JsonView::parseString(text, "t.json");
  SceneDef two = io::parseScene(doc.root());
  EXPECT_EQ(two.threads, 2);
  const SceneDef again = io::parseScene(JsonView(io::sceneToJson(two), "t.json"));
  EXPECT_EQ(again.threads, 2);
  SceneDef one = two;
  one.threads = 1;
  expectSameMotion(simulateScene(one), simulateScene(two), "threads 1 vs 2");
  EXPECT_FALSE(io::sceneToJson(SceneDef{}).contains("threads"));
  for (const char* bad : {R"({"threads": -1, "rods": []})", R"({"threads": 1000, "rods": []})"}) {
    try {
      io::parseScene(JsonView::parseString(bad, "t.json").root());
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("threads"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace sc
