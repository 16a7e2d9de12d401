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

namespace {

// Discs that cover the consecutive parts of a curve or a polyline (every point of part k lies
// within radius of centre), and discs that cover kGroup consecutive discs of the level below,
// up to a top level of at most kGroup: a nearest search descends only into discs that come
// nearer than the best distance found so far (|p - centre| - radius is a lower bound of the
// distance to what a disc covers), about log(n) discs per level for a point near the set.
class DiscCover {
 public:
  void add(const Vec2& c, double r) {
    centre_[0].push_back(c);
    radius_[0].push_back(r);
  }
  void build() {
    while (centre_.back().size() > kGroup) {
      const std::vector<Vec2>& cs = centre_.back();
      const std::vector<double>& rs = radius_.back();
      std::vector<Vec2> up;
      std::vector<double> ur;
      for (std::size_t g = 0; g < cs.size(); g += kGroup) {
        const std::size_t end = std::min(g + kGroup, cs.size());
        Vec2 lo = cs[g], hi = cs[g];
        for (std::size_t k = g; k < end; ++k) {
          lo = lo.cwiseMin(cs[k]);
          hi = hi.cwiseMax(cs[k]);
        }
        const Vec2 c = 0.5 * (lo + hi);
        double r = 0.0;
        for (std::size_t k = g; k < end; ++k) r = std::max(r, (cs[k] - c).norm() + rs[k]);
        up.push_back(c);
        ur.push_back(r);
      }
      centre_.push_back(std::move(up));
      radius_.push_back(std::move(ur));
    }
  }
  // visit(k) for every part k whose disc comes nearer to p than `best` (which visit may lower),
  // until visit returns true.
  template <class Visit>
  void search(const Vec2& p, const double& best, Visit&& visit) const {
    descend(centre_.size() - 1, 0, centre_.back().size(), p, best, visit);
  }

 private:
  static constexpr std::size_t kGroup = 16;
  template <class Visit>
  bool descend(std::size_t level, std::size_t from, std::size_t to, const Vec2& p,
               const double& best, Visit& visit) const {
    for (std::size_t k = from; k < to; ++k) {
      if ((p - centre_[level][k]).norm() - radius_[level][k] >= best) continue;
      if (level == 0
              ? visit(k)
              : descend(level - 1, k * kGroup,
                        std::min((k + 1) * kGroup, centre_[level - 1].size()), p, best, visit))
        return true;
    }
    return false;
  }
  std::vector<std::vector<Vec2>> centre_{1};
  std::vector<std::vector<double>> radius_{1};
};

// Squared distance of p to the segment [a, b].
double segmentDistanceSquared(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double dd = d.squaredNorm();
  const double t = dd > 0.0 ? std::clamp((p - a).dot(d) / dd, 0.0, 1.0) : 0.0;
  return (a + t * d - p).squaredNorm();
}
// Moves q along element `el` of `curve` from its abscissa q.u to u (exact: the element's
// tangent integral; a straight step for polylines).
void advanceAlong(const AngleBasisCurve& curve, const ClothoidElement& el, CurvePoint& q,
                  double u) {
  if (curve.model() == CurveModel::Polyline) {
    q.r = el.start + u * q.t;
  } else {
    Moments m;
    integrateTangent<false>(el, q.u, u, q.t, m);
    q.r += m.t0;
  }
  q.u = u;
}

// The curve points at local abscissae u = length (k + frac) / counts[e], k = 0 .. counts[e] - 1,
// of every element e, by one sweep of the tangent along each element (no Fresnel evaluation).
std::vector<CurvePoint> sweepPoints(const AngleBasisCurve& curve,
                                    const std::vector<std::size_t>& counts, double frac) {
  std::vector<CurvePoint> out;
  for (std::size_t e = 0; e < curve.elementCount(); ++e) {
    const ClothoidElement& el = curve.element(e);
    CurvePoint q{e, 0.0, el.start, el.tangent(0.0)};
    for (std::size_t k = 0; k < counts[e]; ++k) {
      const double u = el.length * (static_cast<double>(k) + frac) / static_cast<double>(counts[e]);
      advanceAlong(curve, el, q, u);
      out.push_back(q);
    }
  }
  return out;
}

// Parts per element for parts of at most `spacing` (at least one per element).
std::vector<std::size_t> partCounts(const AngleBasisCurve& curve, double spacing) {
  std::vector<std::size_t> counts;
  for (double l : curve.lengths())
    counts.push_back(
        static_cast<std::size_t>(std::clamp(std::ceil(l / std::max(spacing, 1e-300)), 1.0, 1e7)));
  return counts;
}

}  // namespace

