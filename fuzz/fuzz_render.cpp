// libFuzzer target: the trajectory reader and the Cairo renderer on what it reads (a small
// canvas: the image size is the lead's limit, issue 19). Rendering a trajectory that was read
// must not crash; the image has the asked size.
#include <cstddef>
#include <cstdint>
#include <string>

#include "superclothoid/io/trajectory_io.h"
#include "superclothoid/render/frame_renderer.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::render;
using namespace sc::io;
}  // namespace sc

namespace {
constexpr const char* kFolder = "/nonexistent-fuzz-folder";
constexpr int kWidth = 96, kHeight = 64;  // px: small, so a unit is fast
// Frames and points per frame above which the input is skipped (drawing time, not a bug).
constexpr std::size_t kMaxPoints = 20000;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  sc::Trajectory trajectory;
  try {
    const auto doc = sc::JsonView::parseString(text, "fuzz-trajectory.json");
    trajectory = sc::parseTrajectory(doc.root(), kFolder);
  } catch (const sc::InputError&) {
    return 0;
  }
  std::size_t points = 0;
  for (const auto& frame : trajectory.frames)
    for (const auto& rod : frame.rods) points += rod.points.size();
  if (points > kMaxPoints) return 0;
  sc::RenderOptions options;
  options.width = kWidth;
  options.height = kHeight;
  options.overlays = {.nodes = true, .comb = true, .ghost = true, .contacts = true};
  static sc::CairoRenderer renderer;  // reused like the render command's workers
  const sc::CanvasMapping mapping = sc::canvasMapping(trajectory, options);
  const double t = 0.5 * (trajectory.frames.front().t + trajectory.frames.back().t);
  for (const auto& frame : {trajectory.frames.front(), trajectory.at(t)}) {
    const sc::FrameDrawing drawing =
        sc::buildFrameDrawing(trajectory, frame, mapping, options, nullptr);
    const sc::Image image = renderer.render(drawing);
    if (image.width != kWidth || image.height != kHeight) __builtin_trap();
  }
  return 0;
}
