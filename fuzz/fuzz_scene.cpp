// libFuzzer target: the scene reader (io/scene_io.h, docs/FORMATS.md "Scene"). A scene is read
// or refused with an InputError; a scene that was read is written back (sceneToJson) and read
// again without error, and, when small, its world is built and its constraints installed
// (input errors found there are InputErrors too).
#include <cstddef>
#include <cstdint>
#include <string>

#include "superclothoid/io/scene_io.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::physics;
using namespace sc::io;
}  // namespace sc

namespace {
// The scene's folder does not exist, so a relative "curves_file" is refused, never read.
constexpr const char* kSource = "/nonexistent-fuzz-folder/scene.json";
// Worlds up to this many elements in all are built (inverse statics, constraints): a unit
// stays under a second under ASan. Larger element counts are the lead's limit (issue 19).
constexpr std::size_t kMaxElements = 64;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  sc::SceneDef scene;
  try {
    const auto doc = sc::JsonView::parseString(text, kSource);
    scene = sc::parseScene(doc.root());
  } catch (const sc::InputError&) {
    return 0;
  }
  // What the reader accepted, the writer writes and the reader accepts again.
  const auto written = sc::JsonView::parseString(sc::sceneToJson(scene).dump(), kSource);
  const sc::SceneDef again = sc::parseScene(written.root());
  if (again.rods.size() != scene.rods.size() ||
      again.constraints.size() != scene.constraints.size() ||
      again.pointForces.size() != scene.pointForces.size())
    __builtin_trap();
  std::size_t elements = 0;
  for (const auto& rod : scene.rods) elements += rod.elements;
  if (elements > kMaxElements) return 0;
  try {
    sc::World world = sc::buildWorld(scene);
    sc::installConstraintsAndContact(world, scene);
  } catch (const sc::InputError&) {
  }
  return 0;
}
