#include "superclothoid/physics/motion.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sc::physics {

Motion Motion::constant(double value) {
  Motion m;
  m.kind = Kind::Constant;
  m.offset = value;
  return m;
}

Motion Motion::sine(double offset, double amplitude, double frequency, double phase) {
  Motion m;
  m.kind = Kind::Sine;
  m.offset = offset;
  m.amplitude = amplitude;
  m.frequency = frequency;
  m.phase = phase;
  return m;
}

Motion Motion::fromKeyframes(std::vector<std::pair<double, double>> keys, bool smooth) {
  Motion m;
  m.kind = Kind::Keyframes;
  m.keyframes = std::move(keys);
  m.smooth = smooth;
  if (!m.keyframes.empty()) m.offset = m.keyframes.front().second;
  return m;
}

namespace {

// Position of t among keyframes: index i of the interval [t_i, t_{i+1}] and the local
// parameter in [0, 1]; false outside the keyframe range (or with one key).
bool locate(const std::vector<std::pair<double, double>>& keys, double t, std::size_t& i,
            double& x) {
  if (keys.size() < 2 || t <= keys.front().first || t >= keys.back().first) return false;
  const auto it = std::upper_bound(keys.begin(), keys.end(), t,
                                   [](double v, const auto& k) { return v < k.first; });
  i = static_cast<std::size_t>(it - keys.begin()) - 1;
  x = (t - keys[i].first) / (keys[i + 1].first - keys[i].first);
  return true;
}

}  // namespace

double Motion::value(double t) const {
  switch (kind) {
    case Kind::Constant: return offset;
    case Kind::Sine:
      return offset + amplitude * std::sin(2.0 * std::numbers::pi * frequency * t + phase);
    case Kind::Keyframes: {
      if (keyframes.empty()) return offset;
      std::size_t i = 0;
      double x = 0.0;
      if (!locate(keyframes, t, i, x))
        return t <= keyframes.front().first ? keyframes.front().second : keyframes.back().second;
      const double w = smooth ? x * x * (3.0 - 2.0 * x) : x;
      return keyframes[i].second + w * (keyframes[i + 1].second - keyframes[i].second);
    }
  }
  return offset;
}

double Motion::velocity(double t) const {
  switch (kind) {
    case Kind::Constant: return 0.0;
    case Kind::Sine: {
      const double w = 2.0 * std::numbers::pi * frequency;
      return amplitude * w * std::cos(w * t + phase);
    }
    case Kind::Keyframes: {
      std::size_t i = 0;
      double x = 0.0;
      if (!locate(keyframes, t, i, x)) return 0.0;
      const double dt = keyframes[i + 1].first - keyframes[i].first;
      const double dv = keyframes[i + 1].second - keyframes[i].second;
      return (smooth ? 6.0 * x * (1.0 - x) : 1.0) * dv / dt;
    }
  }
  return 0.0;
}

double Motion::acceleration(double t) const {
  switch (kind) {
    case Kind::Constant: return 0.0;
    case Kind::Sine: {
      const double w = 2.0 * std::numbers::pi * frequency;
      return -amplitude * w * w * std::sin(w * t + phase);
    }
    case Kind::Keyframes: {
      std::size_t i = 0;
      double x = 0.0;
      if (!smooth || !locate(keyframes, t, i, x)) return 0.0;
      const double dt = keyframes[i + 1].first - keyframes[i].first;
      const double dv = keyframes[i + 1].second - keyframes[i].second;
      return (6.0 - 12.0 * x) * dv / (dt * dt);
    }
  }
  return 0.0;
}

}  // namespace sc::physics
