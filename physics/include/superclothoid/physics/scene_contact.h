#pragma once
// Scene integration of constraints and contact (DESIGN.md sections 5 and 8).
//
// Reads from the scene document (SceneDef::raw, errors name SceneDef::source and the JSON path):
//   "constraints": [...]            see constraints.h for the entries
//   "ground": y                     or {"y": m, "friction": mu (default 0.5),
//                                       "normal": [nx, ny] (default [0, 1]; an incline)}
//   "obstacles": [                  static obstacles, each with "friction" (default 0.5)
//     {"type": "halfplane", "point": [x, y], "normal": [nx, ny]},
//     {"type": "segment", "a": [x, y], "b": [x, y]},
//     {"type": "circle", "center": [x, y], "radius": m}]
//   "contact": {"radius": m (rod half-thickness, default 0), "margin": m (default 1e-3),
//               "self": bool (distant parts of one rod), "rods": bool (between rods),
//               "friction": mu between rods (default 0)}
// A "ground" with "y" only and no other key is also accepted as the render hint.

#include <memory>

#include "superclothoid/physics/contact.h"
#include "superclothoid/physics/scene.h"

namespace sc {

// Parse, validate (unknown rod, s outside [0, L], bad obstacle -> InputError) and install one
// ConstraintContactHook on `world` (built from `scene` by buildWorld). Returns the hook, or
// nullptr when the scene has neither constraints nor contact. `stats`, if given, receives the
// per-step statistics as well (it must outlive the world's stepping).
std::shared_ptr<ConstraintContactHook> addSceneConstraintsAndContact(
    World& world, const SceneDef& scene, ContactStatsSink* stats = nullptr);

}  // namespace sc
