// The fuzzers' findings (docs/performance/fuzz.md), each as the smallest scene that shows it.
// The crash inputs themselves are replayed from fuzz/corpus/<target>/crash-* (fuzz_replay.*).
#include <string>

#include <gtest/gtest.h>

#include "superclothoid/io/scene_io.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::physics;
using namespace sc::io;
}  // namespace sc

namespace {

// A straight rod of two elements with the given left end and inverse statics.
sc::SceneDef inverseStaticsScene(const std::string& leftEnd) {
  const std::string text = R"({"rods": [{"name": "r",
      "curve": {"model": "clothoid", "r0": [0, 0.5], "theta0": 0.3, "lengths": [0.1, 0.1],
                "kappa": [0, 1, 2]},
      "material": {"EI": 0.01, "rhoS": 0.1}, "rest": "inverse-statics",
      "left_end": )" + leftEnd +
                           "}]}";
  const auto doc = sc::JsonView::parseString(text, "scene.json");
  return sc::parseScene(doc.root());
}

std::string buildError(const sc::SceneDef& scene) {
  try {
    sc::buildWorld(scene);
  } catch (const sc::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// fuzz_simulate: "rest": "inverse-statics" on a rod with a free base escaped buildWorld as
// std::invalid_argument (the tool's "internal error" path) instead of an input error naming
// the rod's "rest" in the file.
TEST(FuzzFindings, InverseStaticsOnAFreeBasePositionIsAnInputError) {
  const std::string why = buildError(inverseStaticsScene(R"({"position": "free"})"));
  EXPECT_NE(why.find("scene.json"), std::string::npos) << why;
  EXPECT_NE(why.find("$.rods[0].rest"), std::string::npos) << why;
  EXPECT_NE(why.find("base position"), std::string::npos) << why;
}

TEST(FuzzFindings, InverseStaticsOnAFreeBaseAngleIsAnInputError) {
  const std::string why = buildError(inverseStaticsScene(R"({"angle": "free"})"));
  EXPECT_NE(why.find("$.rods[0].rest"), std::string::npos) << why;
  EXPECT_NE(why.find("base angle"), std::string::npos) << why;
}

// The same rod clamped (and with a driven base) is held up as drawn: no error.
TEST(FuzzFindings, InverseStaticsOnAClampedOrDrivenBaseBuilds) {
  EXPECT_EQ(buildError(inverseStaticsScene(R"({"position": "clamped"})")), "");
  EXPECT_EQ(buildError(inverseStaticsScene(
                R"({"y": {"sine": {"amplitude": 0.01, "frequency": 1}}, "angle": "clamped"})")),
            "");
}

// fuzz_simulate: a "rest" list with one value per coordinate of the drawn curve, for a rod
// re-approximated with fewer elements, escaped as std::invalid_argument; now an input error
// naming $.rods[0].rest and both counts.
TEST(FuzzFindings, RestCurvaturesOfTheWrongCountAreAnInputError) {
  const std::string text = R"({"rods": [{"elements": 2,
      "curve": {"model": "clothoid", "r0": [0, 0.5], "theta0": 0, "lengths": [0.1, 0.1, 0.1],
                "kappa": [0, 1, 2, 3]},
      "material": {"EI": 0.001, "rhoS": 0.01}, "rest": [0, 0, 0, 0]}]})";
  const auto doc = sc::JsonView::parseString(text, "scene.json");
  const std::string why = buildError(sc::parseScene(doc.root()));
  EXPECT_NE(why.find("$.rods[0].rest"), std::string::npos) << why;
  EXPECT_NE(why.find("expected 3 rest curvatures"), std::string::npos) << why;
  EXPECT_NE(why.find("got 4"), std::string::npos) << why;
}
