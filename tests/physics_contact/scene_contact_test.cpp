// Scene "constraints" / "ground" / "obstacles" / "contact": parsing into the hook, and clear
// errors (file and JSON path) for bad definitions.
#include <gtest/gtest.h>

#include "fixtures.h"
#include "superclothoid/io/scene_io.h"
#include "superclothoid/physics/scene.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::physics;
using namespace sc::io;
namespace {

// A world with rods "a" (super-clothoid, L = 1) and "chain" (rigid chain, L = 1), and a scene
// read from a document around the given JSON members.
struct SceneFixture {
  World world;
  SceneDef scene;
  nlohmann::json document;
  explicit SceneFixture(const std::string& members) {
    world.addRod(Rod("a", RodModel::SuperClothoid,
                     test::straightShape(RodModel::SuperClothoid, 2, 1.0, 0.0, Vec2(0, 0.5)),
                     Material{}, test::freeEnd()));
    world.addRod(Rod("chain", RodModel::RigidChain,
                     AngleBasisCurve(CurveModel::Polyline, Vec2(1, 0.5), 0.0, {0.5, 0.5}, {0.2}),
                     Material{}));
    scene.source = "scene.json";
    scene.rods.resize(2);
    scene.rods[0].name = "a";
    scene.rods[1].name = "chain";
    document = nlohmann::json::parse("{" + members + "}");
    io::readInteractions(JsonView(document, scene.source), scene);
  }
};

std::string errorOf(const std::string& members) {
  try {
    SceneFixture f(members);
    installConstraintsAndContact(f.world, f.scene);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SceneContact, InstallsConstraintsAndObstacles) {
  SceneFixture f(R"("constraints": [
      {"type": "position", "rod": "a", "s": "end", "target": [1.0, 0.5]},
      {"type": "glue", "rod": "a", "s": 1.0, "other": "chain", "other_s": 0.0, "continuity": "G1"},
      {"type": "loop", "rod": "a", "continuity": "G2"}],
    "ground": {"y": -0.2, "friction": 0.3, "normal": [0, 2]},
    "obstacles": [{"type": "circle", "center": [0, 0], "radius": 0.1, "friction": 0.1},
                  {"type": "segment", "a": [0, 0], "b": [1, 0]},
                  {"type": "halfplane", "point": [2, 0], "normal": [-1, 0]}],
    "contact": {"radius": 0.002})");
  ContactStatsSink sink;
  const auto hook = installConstraintsAndContact(f.world, f.scene, &sink);
  ASSERT_TRUE(hook);
  // position (2 rows as one constraint) + glue position + glue angle + loop position, angle,
  // curvature.
  EXPECT_EQ(hook->constraints().size(), 6u);
  ASSERT_EQ(hook->obstacles().size(), 4u);
  EXPECT_DOUBLE_EQ(hook->obstacles()[0].friction, 0.3);
  EXPECT_DOUBLE_EQ(hook->obstacles()[0].normal.y(), 1.0);
  EXPECT_DOUBLE_EQ(hook->options().radius, 0.002);
  // The glue angle keeps the drawn corner: zero violation at t = 0.
  EXPECT_NEAR(constraintViolation(f.world, {hook->constraints()[2]}), 0.0, 1e-12);
  f.world.options().adaptive = false;
  f.world.options().maxStep = 1e-3;
  f.world.advanceTo(0.002);
  EXPECT_EQ(sink.solves, 2);
}

TEST(SceneContact, NothingToInstall) {
  SceneFixture f(R"("duration": 1)");
  EXPECT_EQ(installConstraintsAndContact(f.world, f.scene), nullptr);
}

TEST(SceneContact, BadDefinitionsNameFileAndPath) {
  struct Case {
    const char* json;
    const char* expected;  // substrings of the message
    const char* path;
  };
  const Case cases[] = {
      {R"("constraints": [{"type": "position", "rod": "nope", "s": 0.5}])", "unknown rod 'nope'",
       "$.constraints[0].rod"},
      {R"("constraints": [{"type": "angle", "rod": "a", "s": 1.5}])", "outside [0, 1]",
       "$.constraints[0].s"},
      {R"("constraints": [{"type": "position", "rod": "a", "s": -0.1}])", "outside",
       "$.constraints[0].s"},
      {R"("constraints": [{"type": "glue", "rod": "a", "s": 0.5, "other": "chain", "other_s": 3}])",
       "outside [0, 1]", "$.constraints[0].other_s"},
      {R"("constraints": [{"type": "glue", "rod": "a", "s": 0.5, "other_s": 0.5}])",
       "two different places", "$.constraints[0].other_s"},
      {R"("constraints": [{"type": "curvature", "rod": "chain", "s": 0.5}])", "rigid chain",
       "$.constraints[0].type"},
      {R"("constraints": [{"type": "loop", "rod": "a", "continuity": "G3"}])",
       "\"G0\", \"G1\" or \"G2\"", "$.constraints[0].continuity"},
      {R"("constraints": [{"type": "weld", "rod": "a"}])", "unknown constraint type",
       "$.constraints[0].type"},
      {R"("constraints": [{"rod": "a"}])", "missing required field \"type\"", "$.constraints[0]"},
      {R"("obstacles": [{"type": "circle", "center": [0, 0], "radius": -1}])", "(0, 1e6] m",
       "$.obstacles[0].radius"},
      {R"("obstacles": [{"type": "segment", "a": [0, 0], "b": [0, 0]}])", "zero length",
       "$.obstacles[0].b"},
      {R"("obstacles": [{"type": "polygon", "points": [[0, 0], [1, 1], [2, 2]]}])", "no area",
       "$.obstacles[0].points"},
      {R"("obstacles": [{"type": "polygon", "points": [[0, 0], [1, 1]]}])", "at least 3 points",
       "$.obstacles[0].points"},
      {R"("obstacles": [{"type": "polygon", "points": [[0, 0], [1, 0], [0, 1]], "visble": false}])",
       "visible", "$.obstacles[0]"},
      {R"("contact": {"shapes": false})", "shapes", "$.contact"},
      {R"("ground": {"y": 0, "friction": -0.1})", ">= 0", "$.ground.friction"},
      {R"("ground": {"y": 0, "normal": [0, 0]})", "non-zero", "$.ground.normal"},
      {R"("contact": {"rods": 1})", "true or false", "$.contact.rods"},
      {R"("contact": {"radius": -0.01})", ">= 0", "$.contact.radius"},
  };
  for (const Case& c : cases) {
    const std::string message = errorOf(c.json);
    EXPECT_NE(message.find("scene.json"), std::string::npos) << message;
    EXPECT_NE(message.find(c.path), std::string::npos) << c.json << " -> " << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.json << " -> " << message;
  }
}

}  // namespace
}  // namespace sc