std::vector<double> pointDistances(const AngleBasisCurve& curve, const std::vector<Vec2>& points) {
  std::vector<double> out(points.size(), 0.0);
  if (points.empty()) return out;
  const double total = curve.length();
  // The curve in chunks of at most 1/256 of its length (at least one per element), each
  // covered by the disc of half its length around its middle point (a curve point within arc
  // length l / 2 of it is within distance l / 2).
  const std::vector<std::size_t> counts = partCounts(curve, total / 256.0);
  const std::vector<CurvePoint> middles = sweepPoints(curve, counts, 0.5);
  DiscCover cover;
  {
    std::size_t k = 0;
    for (std::size_t e = 0; e < counts.size(); ++e)
      for (std::size_t j = 0; j < counts[e]; ++j, ++k)
        cover.add(middles[k].r, 0.5 * curve.lengths()[e] / static_cast<double>(counts[e]));
  }
  cover.build();
  auto foot = [&](const Vec2& p, const CurvePoint& from) {
    return curve.model() == CurveModel::Polyline ? projectFoot(curve, p, from.s(curve), 12)
                                                 : refineFoot(curve, p, from, 12);
  };
  CurvePoint previous = pointAt(curve, 0.0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    // First from the previous foot (the points are in order: usually the nearest), then from
    // every chunk that could hold a nearer point: the global nearest point of the curve, so a
    // point never counts as near the curve by its distance to some far part of it, nor as far
    // from it when a foot search stopped at a local minimum (the far side of a thin shape).
    CurvePoint q = foot(points[i], previous);
    double best = (q.r - points[i]).norm();
    // Distances within 1e-12 of the length are equal (rounding).
    const double slack = 1e-12 * (total + points[i].cwiseAbs().maxCoeff());
    double bound = best - slack;
    cover.search(points[i], bound, [&](std::size_t k) {
      const double atMiddle = (middles[k].r - points[i]).norm();
      const CurvePoint c = foot(points[i], middles[k]);
      const double d = (c.r - points[i]).norm();
      if (std::min(d, atMiddle) < best) {
        best = std::min(d, atMiddle);
        q = d <= atMiddle ? c : middles[k];
        bound = best - slack;
      }
      return false;
    });
    out[i] = best;
    previous = q;
  }
  return out;
}

CurveToPolyline curveToPolylineDistance(const AngleBasisCurve& curve,
                                        const std::vector<Vec2>& points, double spacing) {
  CurveToPolyline out;
  if (points.empty()) return out;
  const double total = curve.length();
  constexpr double kMaxSamples = 20000.0;
  out.spacing = std::max(spacing, total / kMaxSamples);
  DiscCover cover;
  for (std::size_t k = 0; k + 1 < points.size(); ++k)
    cover.add(0.5 * (points[k] + points[k + 1]), 0.5 * (points[k + 1] - points[k]).norm());
  if (points.size() == 1) cover.add(points[0], 0.0);
  cover.build();
  std::size_t nearest = 0;  // the previous sample's nearest segment: a first upper bound
  // The distance of r to the polyline, or an upper bound of it at most the maximum so far (then
  // r cannot raise the maximum and the search ends).
  auto distance = [&](const Vec2& r) {
    if (points.size() == 1) return (r - points[0]).norm();
    double best2 = segmentDistanceSquared(r, points[nearest], points[nearest + 1]);
    double best = std::sqrt(best2);
    if (best <= out.distance) return best;
    cover.search(r, best, [&](std::size_t k) {
      const double d2 = segmentDistanceSquared(r, points[k], points[k + 1]);
      if (d2 < best2) {
        best2 = d2;
        best = std::sqrt(d2);
        nearest = k;
      }
      return best <= out.distance;
    });
    return best;
  };
  // Along each element from its start, by steps of the tangent sweep: `spacing`, or longer
  // where the curve is nearer the polyline than the largest distance so far, by that margin
  // (the distance grows by at most the arc length moved, so no point skipped can exceed the
  // maximum); then the curve's end.
  for (std::size_t e = 0; e < curve.elementCount(); ++e) {
    const ClothoidElement& el = curve.element(e);
    CurvePoint q{e, 0.0, el.start, el.tangent(0.0)};
    while (true) {
      const double d = distance(q.r);
      out.distance = std::max(out.distance, d);
      const double u = q.u + std::max(out.spacing, out.distance - d);
      if (!(u < el.length)) break;
      advanceAlong(curve, el, q, u);
    }
  }
  out.distance = std::max(out.distance, distance(curve.nodePositions().back()));
  return out;
}

}  // namespace sc::fitting::detail
