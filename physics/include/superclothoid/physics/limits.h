#pragma once
// The documented limits of a scene and of a run (docs/DESIGN.md, Errors and failures: Limits).
//
// Two kinds:
// - magnitudes (`limits::k...`): the range a value in a scene file may take, in SI units.
//   Beyond them the products the dynamics forms (rhoS g L^3 / EI, M^-1 K h^2, ...) overflow or
//   lose every digit, so the value is refused where it is read, by file and JSON path, instead
//   of failing later as "not finite". They are not flags: a scene past them is not a scene
//   this engine can simulate meaningfully;
// - sizes (`RunLimits`): how much work and memory a run may ask for (frames, steps, elements,
//   pixels). Each is checked before any work starts (checkRunLimits) and can be raised from the
//   command line (--max-frames, ...), because a large run is legitimate when it is meant.
//
// Memory of a simulation is predictable from its inputs: the recorded frames dominate,
// frames x sum over rods of (2 x samples + coordinates + 3) doubles (recordBytes), next to
// which the world itself (a few n x n matrices per rod, n = N + 3) is small.

#include <cstddef>
#include <string>

namespace sc::physics {

struct SceneDef;

namespace limits {
inline constexpr double kMaxCoordinate = 1e6;       // m: any position (points, ground, obstacles)
inline constexpr double kMaxGravity = 1e4;          // m/s^2: |g| (a thousand g)
inline constexpr double kMaxStiffness = 1e9;        // N m^2: EI (a large steel I-beam)
inline constexpr double kMaxMassPerLength = 1e6;    // kg/m: rhoS
inline constexpr double kMaxInternalDamping = 1e3;  // s: mu
inline constexpr double kMaxDrag = 1e9;             // kg/(m s), N m s: air, angle damping
inline constexpr double kMaxForce = 1e9;            // N (point), N/m (gust), N m (torque)
inline constexpr double kMaxSpeed = 1e4;            // m/s: initial velocity
inline constexpr double kMaxAngularSpeed = 1e5;     // rad/s: initial angular velocity
inline constexpr double kMaxDuration = 1e7;         // s: a scene's duration (4 months)
inline constexpr double kMinStep = 1e-9;            // s: dt (StepOptions::minStep is 1e-8)
inline constexpr double kMaxStep = 1.0;             // s: dt
inline constexpr double kMaxFrameRate = 1e4;        // frames/s
inline constexpr double kMaxPixelsPerMeter = 1e9;   // px/m
// Vertices of a polygon obstacle: every gap evaluation visits every edge, per contact
// candidate and step; a drawn outline simplified to 1e-4 m has ~100 (docs/DESIGN.md, 9).
inline constexpr std::size_t kMaxPolygonPoints = 10'000;
// A driven end moving faster than the step can sample is aliased, not simulated: the
// frequency of a sine drive times dt is at most 1/2 (Nyquist), and at most this in Hz.
inline constexpr double kMaxDriveFrequency = 1e4;  // Hz
}  // namespace limits

struct RunLimits {
  long long frames = 100'000;    // recorded frames, floor(duration x fps) + 1 (--max-frames)
  long long steps = 10'000'000;  // nominal steps, duration / dt (--max-steps)
  std::size_t elements = 500;    // elements per rod (--max-elements)
  double recordBytes = 2.0e9;    // bytes of the recorded frames (--max-memory, in GB)
  int imageSide = 16384;         // px: width or height of a frame (--width/--height checks)
  // Every step of the driver, accepted or rejected, counts towards this many; past it the run
  // stops as incomplete (a run whose adaptive step keeps shrinking does not go on forever).
  // 0: ten times `steps`.
  long long attempts = 0;
};

// Frames a run records (at most): t = 0, every 1/fps, and the duration itself.
long long frameCount(const SceneDef& scene);
// Bytes of the recorded frames (SimulationRecord::frames) with `samples` points per rod.
double recordBytes(const SceneDef& scene, std::size_t samples);

// Empty when the scene fits the limits; otherwise one line naming the file, the key, the
// value, the limit and the flag that raises it. The caller throws InputError (exit 2).
std::string checkRunLimits(const SceneDef& scene, std::size_t samples, const RunLimits& limits);

}  // namespace sc::physics
