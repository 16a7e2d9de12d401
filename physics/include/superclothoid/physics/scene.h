#pragma once
// A scene (simulation input) as typed values, and its simulation record (output).
//
// The scene file is read and written by the io library (superclothoid/io/scene_io.h); the
// pipeline builds scenes in code from sketches. Everything here is plain data: physics never
// sees JSON. Rods are referred to by index (the reader resolves names); each definition keeps
// the JSON path it came from (`where`) so that errors found while building the world still
// name the place in the file (InputError(scene.source, where, ...)).

#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "superclothoid/geometry/curve.h"
#include "superclothoid/geometry/obstacle.h"
#include "superclothoid/geometry/paint.h"
#include "superclothoid/geometry/render_hints.h"
#include "superclothoid/geometry/sketch_frame.h"
#include "superclothoid/physics/contact.h"
#include "superclothoid/physics/inverse_statics.h"
#include "superclothoid/physics/limits.h"
#include "superclothoid/physics/rod.h"
#include "superclothoid/physics/world.h"

namespace sc::physics {
using namespace sc::geometry;

enum class RestShape {
  AsDrawn,         // c_rest = the drawn curvatures (the rod sags under gravity)
  Straight,        // c_rest = 0
  InverseStatics,  // c_rest such that the drawn shape is an equilibrium under gravity
                   // (applyInverseStatics, inverse_statics.h; applied by buildWorld)
  Explicit,        // c_rest given as numbers (RodDef::restCoordinates), e.g. computed by the
                   // pipeline for pieces glued at a corner
};

// One base coordinate as a scene gives it. A motion may be relative to the coordinate's drawn
// value (a sine is centred on it; "relative" keyframes are offsets from it): buildRod adds
// the drawn value once the rod's shape is known.
struct EndSpec {
  EndCoordinate end;
  bool relativeToDrawn = false;
};

struct LeftEndSpec {
  EndSpec x, y, angle;
};

struct RodDef {
  std::string name;   // unique in the scene
  std::string where;  // JSON path, for messages ("$.rods[2]")
  RodModel model = RodModel::SuperClothoid;
  std::size_t elements = 8;  // N
  // Geometry, world metres: `curve` when the rod is given by its exact curve (with `model`
  // and `elements` matching it), else `points`, approximated by `elements` elements.
  std::optional<AngleBasisCurve> curve;
  std::vector<Vec2> points;
  Material material;
  RestShape rest = RestShape::AsDrawn;
  std::vector<double> restCoordinates;  // RestShape::Explicit: one per curvature coordinate
  LeftEndSpec leftEnd;
  Vec2 initialVelocity{0.0, 0.0};       // m/s, rigid translation at t = 0
  double initialAngularVelocity = 0.0;  // rad/s, rigid rotation about r0 at t = 0
  std::string color;                    // render hints ("" = unset)
  double width = 0.0;                   // px, 0 = unset
  std::optional<Paint> paint;           // render hint: the drawn element's look
  std::optional<int> order;             // render hint: z order among the drawing's shapes
  // Contact: rods collide only with rods of the same group (docs/DESIGN.md, 6); "" is a group.
  std::string collisionGroup;
};

// An abscissa on a rod: metres, or the rod's end (resolved against its length).
struct Abscissa {
  double s = 0.0;
  bool atEnd = false;
};

// A bilateral constraint as the scene gives it (constraints.h builds the rows).
struct ConstraintDef {
  enum class Type { Position, Angle, Curvature, Loop, Glue };
  Type type = Type::Position;
  std::string where;  // JSON path, for messages
  std::size_t rod = 0;
  Abscissa s;
  std::optional<Vec2> targetPosition;  // position: default r(s) at t = 0
  std::optional<double> target;        // angle (rad) / curvature (1/m): default as drawn
  std::size_t other = 0;               // glue: the other rod (default `rod`)
  Abscissa otherS;
  int continuity = 0;            // 0, 1, 2 (G0, G1, G2)
  std::optional<double> offset;  // glue G1: angle offset (rad), default as drawn
};

// The ground: a half-plane through (0, y) with an upward (or given) normal.
struct GroundDef {
  double y = 0.0;              // m
  double friction = 0.5;       // Coulomb mu
  std::optional<Vec2> normal;  // non-zero, as given (normalized where used); none: (0, 1)
};

struct SceneDef {
  std::string source;        // file name for messages
  Vec2 gravity{0.0, -9.81};  // m/s^2
  double duration = 2.0;     // s
  double dt = 0.001;         // s, nominal step
  bool adaptive = true;
  // The time integrator (docs/DESIGN.md, Time stepping): the implicit midpoint rule by
  // default, the paper's semi-implicit Euler on request ("integrator" in the scene file).
  Integrator integrator = Integrator::Midpoint;
  // Adaptive implicit midpoint: accepted local error per step, a fraction of each rod's length.
  double tolerance = StepOptions{}.tolerance;
  // Worker threads for the rods' per-step work (StepOptions::threads): 0 = every core. The
  // motion is the same for every value.
  int threads = 0;
  double fps = 30.0;                                            // output frames per second
  double pixelsPerMeter = SketchFrame::kDefaultPixelsPerMeter;  // how frames map metres to pixels
  double width = 0.0, height = 0.0;                             // canvas px (0 = unknown)
  std::vector<RodDef> rods;
  std::vector<PointForce> pointForces;  // world.h; PointForce::s clamped to [0, L]
  std::vector<DistributedForce> distributedForces;
  std::vector<ConstraintDef> constraints;
  std::optional<GroundDef> ground;
  std::vector<Obstacle> obstacles;
  ContactOptions contact;  // radius, margin, self, rods, friction between rods
  InverseStaticsOptions inverseStatics;
  RenderHints render;

