#pragma once
// The whole pipeline: sketch or scene -> fit -> rods -> inverse statics -> simulate ->
// render. Fitting and physics do not know each other; this library joins them. The stages
// hand each other typed values in memory (SceneDef, SimulationRecord, Trajectory); the
// scene.json and trajectory.json it writes are outputs a user can edit and run again.
//
// Scene keys read here on top of the physics scene (docs/FORMATS.md, all optional):
//   "sketch": "file.svg"                    strokes to turn into rods (relative to the scene)
//   "rods": [{"stroke": 2 | "name", ...}]   a rod from one stroke (fitted, mapped to metres)
//   "defaults": {model, elements, material, rest, left_end, clamp, color, width, ...}
//                                           for rods made from every stroke when "rods" is absent
//   "fit": {"tolerance": px}                fit tolerance for stroke rods (default 1 px)
//   "clamp": "first" | "last" | "lowest"    (per rod or in defaults) which stroke end is clamped
//   "gust": {"strength", "direction": [x, y], "from", "to"} | false
//                                           a smooth distributed push, as a fraction of the
//                                           rod's weight per length (default for sketches)

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "superclothoid/physics/scene.h"
#include "superclothoid/render/trajectory.h"

namespace sc::pipeline {
using namespace sc::geometry;
using namespace sc::physics;
using namespace sc::render;

struct AnimateOptions {
  std::filesystem::path input;           // sketch (.svg/.json with "strokes"), scene (.json) or
                                         // a photograph (.png/.jpg) with `trace`
  std::filesystem::path trace;           // with a photograph: the SVG of the strokes traced
                                         // over it (its page is the photo's frame)
  std::filesystem::path outputDir;       // frames, trajectory.json, scene.json, animation.mp4
  double tolerance = 1.0;                // px, fit tolerance (a scene's "fit" wins)
  std::optional<double> duration;        // s (default: the scene's, 4 s for sketches)
  std::optional<double> fps;             // default: the scene's, 30 for sketches
  bool gust = true;                      // the default gust for bare sketches
  double gustStrength = 0.3;             // x weight per length
  bool strict = false;                   // unstable material -> error instead of raising EI
  double safety = 1.5;                   // EI = safety x threshold when raised
  std::string backend = "cairo";         // "cairo" | "gl"
  bool video = true;                     // MP4 through ffmpeg when it is installed
  bool frames = true;                    // frame_NNNN.png (the MP4 is encoded from memory)
  int width = 0, height = 0;             // canvas override, px
  std::size_t samples = 48;              // points per rod per frame in trajectory.json
  std::optional<double> accuracy;        // target error / L: choose the cheapest model and N
  std::optional<double> worldHeight;     // m: the page's height in the world (a scene's
                                         // "world_height"; default 0.5 m, assemble.cpp)
  std::optional<Integrator> integrator;  // overrides the scene's (--integrator)
  int longSide = 1280;                   // px: default size of the frames' longer side for
                                         // drawings (width/height override it)
  RunLimits limits;                      // checked before any work (physics/limits.h)
  double timeLimit = 600.0;              // s of wall-clock simulation (0: none): past it the
                                         // frames so far are rendered, marked incomplete
  // The simulation's progress: simulated time and duration (s).
  std::function<void(double t, double duration)> simulateProgress;
};

struct StageReport {
  std::string stage;     // "fit", "simulate", "render", "video"
  double seconds = 0.0;  // wall time
  std::string summary;   // one line
};

struct AnimateResult {
  std::vector<StageReport> stages;
  std::vector<std::string> notes;    // remarks (EI raised, corners clamped, ...)
  std::vector<std::string> details;  // the exact numbers behind the notes (--verbose)
  int frames = 0;
  std::filesystem::path video;  // empty when none was written
  // False when the simulation stopped early (the time limit, a step that cannot succeed):
  // the frames it recorded are rendered, no video is made, DIR/INCOMPLETE says why.
  bool complete = true;
  std::string stopped;
};

// The scene a sketch or scene file becomes (strokes fitted and mapped to world metres as
// curve rods), with the fit's remarks appended to `notes` and its stage to `stages`.
// Throws InputError.
// A drawing with a photograph (an <image>) also gives `photo`, when asked for: the picture
// and its traced parts (every rod made from a stroke; docs/DESIGN.md, 9, a drawing with a photograph).
SceneDef assembleScene(const AnimateOptions& options, std::vector<std::string>& notes,
                       std::vector<StageReport>& stages,
                       std::vector<std::string>* details = nullptr,
                       std::shared_ptr<const PhotoLayer>* photo = nullptr);

// The recorded run as the renderer draws it; `baseDir` resolves a relative background
// picture (not checked here: the renderer reads it) and the photo's files (render.photo,
// read and decoded here unless `photo` gives it already decoded).
Trajectory trajectoryOf(const SceneDef& scene, const SimulationRecord& run,
                        const std::filesystem::path& baseDir,
                        std::shared_ptr<const PhotoLayer> photo = nullptr);

// Runs every stage; `log` receives one line per stage as it finishes; `progress` the frames
// rendered so far. Throws InputError for bad input (before any work for a run past its
// limits), std::runtime_error for failures; a simulation that stops early is a result with
// complete = false, not an exception.
AnimateResult runAnimate(const AnimateOptions& options,
                         const std::function<void(const StageReport&)>& log = {},
                         const std::function<void(int, int)>& progress = {});

}  // namespace sc::pipeline
