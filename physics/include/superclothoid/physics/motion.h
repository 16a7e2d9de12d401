#pragma once
// Prescribed motion of one base coordinate (x0, y0 or theta0) of a rod: a driven end
// (docs/DESIGN.md, Rod dynamics). Values are in metres (positions) or radians (angles), time in s.

#include <utility>
#include <vector>

namespace sc::physics {

struct Motion {
  enum class Kind {
    Constant,   // value(t) = offset
    Keyframes,  // piecewise-linear (or smoothstep) through keyframes, constant outside
    Sine,       // value(t) = offset + amplitude sin(2 pi frequency t + phase)
  };
  Kind kind = Kind::Constant;
  double offset = 0.0;  // m or rad: the constant value, or the centre of the sine
  // Keyframes: (time s, value m or rad), strictly increasing times.
  std::vector<std::pair<double, double>> keyframes;
  // Keyframes: smoothstep between keys (zero velocity at each key) instead of linear.
  bool smooth = false;
  double amplitude = 0.0;  // m or rad
  double frequency = 0.0;  // Hz
  double phase = 0.0;      // rad

  static Motion constant(double value);
  static Motion sine(double offset, double amplitude, double frequency, double phase = 0.0);
  static Motion fromKeyframes(std::vector<std::pair<double, double>> keys, bool smooth = false);

  double value(double t) const;
  double velocity(double t) const;      // d value / dt
  double acceleration(double t) const;  // d^2 value / dt^2 (0 at keyframe kinks)
};

}  // namespace sc::physics
