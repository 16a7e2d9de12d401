// Foot projection (see foot_projection.h).
#include "foot_projection.h"

#include <algorithm>
#include <cmath>

#include "fit_internal.h"

namespace sc::fitting::detail {
using namespace sc::geometry;

CurvePoint pointAt(const AngleBasisCurve& curve, double s) {
  CurvePoint q;
  const double total = curve.length();
  if (s >= total) {
    q.element = curve.elementCount() - 1;
    q.u = curve.lengths()[q.element];
    q.r = curve.nodePositions().back();
  } else {
    q.element = curve.elementAt(std::max(s, 0.0));
    q.u = std::max(s, 0.0) - curve.nodeAbscissae()[q.element];
    q.r = q.u > 0.0 ? curve.element(q.element).position(q.u) : curve.element(q.element).start;
  }
  q.t = curve.element(q.element).tangent(q.u);
  return q;
}

CurvePoint projectFoot(const AngleBasisCurve& curve, const Vec2& p, double s, int iterations) {
  const double total = curve.length();
  s = std::clamp(s, 0.0, total);
  if (curve.model() == CurveModel::Polyline) {
    // Exact nearest point on the segment of s and its neighbours, repeated.
    for (int it = 0; it < 3; ++it) {
      const std::size_t e = curve.elementAt(s);
      double best = s, bestD = 1e300;
      for (std::size_t q = e > 0 ? e - 1 : 0; q <= std::min(e + 1, curve.elementCount() - 1); ++q) {
        const ClothoidElement& el = curve.element(q);
        const Vec2 t = el.tangent(0.0);
        const double u = std::clamp(t.dot(p - el.start), 0.0, el.length);
        const double d = (el.start + u * t - p).squaredNorm();
        if (d < bestD) {
          bestD = d;
          best = curve.nodeAbscissae()[q] + u;
        }
      }
      if (best == s) break;
      s = best;
    }
    CurvePoint q = pointAt(curve, s);
    q.clamped = s <= 0.0 || s >= total;
    return q;
  }
  return refineFoot(curve, p, pointAt(curve, s), iterations);
}

bool crossNode(const AngleBasisCurve& curve, double delta, CurvePoint& q, Moments* part,
               const std::vector<Moments>* full) {
  const ClothoidElement& own = curve.element(q.element);
  const double u = q.u + delta;
  CurvePoint at;
  Moments m;
  double rest = 0.0;
  if (u > own.length && q.element + 1 < curve.elementCount()) {
    at.element = q.element + 1;
    at.u = 0.0;
    at.r = curve.element(at.element).start;
    at.t = curve.element(at.element).tangent(0.0);
    rest = u - own.length;
  } else if (u < 0.0 && q.element > 0 && (part == nullptr || full != nullptr)) {
    at.element = q.element - 1;
    const ClothoidElement& previous = curve.element(at.element);
    at.u = previous.length;
    at.r = own.start;
    at.t = previous.tangent(previous.length);
    if (part != nullptr) m = (*full)[at.element];
    rest = u;
  } else {
    return false;
  }
  const ClothoidElement& el = curve.element(at.element);
  if (!(part != nullptr ? stepWithin<true>(el, rest, at, m) : stepWithin<false>(el, rest, at, m)))
    return false;
  q = at;
  if (part != nullptr) *part = m;
  return true;
}

CurvePoint refineFoot(const AngleBasisCurve& curve, const Vec2& p, CurvePoint q, int iterations,
                      Moments* part, const std::vector<Moments>* full, bool* partStale) {
  const double total = curve.length();
  double s = q.s(curve);
  Moments unused;
  bool jumped = false;  // q was re-evaluated elsewhere on the curve: `part` must be recomputed
  for (int it = 0; it < iterations; ++it) {
    const ClothoidElement& el = curve.element(q.element);
    const Vec2 d = q.r - p;
    const double kappa = el.curvatureAt(q.u);
    const double f = q.t.dot(d);
    double fp = 1.0 + kappa * perp(q.t).dot(d);
    if (fp < 0.2) fp = 1.0;  // near the centre of curvature: a plain gradient step
    const double step = std::clamp(-f / fp, -0.25 * total, 0.25 * total);
    const double next = std::clamp(s + step, 0.0, total);
    const double delta = next - s;
    if (std::abs(delta) <= 1e-13 * (1.0 + total)) break;
    s = next;
    Moments* moments = jumped ? nullptr : part;
    const bool moved = (moments != nullptr ? stepWithin<true>(el, delta, q, *moments)
                                           : stepWithin<false>(el, delta, q, unused)) ||
                       crossNode(curve, delta, q, moments, full);
    if (!moved) {
      q = pointAt(curve, s);
      jumped = true;
    }
    const ClothoidElement& now = curve.element(q.element);
    const double remaining = delta * delta *
                             (std::abs(now.curvatureAt(q.u)) +
                              std::abs(now.curvatureSlope) * (d.norm() + std::abs(delta)));
    if (remaining <= kConvergedStep * total) break;
  }
  if (part != nullptr && jumped) {
    if (partStale != nullptr) *partStale = true;
    else
      *part = curve.model() == CurveModel::Polyline ? Moments{}
                                                    : tangentMoments(curve.element(q.element), q.u);
  }
  q.clamped = s <= 0.0 || s >= total;
  return q;
}

std::vector<CurvePoint> projectFeet(const AngleBasisCurve& curve, const std::vector<Vec2>& points,
                                    const std::vector<double>& s, int iterations) {
  std::vector<CurvePoint> out(points.size());
  const double total = curve.length();
  if (curve.model() == CurveModel::Polyline) {
    for (std::size_t i = 1; i + 1 < points.size(); ++i)
      out[i] = projectFoot(curve, points[i], s[i], iterations);
    return out;
  }
  const auto& nodes = curve.nodeAbscissae();
  const std::size_t n = curve.elementCount();
  CurvePoint at = pointAt(curve, 0.0);
  for (std::size_t i = 1; i + 1 < points.size(); ++i) {
    const double si = std::clamp(s[i], 0.0, total);
    CurvePoint start;
    if (si < at.s(curve)) {
      start = pointAt(curve, si);  // out of order: on its own
    } else {
      while (at.element + 1 < n && si >= nodes[at.element + 1]) {
        const ClothoidElement& next = curve.element(at.element + 1);
        at = CurvePoint{at.element + 1, 0.0, next.start, next.tangent(0.0)};
      }
      const ClothoidElement& el = curve.element(at.element);
      const double u = std::min(si - nodes[at.element], el.length);
      Moments m;
      integrateTangent<false>(el, at.u, u, at.t, m);
      at.r += m.t0;
      at.u = std::max(at.u, u);
      start = at;
    }
    out[i] = refineFoot(curve, points[i], start, iterations);
  }
  return out;
}

std::vector<double> pointDistances(const AngleBasisCurve& curve, const std::vector<Vec2>& points) {
  std::vector<double> out(points.size(), 0.0);
  if (points.empty()) return out;
  const std::vector<double> s = cumulativeLength(points);
  const double total = curve.length();
  const double scale = s.back() > 0.0 ? total / s.back() : 0.0;
  CurvePoint previous = pointAt(curve, 0.0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    // From the previous foot (the points are in order); where the polyline parameter points
    // elsewhere on the curve, from there too, and keep the nearer foot.
    CurvePoint q = curve.model() == CurveModel::Polyline
                       ? projectFoot(curve, points[i], previous.s(curve), 12)
                       : refineFoot(curve, points[i], previous, 12);
    double d = (q.r - points[i]).norm();
    if (std::abs(s[i] * scale - q.s(curve)) > 0.02 * total) {
      const CurvePoint b = projectFoot(curve, points[i], s[i] * scale, 12);
      const double db = (b.r - points[i]).norm();
      if (db < d) {
        q = b;
        d = db;
      }
    }
    out[i] = d;
    previous = q;
  }
  return out;
}

}  // namespace sc::fitting::detail
