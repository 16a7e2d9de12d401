#pragma once
// A recorded motion as the renderer draws it: what `superclothoid simulate` writes and
// `superclothoid render` reads (the file is read and written by io/trajectory_io.h; the
// pipeline hands it over in memory). The file's layout, for reference:
//
// {"scene": {"pixels_per_meter", "width", "height" (canvas px; 0 or absent: derived from the
//            frames), "gravity", "ground": {"y", "friction"}, "obstacles": [...], "fps",
//            "duration", "rods": [{"name", "model", "elements", "length", "color", "width",
//            "tip_width", "order", "paint"}], "shapes": [...], "page_color",
//            "render": {"background": "file.png", "style": {...}}},
//  "frames": [{"t", "rods": [{"name", "points": [[x, y], ...], "q", "energy",
//              "curve": {"model", "r0", "theta0", "lengths", "kappa"} (optional, exact),
//              "contacts": [[x, y], ...] (optional)}]}],
//  "stats": {...}}
//
// Positions are world metres, y up.

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "superclothoid/geometry/curve.h"
#include "superclothoid/geometry/obstacle.h"
#include "superclothoid/geometry/paint.h"
#include "superclothoid/geometry/render_hints.h"
#include "superclothoid/geometry/shape.h"
#include "superclothoid/geometry/sketch_frame.h"
#include "superclothoid/geometry/types.h"
#include "superclothoid/render/photo.h"

namespace sc::render {
using namespace sc::geometry;

// How a rod is drawn; everything optional falls back to RenderStyle.
struct RodStyle {
  std::string name;
  std::string model;                         // "super-clothoid", ... (informational)
  int elements = 0;                          // element count N (0 when unknown)
  double length = 0.0;                       // m (0 when unknown)
  std::optional<std::string> color;          // "#rrggbb"
  std::optional<double> width;               // px at the root
  std::optional<double> tipWidth;            // px at the tip (taper), when given
  std::optional<AngleBasisCurve> restCurve;  // world metres ("rest_curve"), for the ghost overlay
  // From a drawing: the element's look (fill for closed rods, stroke colour, opacity, caps,
  // joins; its width wins over `width` when set) and its place in the z order of the
  // drawing (rods and shapes are drawn by increasing order; without one, rods are drawn
  // after every shape, in file order).
  std::optional<Paint> paint;
  std::optional<int> order;
};

struct TrajectoryScene {
  double pixelsPerMeter = SketchFrame::kDefaultPixelsPerMeter;  // px / m
  double width = 0.0;  // canvas px; 0 = derive from the frames
  double height = 0.0;
  Vec2 gravity{0.0, -9.81};       // m / s^2
  std::optional<double> groundY;  // m
  double groundFriction = 0.0;
  std::vector<Obstacle> obstacles;
  double fps = 30.0;      // frames per second of the recorded frames
  double duration = 0.0;  // s; 0 = time of the last frame
  std::vector<RodStyle> rods;
  std::vector<Shape> shapes;
  std::optional<std::string> pageColor;       // "#rrggbb": the drawing's page (below the picture)
  std::optional<std::string> backgroundName;  // the picture as the file names it
  std::optional<std::filesystem::path> background;  // resolved against the trajectory's folder
  std::map<std::string, StyleValue> style;          // "render.style" overrides (render_hints.h)
  // A photograph whose traced parts (rods) move (photo.h): in memory only, from a drawing
  // with an <image> (the trajectory file does not carry it). Its traced rods are not stroked.
  std::shared_ptr<const PhotoLayer> photo;
};

struct RodState {
  std::string name;
  std::vector<Vec2> points;              // K samples uniform in arc length, world metres
  std::optional<AngleBasisCurve> curve;  // exact curve in world metres, when written
  std::vector<Vec2> contacts;            // world metres
  std::vector<double> q;                 // generalized coordinates, when recorded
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

}  // namespace sc::render
