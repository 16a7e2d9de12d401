// libFuzzer target: the trajectory reader (io/trajectory_io.h, docs/FORMATS.md "Trajectory").
// A trajectory is read or refused with an InputError; what is read is written back
// (trajectoryToJson) and read again to the same frames, and interpolates to finite points.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "superclothoid/io/trajectory_io.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::physics;
using namespace sc::render;
using namespace sc::io;
}  // namespace sc

namespace {
// The trajectory's folder does not exist: a relative background is refused, never read.
constexpr const char* kFolder = "/nonexistent-fuzz-folder";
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
  if (trajectory.frames.empty()) __builtin_trap();
  for (const auto& frame : trajectory.frames)
    for (const auto& rod : frame.rods)
      for (const auto& p : rod.points)
        if (!p.allFinite()) __builtin_trap();
  // Written and read again: the same frames. (A background that exists was resolved to an
  // absolute path, which reads again the same.)
  const std::string written = sc::trajectoryToJson(trajectory, sc::SimulationRecord{}).dump();
  const auto again = sc::JsonView::parseString(written, "written.json");
  const sc::Trajectory reread = sc::parseTrajectory(again.root(), kFolder);
  if (reread.frames.size() != trajectory.frames.size()) __builtin_trap();
  for (std::size_t i = 0; i < trajectory.frames.size(); ++i) {
    const auto& a = trajectory.frames[i];
    const auto& b = reread.frames[i];
    if (a.t != b.t || a.rods.size() != b.rods.size()) __builtin_trap();
    for (std::size_t r = 0; r < a.rods.size(); ++r)
      if (a.rods[r].points != b.rods[r].points) __builtin_trap();
  }
  // Interpolation between frames (what `render --fps` draws). Times outside are clamped; an
  // infinite duration (1e308 + a finite first frame) is the reader's to refuse.
  const double first = trajectory.frames.front().t, last = trajectory.frames.back().t;
  for (const double t : {first, 0.5 * first + 0.5 * last, last}) {
    if (!std::isfinite(t)) continue;
    for (const auto& rod : trajectory.at(t).rods)
      for (const auto& p : rod.points)
        if (!p.allFinite()) __builtin_trap();
  }
  return 0;
}