  // The index of the rod named `name`, if any.
  std::optional<std::size_t> rodIndex(const std::string& name) const;
};

// A simple approximation of a world polyline by `elements` uniform elements of `model`
// (curvatures from the discrete turning angles). The real fitter lives in fitting/.
AngleBasisCurve approximatePolyline(const std::vector<Vec2>& points, RodModel model,
                                    std::size_t elements);

// The rod of a definition (shape, rest curvatures, end modes, initial velocity).
Rod buildRod(const RodDef& def);
// A world with all rods and forces of the scene (inverse statics applied where asked).
// `notes` collects remarks for the stats. Throws InputError naming the rod for a material
// that cannot hold the drawing under strict inverse statics.
World buildWorld(const SceneDef& scene, std::vector<std::string>* notes = nullptr);

// Installs the scene's constraints, ground, obstacles and contact on `world` (built from
// `scene` by buildWorld) as one ConstraintContactHook and returns it, or nullptr when the
// scene has none. Throws InputError naming the constraint (abscissa outside [0, L],
// curvature continuity on a rigid chain, ...). `stats`, if given, also receives the per-step
// statistics (it must outlive the world's stepping).
std::shared_ptr<ConstraintContactHook> installConstraintsAndContact(
    World& world, const SceneDef& scene, ContactStatsSink* stats = nullptr);

struct TrajectoryOptions {
  std::size_t samples = 32;  // points per rod per frame, uniform in arc length
  // Checked before any work (limits.h): past one, simulateScene throws InputError.
  RunLimits limits;
  // Wall-clock limit of the run, s (0: none): past it the run stops (RunStopped, world.h).
  double timeLimit = 0.0;
  // Called after each recorded frame: the simulated time and the duration (a progress bar).
  std::function<void(double t, double duration)> progress;
  // A run that stops (the time limit, the step budget) or cannot continue (NumericalFailure):
  // false: simulateScene throws; true: it returns the frames recorded so far with
  // SimulationRecord::complete = false and the reason.
  bool keepPartial = false;
};

// One rod in one recorded frame.
struct RodFrame {
  std::vector<Vec2> points;  // samples uniform in arc length, world metres
  std::vector<double> q;     // generalized coordinates
  double kinetic = 0.0, elastic = 0.0, gravity = 0.0;  // J
};

struct FrameRecord {
  double t = 0.0;              // s
  std::vector<RodFrame> rods;  // in the scene's rod order
};

// What the built rods are (the world may re-approximate a definition's geometry).
struct RodSummary {
  std::string name;
  RodModel model = RodModel::SuperClothoid;
  std::size_t elements = 0;
  double length = 0.0;  // m
};

struct SimulationRecord {
  std::vector<RodSummary> rods;
  std::vector<FrameRecord> frames;
  WorldStats stats;
  std::optional<ContactStatsSink> contactStats;  // when constraints or contact were installed
  std::vector<std::string> notes;
  // False when the run ended before the duration (TrajectoryOptions::keepPartial); `stopped`
  // says why, where and when.
  bool complete = true;
  std::string stopped;
};

// Simulate the scene from t = 0 to duration, recording a frame at t = 0 and every 1/fps.
// The scene's constraints, ground, obstacles and contact are installed. Throws InputError
// when the scene is past a limit of options.limits (before any work); NumericalFailure
// (naming time and rod) when the run cannot continue and RunStopped at the time limit or the
// step budget, unless options.keepPartial.
SimulationRecord simulateScene(const SceneDef& scene, const TrajectoryOptions& options = {});

// One frame of the world.
FrameRecord recordFrame(const World& world, std::size_t samples);

}  // namespace sc::physics
