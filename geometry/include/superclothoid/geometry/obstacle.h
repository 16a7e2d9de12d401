#pragma once
// Static obstacles of a scene: the shapes rods collide with (physics) and that frames draw
// (render). One type for both: the friction coefficient is plain data the renderer ignores.

#include "superclothoid/geometry/types.h"

namespace sc::geometry {

struct Obstacle {
  enum class Kind {
    HalfPlane,  // the solid side of the line through `a` opposite to `normal`
    Segment,    // a two-sided segment a-b (thin wall)
    Circle,     // a solid disc (center a, radius)
  };
  Kind kind = Kind::HalfPlane;
  Vec2 a{0.0, 0.0};       // m: half-plane point, segment start or circle center
  Vec2 b{1.0, 0.0};       // m: segment end
  Vec2 normal{0.0, 1.0};  // half-plane outward unit normal (pointing to free space)
  double radius = 0.0;    // m, circle
  double friction = 0.0;  // Coulomb mu >= 0

  static Obstacle ground(double y, double friction, Vec2 normal = Vec2(0.0, 1.0));
  static Obstacle halfPlane(const Vec2& point, const Vec2& normal, double friction);
  static Obstacle segment(const Vec2& a, const Vec2& b, double friction);
  static Obstacle circle(const Vec2& center, double radius, double friction);
};

// Gap between a point and an obstacle (m, negative inside) and the unit normal pointing from
// the obstacle to the point.
double obstacleGap(const Obstacle& obstacle, const Vec2& p, Vec2* normal);

}  // namespace sc::geometry
