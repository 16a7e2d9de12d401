#pragma once
// The page of a sketch and the world it becomes. Pixels have y down and the origin at the
// page's top-left; world metres have y up and the origin at the page's bottom-left:
//   world = (x / ppm, (H - y) / ppm),   H the page height in pixels, ppm pixels per metre.
// So y = 0 is the bottom of the picture, and frames render back onto the page.

#include "superclothoid/geometry/curve.h"
#include "superclothoid/geometry/types.h"

namespace sc::geometry {

struct SketchFrame {
  static constexpr double kDefaultPixelsPerMeter = 1000.0;
  double pixelsPerMeter = kDefaultPixelsPerMeter;
  double height = 0.0;  // page height, px

  Vec2 toWorld(const Vec2& px) const {
    const double k = 1.0 / pixelsPerMeter;
    return {px.x() * k, (height - px.y()) * k};
  }
  Vec2 toPixels(const Vec2& world) const {
    return {world.x() * pixelsPerMeter, height - world.y() * pixelsPerMeter};
  }
  // A curve drawn in pixels, in world metres.
  AngleBasisCurve toWorld(const AngleBasisCurve& px) const {
    const double k = 1.0 / pixelsPerMeter;
    return px.mapped(k, true, Vec2(0.0, height * k));
  }
};

}  // namespace sc::geometry
