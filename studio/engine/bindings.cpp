// The studio engine's JavaScript API (docs/DESIGN.md, 14; the contract of issue 18): embind
// over engine.h. Every JSON value crosses as a string; no call throws into JavaScript.
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include "engine.h"

namespace {

// A copy of the samples as a Float64Array (the typed_memory_view aliases the wasm heap,
// which the next allocation may move: the copy is the caller's to keep).
emscripten::val centreline(const sc::studio::Simulation& sim, int rod, int samplesPerElement) {
  const std::vector<double> points = sim.centreline(rod, samplesPerElement);
  const emscripten::val view =
      emscripten::val(emscripten::typed_memory_view(points.size(), points.data()));
  return emscripten::val::global("Float64Array").new_(view);
}

}  // namespace

EMSCRIPTEN_BINDINGS(superclothoid) {
  using sc::studio::Simulation;
  emscripten::function("version", &sc::studio::version);
  emscripten::function("fitStroke", &sc::studio::fitStrokeJson);
  emscripten::function("sceneFromSketch", &sc::studio::sceneFromSketchJson);
  emscripten::class_<Simulation>("Simulation")
      .constructor<>()
      .function("load", &Simulation::load)
      .function("advance", &Simulation::advance)
      .function("time", &Simulation::time)
      .function("steps", &Simulation::steps)
      .function("rodCount", &Simulation::rodCount)
      .function("centreline", &centreline)
      .function("viewJson", &Simulation::viewJson)
      .function("pick", &Simulation::pick)
      .function("grab", &Simulation::grab)
      .function("drag", &Simulation::drag)
      .function("release", &Simulation::release)
      .function("reset", &Simulation::reset);
}
