// The documented limits of a run, checked before any work (limits.h; docs/DESIGN.md, Errors
// and failures).
#include "superclothoid/physics/limits.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "superclothoid/geometry/input_error.h"
#include "superclothoid/physics/scene.h"

namespace sc::physics {
namespace {

std::string sourceOf(const SceneDef& scene) {
  return scene.source.empty() ? std::string("<scene>") : scene.source;
}

// Free coordinates of a rod of `elements` elements: the base (x0, y0, theta0) and the
// curvatures (at most N + 1 for the super-clothoid).
double coordinatesOf(const RodDef& rod) { return static_cast<double>(rod.elements) + 4.0; }

// The fastest sine drive of a rod's base, Hz (0: none).
double fastestDrive(const RodDef& rod) {
  double f = 0.0;
  for (const EndSpec* e : {&rod.leftEnd.x, &rod.leftEnd.y, &rod.leftEnd.angle})
    if (e->end.mode == EndMode::Driven && e->end.motion.kind == Motion::Kind::Sine)
      f = std::max(f, e->end.motion.frequency);
  return f;
}

}  // namespace

long long frameCount(const SceneDef& scene) {
  const double frames = std::floor(scene.duration * scene.fps + 1e-9) + 2.0;  // t = 0, the last
  return frames < 9e18 ? static_cast<long long>(frames) : std::numeric_limits<long long>::max();
}

double recordBytes(const SceneDef& scene, std::size_t samples) {
  double perFrame = 0.0;
  for (const RodDef& rod : scene.rods)
    perFrame += 8.0 * (2.0 * static_cast<double>(samples) + coordinatesOf(rod) + 3.0) + 80.0;
  return static_cast<double>(frameCount(scene)) * perFrame;
}

std::string checkRunLimits(const SceneDef& scene, std::size_t samples, const RunLimits& limits) {
  const std::string file = sourceOf(scene);
  std::ostringstream os;
  const long long frames = frameCount(scene);
  if (frames > limits.frames) {
    os << file << ": duration x fps = " << readableNumber(scene.duration) << " s x "
       << readableNumber(scene.fps) << " frames/s asks for " << readableNumber(double(frames))
       << " frames, past the limit of " << limits.frames
       << " (lower $.fps or $.duration, or raise the limit with --max-frames)";
    return os.str();
  }
  const double steps = scene.duration / scene.dt;
  if (!(steps <= static_cast<double>(limits.steps))) {
    os << file << ": duration / dt = " << readableNumber(scene.duration) << " s / "
       << readableNumber(scene.dt) << " s asks for " << readableNumber(steps)
       << " steps, past the limit of " << limits.steps
       << " (raise $.dt or lower $.duration, or raise the limit with --max-steps)";
    return os.str();
  }
  for (const RodDef& rod : scene.rods) {
    if (rod.elements > limits.elements) {
      os << file << ": " << (rod.where.empty() ? "rod '" + rod.name + "'" : rod.where)
         << ".elements: " << rod.elements << " elements, past the limit of " << limits.elements
         << " per rod (the dense per-rod systems grow as N^2 in memory and N^3 in time; raise "
            "it with --max-elements)";
      return os.str();
    }
    if (const double f = fastestDrive(rod); f * scene.dt > 0.5) {
      os << file << ": " << (rod.where.empty() ? "rod '" + rod.name + "'" : rod.where)
         << ".left_end: a sine drive of " << readableNumber(f)
         << " Hz needs dt <= " << readableNumber(0.5 / f) << " s to be followed (dt is "
         << readableNumber(scene.dt) << " s): lower the frequency or $.dt";
      return os.str();
    }
  }
  const double bytes = recordBytes(scene, samples);
  if (bytes > limits.recordBytes) {
    os << file << ": the recorded frames would take " << readableNumber(bytes / 1e9) << " GB ("
       << frames << " frames x " << scene.rods.size() << " rods x " << samples
       << " points), past the limit of " << readableNumber(limits.recordBytes / 1e9)
       << " GB (lower $.fps, $.duration or --samples, or raise the limit with --max-memory)";
    return os.str();
  }
  for (const auto& [key, value] : {std::pair{"width", scene.width}, {"height", scene.height}})
    if (value > limits.imageSide) {
      os << file << ": $." << key << " = " << readableNumber(value) << " px is past the limit of "
         << limits.imageSide << " px per side";
      return os.str();
    }
  return {};
}

}  // namespace sc::physics
