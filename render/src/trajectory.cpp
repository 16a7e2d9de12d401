// Interpolation of a recorded motion between its frames (trajectory.h).
#include "superclothoid/render/trajectory.h"

#include <algorithm>
#include <cmath>

namespace sc::render {
using namespace sc::geometry;
namespace {

// Linear blend of two curves with the same model and lengths; std::nullopt otherwise.
std::optional<AngleBasisCurve> blend(const AngleBasisCurve& a, const AngleBasisCurve& b, double w) {
  if (a.model() != b.model() || a.lengths() != b.lengths()) return std::nullopt;
  std::vector<double> c(a.coordinateCount());
  for (std::size_t i = 0; i < c.size(); ++i)
    c[i] = (1.0 - w) * a.coordinates()[i] + w * b.coordinates()[i];
  return AngleBasisCurve(a.model(), (1.0 - w) * a.origin() + w * b.origin(),
                         (1.0 - w) * a.startAngle() + w * b.startAngle(), a.lengths(),
                         std::move(c));
}

}  // namespace

double Trajectory::duration() const {
  if (scene.duration > 0.0) return scene.duration;
  return frames.empty() ? 0.0 : frames.back().t;
}

TrajectoryFrame Trajectory::at(double t) const {
  if (frames.size() == 1 || t <= frames.front().t) {
    TrajectoryFrame f = frames.front();
    f.t = t;
    return f;
  }
  if (t >= frames.back().t) {
    TrajectoryFrame f = frames.back();
    f.t = t;
    return f;
  }
  auto it = std::upper_bound(frames.begin(), frames.end(), t,
                             [](double v, const TrajectoryFrame& f) { return v < f.t; });
  const TrajectoryFrame& b = *it;
  const TrajectoryFrame& a = *(it - 1);
  const double span = b.t - a.t;
  const double w = span > 0.0 ? (t - a.t) / span : 0.0;
  // Near a recorded frame, take it as is (no blending artefacts on exact times).
  constexpr double kSnap = 1e-9;  // s, far below any frame interval
  if (t - a.t <= kSnap) {
    TrajectoryFrame f = a;
    f.t = t;
    return f;
  }
  if (b.t - t <= kSnap) {
    TrajectoryFrame f = b;
    f.t = t;
    return f;
  }
  TrajectoryFrame f = w < 0.5 ? a : b;  // contacts, energies: the nearer frame
  f.t = t;
  for (std::size_t i = 0; i < f.rods.size() && i < a.rods.size() && i < b.rods.size(); ++i) {
    const RodState& ra = a.rods[i];
    const RodState& rb = b.rods[i];
    RodState& out = f.rods[i];
    if (ra.points.size() == rb.points.size()) {
      out.points.resize(ra.points.size());
      for (std::size_t k = 0; k < ra.points.size(); ++k)
        out.points[k] = (1.0 - w) * ra.points[k] + w * rb.points[k];
    }
    out.curve.reset();
    if (ra.curve && rb.curve) out.curve = blend(*ra.curve, *rb.curve, w);
  }
  return f;
}

}  // namespace sc::render
