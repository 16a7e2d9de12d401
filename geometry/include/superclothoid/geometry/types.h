#pragma once
// Small shared vocabulary: 2D vectors and boxes (Eigen), and the rotation by +90 degrees.

#include <Eigen/Core>

namespace sc::geometry {

using Vec2 = Eigen::Vector2d;

// R (r) of docs/DESIGN.md, Units and conventions: rotation by +90 degrees (counter-clockwise).
inline Vec2 perp(const Vec2& v) { return {-v.y(), v.x()}; }

// Unit tangent at angle theta.
inline Vec2 unitVector(double theta);

struct BoundingBox {
  Vec2 min{0.0, 0.0};
  Vec2 max{0.0, 0.0};
  double width() const { return max.x() - min.x(); }
  double height() const { return max.y() - min.y(); }
  void extend(const Vec2& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
};

}  // namespace sc::geometry

#include <cmath>
inline sc::geometry::Vec2 sc::geometry::unitVector(double theta) {
  return {std::cos(theta), std::sin(theta)};
}
