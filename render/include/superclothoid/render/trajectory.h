#pragma once
// The trajectory file (DESIGN.md section 8): what `superclothoid simulate` writes and
// `superclothoid render` reads.
//
// {"scene": {"pixels_per_meter", "width", "height" (canvas px; 0 or absent: derived from the
//            frames), "gravity", "ground": {"y", "friction"}, "obstacles": [...], "fps",
//            "duration", "rods": [{"name", "model", "elements", "length", "color", "width",
//            "tip_width"}], "render": {"background": "file.png", "style": {...}}},
//  "frames": [{"t", "rods": [{"name", "points": [[x, y], ...], "q", "energy",
//              "curve": {"model", "r0", "theta0", "lengths", "kappa"} (optional, exact),
//              "contacts": [[x, y], ...] (optional)}]}],
//  "stats": {...}}
//
// Positions are world metres, y up. Every error names the file and the JSON path.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "superclothoid/geometry/curve.h"
#include "superclothoid/geometry/json_view.h"
#include "superclothoid/geometry/types.h"

namespace sc {

// Static obstacles of the scene, world metres.
// A static obstacle as drawn (physics has its own sc::Obstacle with friction; the names
// differ because the tool links both libraries).
struct SceneObstacle {
  enum class Type { Segment, Circle, HalfPlane };
  Type type = Type::Segment;
  Vec2 a{0.0, 0.0};       // segment start | circle centre | a point of the half-plane boundary
  Vec2 b{0.0, 0.0};       // segment end | unused | outward normal (unit, pointing to free space)
  double radius = 0.0;    // circle radius (m)
};

// How a rod is drawn; everything optional falls back to RenderStyle.
struct RodStyle {
  std::string name;
  std::string model;                  // "super-clothoid", ... (informational)
  int elements = 0;                   // element count N (0 when unknown)
  double length = 0.0;                // m (0 when unknown)
  std::optional<std::string> color;   // "#rrggbb"
  std::optional<double> width;        // px at the root
  std::optional<double> tipWidth;     // px at the tip (taper), when given
  std::optional<AngleBasisCurve> restCurve;  // world metres ("rest_curve"), for the ghost overlay
};

struct TrajectoryScene {
  double pixelsPerMeter = 1000.0;     // px / m
  double width = 0.0;                 // canvas px; 0 = derive from the frames
  double height = 0.0;
  Vec2 gravity{0.0, -9.81};           // m / s^2
  std::optional<double> groundY;      // m
  double groundFriction = 0.0;
  std::vector<SceneObstacle> obstacles;
  double fps = 30.0;                  // frames per second of the recorded frames
  double duration = 0.0;              // s; 0 = time of the last frame
  std::vector<RodStyle> rods;
  std::optional<std::filesystem::path> background;  // resolved against the trajectory's folder
  nlohmann::json style = nlohmann::json::object();  // "render.style" overrides (see RenderStyle)
};

struct RodState {
  std::string name;
  std::vector<Vec2> points;                 // K samples uniform in arc length, world metres
  std::optional<AngleBasisCurve> curve;     // exact curve in world metres, when written
  std::vector<Vec2> contacts;               // world metres
  double kinetic = 0.0, elastic = 0.0, gravity = 0.0;  // J
};

struct TrajectoryFrame {
  double t = 0.0;  // s
  std::vector<RodState> rods;
};

struct Trajectory {
  TrajectoryScene scene;
  std::vector<TrajectoryFrame> frames;  // increasing t, at least one
  std::string source;                   // file name, for messages

  // scene.duration, or the last frame's time when the scene does not say.
  double duration() const;
  // The state at time t: frames interpolated linearly (points, and the curve's coordinates,
  // angle and origin when both frames have compatible curves); t is clamped to the range.
  TrajectoryFrame at(double t) const;
};

// Throws InputError (file + JSON path) for malformed input; `baseDir` resolves the
// background picture. The background file must exist.
Trajectory parseTrajectory(const JsonView& root, const std::filesystem::path& baseDir);
Trajectory readTrajectoryFile(const std::filesystem::path& file);

}  // namespace sc
