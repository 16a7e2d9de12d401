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

}  // namespace
}  // namespace sc
