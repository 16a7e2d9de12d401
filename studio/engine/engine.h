#pragma once
// The studio engine (docs/DESIGN.md, 14): the calls the studio page makes, in plain C++ with
// JSON strings in and out, so that the same code is bound to JavaScript (bindings.cpp,
// emscripten's embind) and run natively (engine_probe.cpp, the reference the node tests
// compare the WebAssembly build against). Errors never escape: a call returns the one-line
// message the command line prints (InputError text) or a JSON object with "ok": false.

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "superclothoid/physics/scene.h"

namespace sc::studio {

// "0.1.0 (wasm)" in the WebAssembly build, "0.1.0 (native)" otherwise.
std::string version();

// One stroke fitted by the fitter `superclothoid fit` uses. pointsJson: [[x, y], ...] in
// sketch pixels (y down); optionsJson: {"model": "clothoid"|"arcs"|"polyline", "tolerance":
// px, "closed": bool} (all optional). Returns
//   {"ok": true, "curve": {the first piece, as a curves-file record}, "pieces": [every piece],
//    "status": "ok"|..., "message": "...", "rmsPx", "maxPx", "segments", "ms"}
// or {"ok": false, "error": "..."}.
std::string fitStrokeJson(const std::string& pointsJson, const std::string& optionsJson);

// The scene `superclothoid animate` assembles from a sketch (the same code: pipeline's
// assembleScene; docs/DESIGN.md, 9 and 14). sketchJson: the JSON sketch format (docs/FORMATS.md,
// Sketches); optionsJson: {"tolerance": px, "gust": bool, "gust_strength", "duration", "fps",
// "world_height": m, "integrator", "accuracy", "strict": bool, "safety"} (all optional, the
// command line's defaults). Returns {"ok": true, "scene": {scene.json as animate writes it},
// "notes": [...]} or {"ok": false, "error": "..."}.
std::string sceneFromSketchJson(const std::string& sketchJson, const std::string& optionsJson);

// A scene being simulated (docs/DESIGN.md, 14: stepping, the grab spring).
class Simulation {
 public:
  Simulation();
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // A scene file's text (docs/FORMATS.md, Scene). "" on success, else the error line.
  std::string load(const std::string& sceneJson);
  // Advances the world by `seconds`, landing on every frame time k / fps on the way (so a run
  // advanced frame by frame steps exactly as `superclothoid simulate` does). "" or the error
  // line (a step that cannot succeed, the step budget, the wall-clock bound of one call).
  std::string advance(double seconds);
  double time() const;
  double steps() const;  // accepted steps since the load (a double: JavaScript's number)
  int rodCount() const;
  // Samples uniform in arc length, samplesPerElement per element plus the tip:
  // [x0, y0, x1, y1, ...] world metres. Empty for a bad index.
  std::vector<double> centreline(int rod, int samplesPerElement) const;
  // The frame the renderer would use for the scene (world metres, y up):
  // {"xmin", "ymin", "xmax", "ymax", "pixels_per_meter", "width", "height"} (canvas px).
  std::string viewJson() const;
  // The material point nearest to (x, y) within `radius` (world m):
  // {"rod": i, "s": s, "distance": d}, or "" when none.
  std::string pick(double x, double y, double radius) const;
  // A stiff damped spring from material point (rod, s) to (x, y), N/m (docs/DESIGN.md, 14).
  // "" or the error line.
  std::string grab(int rod, double s, double x, double y, double stiffness);
  void drag(double x, double y);
  void release();
  // Back to the state just after the last successful load. "" or the error line.
  std::string reset();

  // The scene loaded (for the native probe and tests).
  const physics::SceneDef* scene() const;
  const physics::World* world() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace sc::studio
