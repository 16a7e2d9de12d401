#pragma once
// The scene file (docs/FORMATS.md, "Scene"): JSON <-> SceneDef, the one place where scenes
// are read and written. Every error is an InputError naming the file and the JSON path; an
// unknown key is an error that suggests the nearest known one.
//
// The reader comes in parts so that the pipeline can read a scene that also names a sketch:
// it reads the settings, turns its "stroke" rods into RodDefs itself, reads the other rods
// with readRod, then the parts that refer to rods by name (readInteractions).

#include <filesystem>
#include <initializer_list>
#include <string_view>

#include <nlohmann/json.hpp>

#include "superclothoid/geometry/json_view.h"
#include "superclothoid/physics/scene.h"

namespace sc::io {
using namespace sc::geometry;
using namespace sc::physics;

// A whole scene. Keys outside the physics scene are errors.
SceneDef parseScene(const JsonView& root);
SceneDef loadScene(const std::filesystem::path& file);

// The scene's settings (gravity, duration, dt, adaptive, fps, pixels_per_meter, width, height,
// inverse_statics over `statics`, render) into `scene`; checks that every top-level key is a
// scene key or one of `extraKeys` (keys the caller reads itself).
void readSettings(const JsonView& root, SceneDef& scene,
                  std::initializer_list<std::string_view> extraKeys = {},
                  InverseStaticsOptions statics = {});

// Which optional rod properties a rod object gave.
struct RodKeys {
  bool model = false, elements = false, material = false, rest = false, color = false,
       width = false;
};

// The properties of a rod other than its geometry (name, material, rest, left_end, initial
// motion, colour, width) into `rod`; `extraKeys` are accepted and left to the caller.
RodKeys readRodProperties(const JsonView& v, RodDef& rod,
                          std::initializer_list<std::string_view> extraKeys = {});
// A rod with its geometry ("curve", "points" or "curves_file"; the latter resolved against
// `baseDir`, in pixels of `scene`'s canvas unless "curves_units" says metres).
RodDef readRod(const JsonView& v, std::size_t index, const SceneDef& scene,
               const std::filesystem::path& baseDir);

// "forces", "constraints", "ground", "obstacles", "contact", against scene.rods;
// `extraContactKeys` are keys of "contact" the caller reads itself (animate's "shapes").
void readInteractions(const JsonView& root, SceneDef& scene,
                      std::initializer_list<std::string_view> extraContactKeys = {});

// The scene as a file a user can edit and run again with `superclothoid simulate`.
nlohmann::json sceneToJson(const SceneDef& scene);

}  // namespace sc::io
