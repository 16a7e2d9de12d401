#pragma once
// Foot projection: the nearest point of a curve to a given point (its foot), by Newton on
// f(s) = t(s) . (r(s) - P) = 0 from a starting abscissa, with the Newton moves taken by the
// Gauss rules of the tangent sweep (tangent_sweep.h) inside an element and across a node, so
// that a warm foot converges without a Fresnel evaluation.

#include <vector>

#include "superclothoid/geometry/curve.h"
#include "tangent_sweep.h"

namespace sc::fitting::detail {
using namespace sc::geometry;

// A point of the curve: element, local abscissa, position and unit tangent.
struct CurvePoint {
  std::size_t element = 0;
  double u = 0.0;
  Vec2 r{0, 0};
  Vec2 t{1, 0};
  bool clamped = false;  // at an end of the curve because the projection was clamped there
  double s(const AngleBasisCurve& c) const { return c.nodeAbscissae()[element] + u; }
};

// The curve point at abscissa s (clamped to [0, L]), evaluated exactly.
CurvePoint pointAt(const AngleBasisCurve& curve, double s);

// The Newton iteration ends once the foot's remaining error, bounded by Newton's quadratic
// term step^2 |f'' / 2 f'| <= step^2 (|kappa| + |kappa'| (|d| + |step|)) (d = r - P; the
// bound holds near the curve, |kappa d| < 1/2, the rest is clamped), is below kConvergedStep
// of the length: the signed distance is stationary at the foot (its error is
// error^2 |kappa| / 2, ~1e-10 here), and so one step usually suffices inside a solve.
constexpr double kConvergedStep = 1e-5;

// Foot of p on the curve by at most `iterations` Newton steps from s, clamped to [0, L]. A
// polyline's foot is exact: the nearest point on the segment of s and its neighbours.
CurvePoint projectFoot(const AngleBasisCurve& curve, const Vec2& p, double s, int iterations);

// The Newton iteration of projectFoot from the curve point q (element, u, r and t known).
// With `part` (the tangent moments of q's element up to q), they are kept up to date; `full`
// (the moments of every element) lets a foot move back across a node without recomputing.
// A foot that had to be evaluated afresh elsewhere leaves `part` to be recomputed: then
// *partStale is set if given (the moments are needed only if the step is accepted, and the
// feet of a wild trial curve jump around elements that turn by thousands of radians), else
// `part` is recomputed here.
CurvePoint refineFoot(const AngleBasisCurve& curve, const Vec2& p, CurvePoint q, int iterations,
                      Moments* part = nullptr, const std::vector<Moments>* full = nullptr,
                      bool* partStale = nullptr);

// Moves q by delta along its own element by one Gauss rule from q (the tangent rotated by the
// angle increments, no libm call), when the move stays inside the element and is short (its
// tau at most kMaxTauPerInterval, the rules' bound); false otherwise, q unchanged. `part` (the
// moments of q's element up to q) moves with it when `moments`. The Newton steps of a
// projection are mostly such short moves.
template <bool moments>
bool stepWithin(const ClothoidElement& el, double delta, CurvePoint& q, Moments& part) {
  const double u = q.u + delta;
  if (!(u >= 0.0 && u <= el.length)) return false;
  const IntervalSize size = intervalSize(el, q.u, u);
  if (!gaussFits<5>(size)) return false;
  Moments m;
  tangentInterval<moments>(el, q.u, delta, size, q.t, m);
  q.r += m.t0;
  q.u = u;
  if constexpr (moments) part += m;
  return true;
}

// Moves q by delta into the element after or before its own, through the node between them
// (its position and tangent are the elements' own), when the rest of the move is a short one
// (stepWithin); false otherwise, q unchanged. With `part`, the moments of the new element up
// to the new q replace it; moving back needs the previous element's whole moments `full`.
bool crossNode(const AngleBasisCurve& curve, double delta, CurvePoint& q, Moments* part,
               const std::vector<Moments>* full);

// The feet of points[i] (i = 1 .. n - 2; the ends are left default) projected from the
// abscissae s[i]: the starting curve points by one sweep along the curve where s increases
// (one Gauss interval per point instead of a Fresnel evaluation), then Newton.
std::vector<CurvePoint> projectFeet(const AngleBasisCurve& curve, const std::vector<Vec2>& points,
                                    const std::vector<double>& s, int iterations);

// Distance of every point to the curve: to its global nearest point (Newton from the previous
// point's foot, then from every chunk of the curve, 1/256 of its length, whose covering disc
// comes nearer), for the reported errors.
std::vector<double> pointDistances(const AngleBasisCurve& curve, const std::vector<Vec2>& points);

// The largest distance from the curve to the polyline `points` (to its segments), over samples
// of the curve at most `spacing` apart in arc length (widened to a 20000th of the length), and
// farther apart only where the distance is below the maximum by more than the gap. The
// supremum over the whole curve is within spacing / 2 above it (the distance to a set is
// 1-Lipschitz). With pointDistances it is the other half of the Hausdorff distance between the
// fit and its input: a curve that passes every input point can still bulge between two of them.
struct CurveToPolyline {
  double distance = 0.0;
  double spacing = 0.0;  // the samples' largest spacing where the bound is tight
};
CurveToPolyline curveToPolylineDistance(const AngleBasisCurve& curve,
                                        const std::vector<Vec2>& points, double spacing);

}  // namespace sc::fitting::detail
