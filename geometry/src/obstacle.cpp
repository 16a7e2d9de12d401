// Static obstacles (obstacle.h).
#include "superclothoid/geometry/obstacle.h"

#include <algorithm>

namespace sc::geometry {

Obstacle Obstacle::ground(double y, double friction, Vec2 normal) {
  return halfPlane(Vec2(0.0, y), normal, friction);
}

Obstacle Obstacle::halfPlane(const Vec2& point, const Vec2& normal, double friction) {
  Obstacle o;
  o.kind = Kind::HalfPlane;
  o.a = point;
  o.normal = normal.norm() > 0.0 ? Vec2(normal.normalized()) : normal;
  o.friction = friction;
  return o;
}

Obstacle Obstacle::segment(const Vec2& a, const Vec2& b, double friction) {
  Obstacle o;
  o.kind = Kind::Segment;
  o.a = a;
  o.b = b;
  o.friction = friction;
  return o;
}

Obstacle Obstacle::circle(const Vec2& center, double radius, double friction) {
  Obstacle o;
  o.kind = Kind::Circle;
  o.a = center;
  o.radius = radius;
  o.friction = friction;
  return o;
}

double obstacleGap(const Obstacle& o, const Vec2& p, Vec2* normal) {
  switch (o.kind) {
    case Obstacle::Kind::HalfPlane:
      if (normal) *normal = o.normal;
      return o.normal.dot(p - o.a);
    case Obstacle::Kind::Segment: {
      const Vec2 ab = o.b - o.a;
      const double t = std::clamp((p - o.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      const Vec2 d = p - (o.a + t * ab);
      const double g = d.norm();
      if (normal) *normal = g > 1e-15 ? Vec2(d / g) : Vec2(perp(ab).normalized());
      return g;
    }
    case Obstacle::Kind::Circle: {
      const Vec2 d = p - o.a;
      const double g = d.norm();
      if (normal) *normal = g > 1e-15 ? Vec2(d / g) : Vec2(0.0, 1.0);
      return g - o.radius;
    }
  }
  return 0.0;
}

}  // namespace sc::geometry
