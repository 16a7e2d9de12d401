#pragma once
// A drawing as one picture: the role of every element and what holds what (docs/DESIGN.md,
// 9.2 Roles and connectivity). Everything here is in rendered-page pixels, y down, as the
// sketch reader gives it; the assembly (assemble.cpp) maps it to world metres.
//
// The rule, in order (each step only decides what the earlier ones left open):
//  1. Explicit roles win: a scene's "parts" entry, then the element's data-role (inherited
//     from its groups). A scene with a "rods" list makes the listed strokes rods.
//  2. Text is static. An open stroke with no fill is a rod, except a drawn ground (a nearly
//     level stroke across at least half the page in its lower half), which is static. A
//     closed or filled element is a shape; an open stroke drawn entirely inside a shape is a
//     detail of it (a mouth on a face: same layer) and goes with it.
//  3. Shapes that touch or overlap form one rigid cluster.
//  4. A cluster is static when it touches the page's bottom edge, has a static member, is
//     touched by the ends of two or more rods (a body holding legs and a tail, a head holding
//     hair) or by no rod at all.
//  5. Support flows from what is fixed: a rod is held at an end that touches a static shape,
//     else the page's bottom edge or a drawn ground, else a rod already held (joined there at
//     the drawn angle); when both ends qualify alike, the end the stroke was drawn from if
//     both are on shapes (hair, legs, whiskers are drawn from the root), else the lower end. When nothing holds any
//     remaining rod, the one with the lowest end is held at that end (free-standing), and
//     support flows on from it.
//  6. Every other cluster rides on the held rod nearest to it (the latest held among equally
//     near ones: a leaf rides on its twig, not on the trunk), attached at the rod's nearest
//     point with its offset and angle there.
// "Touch" means within max(3 px, the stroke width) on the rendered page.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "superclothoid/fitting/sketch.h"
#include "superclothoid/geometry/types.h"

namespace sc::pipeline {
using namespace sc::geometry;

enum class Role { Rod, Attached, Static, Loop, Hidden };
std::optional<Role> parseRole(const std::string& name);  // "rod", "attached", ...
const char* roleName(Role role);

// What holds a rod at its root.
enum class Holder { Shape, PageBottom, Ground, Rod, Nothing };

struct ElementPlan {
  Role role = Role::Static;
  bool explicitRole = false;  // from "parts", data-role or the scene's "rods"
  bool ground = false;        // a drawn ground (step 2)
  int cluster = -1;           // shapes: index into DrawingPlan::clusters
  // Rods: the held end, its holder and, for a rod held by a rod, where on the parent.
  bool rootIsLast = false;  // held at the stroke's last point
  Holder holder = Holder::Nothing;
  std::size_t parent = 0;  // Holder::Rod: the parent stroke; Holder::Shape: any stroke of the
                           // holding cluster
  Vec2 joint{0.0, 0.0};    // px: the held point (the root end, as drawn)
  std::string reason;      // what the rule decided and why, for the notes
};

struct ClusterPlan {
  std::vector<std::size_t> strokes;  // members (stroke indices)
  bool isStatic = true;
  std::optional<std::size_t> carrier;  // riding: the rod stroke it rides on
  Vec2 attachPoint{0.0, 0.0};          // px: the carrier's point nearest to the cluster
};

struct DrawingPlan {
  std::vector<ElementPlan> strokes;  // one per sketch stroke
  std::vector<ClusterPlan> clusters;
  std::vector<std::size_t> rodOrder;  // rods and loops, every parent before its children
};

// A role forced from outside the drawing (the scene's "parts" or "rods").
using RoleOverrides = std::map<std::size_t, Role>;  // stroke index -> role

// A shape rather than a stroke: closed, filled, or drawn with its ends meeting (step 2).
bool isShape(const fitting::SketchStroke& stroke);

// Applies the rule above. Texts are static and not part of the plan.
DrawingPlan planDrawing(const fitting::Sketch& sketch, const RoleOverrides& overrides);

// Geometry the plan uses, exposed for tests: the distance from p to the polyline and the
// arc length (px from the first point) of the nearest point.
struct PolylinePoint {
  double distance = 0.0;
  double s = 0.0;
  Vec2 point{0.0, 0.0};
};
PolylinePoint nearestOnPolyline(const std::vector<Vec2>& polyline, const Vec2& p);

}  // namespace sc::pipeline
