#include "superclothoid/geometry/clothoid.h"

#include "superclothoid/geometry/fresnel.h"

namespace sc::geometry {

Vec2 ClothoidElement::position(double u) const {
  // theta(t u) = startAngle + (curvature u) t + (curvatureSlope u^2) t^2 / 2, t in [0, 1]:
  // r(u) = start + u (X, Y)(curvatureSlope u^2, curvature u, startAngle).
  if (u == 0.0) return start;
  const FresnelPair xy = generalizedFresnel(curvatureSlope * u * u, curvature * u, startAngle);
  return start + u * Vec2(xy.c, xy.s);
}

}  // namespace sc::geometry
