// The contact samples (samples/ball, rope, hair_on_table, slope) load, build and run for a
// short while with converged contact, closed constraints and no penetration.
#include <filesystem>

#include <gtest/gtest.h>

#include "fixtures.h"
#include "superclothoid/io/scene_io.h"
#include "superclothoid/physics/scene.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::physics;
using namespace sc::io;
namespace {

struct SampleCase {
  const char* file;
  double seconds;  // simulated; short: the suite stays fast
};

class ContactSample : public ::testing::TestWithParam<SampleCase> {};

TEST_P(ContactSample, RunsWithoutPenetrationOrDrift) {
  const std::filesystem::path file =
      std::filesystem::path(SUPERCLOTHOID_SOURCE_DIR) / "samples" / GetParam().file;
  const SceneDef scene = io::loadScene(file);
  World world = buildWorld(scene);
  ContactStatsSink sink;
  const auto hook = installConstraintsAndContact(world, scene, &sink);
  ASSERT_TRUE(hook);
  world.options().maxStep = scene.dt;
  world.options().adaptive = scene.adaptive;
  double deepest = 0.0, maxLength = 0.0;
  for (const Rod& r : world.rods()) maxLength = std::max(maxLength, r.length());
  const int frames = static_cast<int>(GetParam().seconds * 100);
  for (int k = 1; k <= frames; ++k) {
    world.advanceTo(0.01 * k);
    for (const Rod& r : world.rods())
      for (const Obstacle& o : hook->obstacles())
        deepest = std::min(deepest, test::minimumGap(r, o) - hook->options().radius);
  }
  // Bounds for the contact samples: penetration <= 1e-3 L, constraints closed to 1e-6 L.
  EXPECT_GE(deepest, -1e-3 * maxLength);
  EXPECT_LE(constraintViolation(world, hook->constraints()), 1e-6 * maxLength);
  EXPECT_EQ(sink.unconverged, 0);
  std::printf(
      "%s (%s): %lld solves, max contacts %d, fallbacks %lld, deepest %.1e L, %lld of %lld steps "
      "semi-implicit (contact), CPU %.2f s\n",
      GetParam().file, std::string(integratorName(world.options().integrator)).c_str(), sink.solves,
      sink.maxContacts, sink.fallbacks, -deepest / maxLength, world.stats().semiImplicitFallbacks,
      world.stats().steps, world.stats().cpuSeconds);
}

// hair_on_table does what its comment says: the strand lands on the table top and friction
// holds it there: at 3 s the half of it from its free end is still on the top (x in
// [0, 0.45] m, y in [0.35, 0.40] m) and it has stopped (< 1 mm/s).
TEST(ContactSampleStory, HairStaysOnTheTable) {
  const std::filesystem::path file =
      std::filesystem::path(SUPERCLOTHOID_SOURCE_DIR) / "samples" / "hair_on_table" / "scene.json";
  const SceneDef scene = io::loadScene(file);
  World world = buildWorld(scene);
  const auto hook = installConstraintsAndContact(world, scene);
  ASSERT_TRUE(hook);
  world.options().maxStep = scene.dt;
  world.options().adaptive = scene.adaptive;
  world.advanceTo(scene.duration);
  const Rod& hair = world.rod(0);
  for (int j = 0; j <= 50; ++j) {  // its first half lies on the top (it is wavy: up to 5 cm)
    const Vec2 p = hair.position(0.5 * hair.length() * j / 50.0);
    EXPECT_GE(p.x(), 0.0);
    EXPECT_LE(p.x(), 0.45);
    EXPECT_GE(p.y(), 0.35);
    EXPECT_LE(p.y(), 0.40);
  }
  EXPECT_LT(test::pointVelocity(hair, 0.0).norm(), 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Samples, ContactSample,
                         ::testing::Values(SampleCase{"ball/scene.json", 1.5},
                                           SampleCase{"ball/slippery.json", 1.0},
                                           SampleCase{"rope/scene.json", 1.0},
                                           SampleCase{"hair_on_table/scene.json", 1.0},
                                           SampleCase{"slope/scene.json", 1.0}),
                         [](const auto& info) {
                           std::string n = info.param.file;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

}  // namespace
}  // namespace sc
