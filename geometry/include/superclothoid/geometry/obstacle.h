#pragma once
// Static obstacles of a scene: the shapes rods collide with (physics) and that frames draw
// (render). One type for both: the friction coefficient is plain data the renderer ignores.

#include <string>
#include <vector>

#include "superclothoid/geometry/types.h"

namespace sc::geometry {

struct Obstacle {
  enum class Kind {
    HalfPlane,  // the solid side of the line through `a` opposite to `normal`
    Segment,    // a two-sided segment a-b (thin wall)
    Circle,     // a solid disc (center a, radius)
    // A filled polygon (`points`, any orientation, closed implicitly). Inside is the even-odd
    // rule (a point is inside when a ray from it crosses the outline an odd number of times),
    // so a self-intersecting outline is solid where SVG's fill-rule "evenodd" paints it.
    Polygon,
  };
  Kind kind = Kind::HalfPlane;
  Vec2 a{0.0, 0.0};          // m: half-plane point, segment start or circle center
  Vec2 b{1.0, 0.0};          // m: segment end
  Vec2 normal{0.0, 1.0};     // half-plane outward unit normal (pointing to free space)
  double radius = 0.0;       // m, circle
  std::vector<Vec2> points;  // m, polygon vertices (at least 3, not all on one line)
  double friction = 0.0;     // Coulomb mu >= 0
  // Drawn in the frames (render). A drawn shape made an obstacle by `animate` is already
  // painted by the drawing, so its obstacle is not drawn again (docs/DESIGN.md, 9).
  bool visible = true;

  static Obstacle ground(double y, double friction, Vec2 normal = Vec2(0.0, 1.0));
  static Obstacle halfPlane(const Vec2& point, const Vec2& normal, double friction);
  static Obstacle segment(const Vec2& a, const Vec2& b, double friction);
  static Obstacle circle(const Vec2& center, double radius, double friction);
  // The repeat of the first point at the end, if any, is dropped.
  static Obstacle polygon(std::vector<Vec2> points, double friction);
};

// Gap between a point and an obstacle (m, negative inside) and the unit normal pointing from
// the obstacle to the point (towards free space: the direction in which the gap grows). For a
// polygon the gap is the distance to the nearest edge, negative inside (even-odd); on the
// outline the normal is the edge's, pointing out of the solid side.
double obstacleGap(const Obstacle& obstacle, const Vec2& p, Vec2* normal);

// Whether p is inside a closed polygon by the even-odd rule (crossing count of a ray towards
// +x; a point on the outline may go either way).
bool insidePolygon(const std::vector<Vec2>& polygon, const Vec2& p);

// Empty when `points` can be a polygon obstacle (at least 3 finite points, not all on one
// line; a self-intersecting outline is fine), else what is wrong.
std::string polygonProblem(const std::vector<Vec2>& points);

// A closed outline with fewer vertices: the closed polyline `outline` (implicitly closed)
// simplified so that every input point is within `tolerance` of the result's edges (the
// result's vertices are input points, the first one kept; greedy longest chords). Outlines
// of fewer than 4 points come back unchanged.
std::vector<Vec2> simplifyClosedOutline(const std::vector<Vec2>& outline, double tolerance);

}  // namespace sc::geometry
