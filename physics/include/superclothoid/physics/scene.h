#pragma once
// Scenes (simulation input) and trajectories (simulation output), DESIGN.md section 8.
// A scene is parsed into plain structs with defaults and units; the pipeline (apps) may also
// build them in code and hand fitted curves in through RodDef::curve.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "superclothoid/geometry/curve.h"
#include "superclothoid/geometry/json_view.h"
#include "superclothoid/physics/inverse_statics.h"
#include "superclothoid/physics/rod.h"
#include "superclothoid/physics/world.h"

namespace sc {

enum class RestShape {
  AsDrawn,         // c_rest = the drawn curvatures (the rod sags under gravity)
  Straight,        // c_rest = 0
  InverseStatics,  // c_rest such that the drawn shape is an equilibrium under gravity
                   // (applyInverseStatics, inverse_statics.h; applied by buildWorld)
  Explicit,        // c_rest given as numbers ("rest": [...], RodDef::restCoordinates), e.g.
                   // computed by the pipeline for pieces glued at a corner
};

struct MaterialDef {
  double EI = 1e-3;           // N m^2
  double rhoS = 0.01;         // kg/m
  double damping = 0.0;       // mu, s
  double air = 0.0;           // nu, kg/(m s)
  double angleDamping = 0.0;  // tau, N m s
  Material toMaterial() const { return {EI, rhoS, damping, air, angleDamping}; }
};

struct RodDef {
  std::string name;                 // default "rod<i>"
  RodModel model = RodModel::SuperClothoid;
  std::size_t elements = 0;         // 0: follow the curve (or 8 for points)
  // Geometry, world metres: exactly one of curve / points is used (curve wins if both).
  std::optional<AngleBasisCurve> curve;
  std::vector<Vec2> points;         // a world polyline, approximated by `elements` elements
  MaterialDef material;
  RestShape rest = RestShape::AsDrawn;
  std::vector<double> restCoordinates;  // RestShape::Explicit: one per curvature coordinate
  LeftEnd leftEnd;
  Vec2 initialVelocity{0.0, 0.0};   // m/s, rigid translation at t = 0
  double initialAngularVelocity = 0.0;  // rad/s, rigid rotation about r0 at t = 0
  std::string color;                // render hints, passed through ("" = unset)
  double width = 0.0;               // px, 0 = unset
};

struct ForceDef {
  enum class Kind { Point, Gust };
  Kind kind = Kind::Point;
  std::string rod;         // rod name
  double s = 0.0;          // m (point forces; clamped to [0, L])
  Vec2 force{0.0, 0.0};    // N (point) or N/m (gust)
  double from = 0.0;       // s
  double to = 1e300;       // s
};

struct SceneDef {
  std::string source;               // file name for messages
  Vec2 gravity{0.0, -9.81};         // m/s^2
  double duration = 2.0;            // s
  double dt = 0.001;                // s, nominal step
  bool adaptive = true;
  double fps = 30.0;                // output frames per second
  double pixelsPerMeter = 1000.0;
  double width = 0.0, height = 0.0;  // canvas px (0 = unknown)
  std::optional<double> groundY;    // m (render info; contact is another issue)
  std::vector<RodDef> rods;
  std::vector<ForceDef> forces;
  nlohmann::json render;            // the scene's "render" object, passed through
  nlohmann::json raw;               // the whole scene document (for later extensions)
};

// The scene's optional "inverse_statics": {"safety", "strict"} over `defaults` (how an
// unstable material is handled); InputError naming the JSON path when invalid.
InverseStaticsOptions parseInverseStaticsOptions(const JsonView& root,
                                                 InverseStaticsOptions defaults = {});

// Parse a scene; every error is an InputError naming the file and the JSON path.
SceneDef parseScene(const JsonView& root);
SceneDef loadScene(const std::filesystem::path& file);

// A simple approximation of a world polyline by `elements` uniform elements of `model`
// (curvatures from the discrete turning angles). The real fitter lives in fitting/.
AngleBasisCurve approximatePolyline(const std::vector<Vec2>& points, RodModel model,
                                    std::size_t elements);

// The rod of a definition (shape, rest curvatures, end modes, initial velocity).
Rod buildRod(const RodDef& def, std::vector<std::string>* notes = nullptr);
// A world with all rods and forces of the scene. `notes` collects remarks for the stats.
World buildWorld(const SceneDef& scene, std::vector<std::string>* notes = nullptr);

struct TrajectoryOptions {
  std::size_t samples = 32;  // points per rod per frame, uniform in arc length
};

// (Named SimulationRecord, not Trajectory: sc::Trajectory is the render library's parsed
// trajectory file, and one program links both libraries. Renamed by the lead.)
struct SimulationRecord {
  nlohmann::json scene;                 // render info
  nlohmann::json frames = nlohmann::json::array();
  WorldStats stats;
  nlohmann::json contactStats;          // constraint/contact solver statistics (or null)
  std::vector<std::string> notes;
  nlohmann::json toJson() const;
};

// Simulate the scene from t = 0 to duration, recording a frame at t = 0 and every 1/fps.
// The scene's constraints, ground, obstacles and contact (scene_contact.h) are installed.
// Throws std::runtime_error (naming time and rod) when the run cannot continue.
SimulationRecord simulateScene(const SceneDef& scene, const TrajectoryOptions& options = {});

// One frame of the world (t, rods with points, q, energies).
nlohmann::json frameJson(const World& world, std::size_t samples);

}  // namespace sc
