#pragma once
// Angles (radians): the turn between two directions, differences taken the short way round,
// unwrapping a sequence of angles, and the principal value.

#include <cmath>
#include <numbers>

#include "superclothoid/geometry/types.h"

namespace sc::geometry {

// The signed angle that turns direction `from` onto direction `to` (counter-clockwise
// positive), in [-pi, pi]; neither vector needs to be unit.
inline double turnAngle(const Vec2& from, const Vec2& to) {
  return std::atan2(from.x() * to.y() - from.y() * to.x(), from.dot(to));
}

// a - b brought into [-pi, pi] by whole turns: the turn from b to a the short way round.
// Exact (std::remainder by the double nearest 2 pi).
inline double angleDifference(double a, double b) {
  return std::remainder(a - b, 2.0 * std::numbers::pi);
}

// The angle angle + 2 pi k nearest to `reference` (within pi of it): unwraps a sequence of
// angles given in (-pi, pi] (atan2) into a continuous one, each angle near the previous
// unwrapped one. One whole turn is subtracted exactly as angle - 2 pi.
inline double unwrapNear(double angle, double reference) {
  constexpr double kTurn = 2.0 * std::numbers::pi;
  return angle - kTurn * std::round((angle - reference) / kTurn);
}

// The principal value of an angle, in (-pi, pi].
inline double wrapAngle(double angle) {
  double a = std::remainder(angle, 2.0 * std::numbers::pi);
  if (a <= -std::numbers::pi) a += 2.0 * std::numbers::pi;
  return a;
}

}  // namespace sc::geometry
