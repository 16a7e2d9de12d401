// Static obstacles (obstacle.h).
#include "superclothoid/geometry/obstacle.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace sc::geometry {

Obstacle Obstacle::ground(double y, double friction, Vec2 normal) {
  return halfPlane(Vec2(0.0, y), normal, friction);
}

Obstacle Obstacle::halfPlane(const Vec2& point, const Vec2& normal, double friction) {
  Obstacle o;
  o.kind = Kind::HalfPlane;
  o.a = point;
  o.normal = normal.norm() > 0.0 ? Vec2(normal.normalized()) : normal;
  o.friction = friction;
  return o;
}

Obstacle Obstacle::segment(const Vec2& a, const Vec2& b, double friction) {
  Obstacle o;
  o.kind = Kind::Segment;
  o.a = a;
  o.b = b;
  o.friction = friction;
  return o;
}

Obstacle Obstacle::circle(const Vec2& center, double radius, double friction) {
  Obstacle o;
  o.kind = Kind::Circle;
  o.a = center;
  o.radius = radius;
  o.friction = friction;
  return o;
}

Obstacle Obstacle::polygon(std::vector<Vec2> points, double friction) {
  if (points.size() >= 2 && points.back() == points.front()) points.pop_back();
  Obstacle o;
  o.kind = Kind::Polygon;
  o.points = std::move(points);
  if (!o.points.empty()) o.a = o.points.front();
  o.friction = friction;
  return o;
}

namespace {

// Whether the edge a-b straddles the horizontal line through p (half-open, so a vertex on the
// line counts once) and crosses it to the right of p: one step of the even-odd count.
bool crossesRightOf(const Vec2& a, const Vec2& b, const Vec2& p) {
  return (a.y() > p.y()) != (b.y() > p.y()) &&
         p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
}

}  // namespace

bool insidePolygon(const std::vector<Vec2>& poly, const Vec2& p) {
  bool inside = false;
  const std::size_t n = poly.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++)
    if (crossesRightOf(poly[i], poly[j], p)) inside = !inside;
  return inside;
}

std::string polygonProblem(const std::vector<Vec2>& points) {
  if (points.size() < 3) return "a polygon needs at least 3 points";
  for (const Vec2& q : points)
    if (!q.allFinite()) return "a polygon point is not finite";
  // Some point off the line through the first point and the farthest from it.
  std::size_t far = 0;
  for (std::size_t k = 1; k < points.size(); ++k)
    if ((points[k] - points[0]).squaredNorm() > (points[far] - points[0]).squaredNorm()) far = k;
  const Vec2 axis = points[far] - points[0];
  double off = 0.0;
  for (const Vec2& q : points) {
    const Vec2 d = q - points[0];
    off = std::max(off, std::abs(axis.x() * d.y() - axis.y() * d.x()));
  }
  if (!(off > 1e-12 * axis.squaredNorm()))
    return "the polygon has no area (its points are on a line)";
  return "";
}

namespace {

// The signed distance of p to a polygon (negative inside, even-odd) and the unit normal
// towards free space; one pass over the edges finds the nearest point and the crossing count.
double polygonGap(const std::vector<Vec2>& poly, const Vec2& p, Vec2* normal) {
  const std::size_t n = poly.size();
  if (n == 0) {
    if (normal) *normal = Vec2(0.0, 1.0);
    return std::numeric_limits<double>::infinity();
  }
  double best2 = std::numeric_limits<double>::infinity();
  Vec2 nearest = poly.front();
  std::size_t bestEdge = 0;
  bool inside = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = poly[j];
    const Vec2& b = poly[i];
    const Vec2 ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const Vec2 c = a + t * ab;
    const double d2 = (p - c).squaredNorm();
    if (d2 < best2) best2 = d2, nearest = c, bestEdge = j;
    if (crossesRightOf(a, b, p)) inside = !inside;
  }
  const double d = std::sqrt(best2);
  if (normal) {
    const Vec2& a = poly[bestEdge];
    const Vec2& b = poly[(bestEdge + 1) % n];
    const double scale = std::max((b - a).norm(), 1e-300);
    if (d > 1e-12 * scale) {
      *normal = (inside ? Vec2(nearest - p) : Vec2(p - nearest)) / d;
    } else {
      // On the outline: the edge's normal, turned to the side that is not solid there.
      Vec2 side = perp(Vec2(b - a)).normalized();
      if (!side.allFinite()) side = Vec2(0.0, 1.0);
      if (insidePolygon(poly, nearest + 1e-6 * scale * side)) side = -side;
      *normal = side;
    }
  }
  return inside ? -d : d;
}

// Whether every point strictly between lo and hi (indices modulo the outline's size) is within
// `tolerance` of the chord pts[lo]-pts[hi].
bool chordHolds(const std::vector<Vec2>& pts, std::size_t lo, std::size_t hi, double tolerance) {
  const std::size_t n = pts.size();
  const Vec2& a = pts[lo % n];
  const Vec2 ab = pts[hi % n] - a;
  const double len2 = ab.squaredNorm();
  for (std::size_t k = lo + 1; k < hi; ++k) {
    const Vec2& q = pts[k % n];
    const double t = len2 > 0.0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    if ((q - (a + t * ab)).squaredNorm() > tolerance * tolerance) return false;
  }
  return true;
}

}  // namespace

std::vector<Vec2> simplifyClosedOutline(const std::vector<Vec2>& outline, double tolerance) {
  std::vector<Vec2> pts = outline;
  if (pts.size() >= 2 && pts.back() == pts.front()) pts.pop_back();
  const std::size_t n = pts.size();
  if (n < 4) return pts;
  // Greedy: from each kept point, the farthest point whose chord keeps every point between
  // within the tolerance (found by doubling, then bisection on the first failure), around
  // the loop back to point 0 (index n). A circle comes out with chords of nearly the longest
  // length the tolerance allows, sqrt(8 tolerance r) (Douglas-Peucker's splits gave 1.6 times
  // as many).
  std::vector<Vec2> out;
  std::size_t i = 0;
  while (i < n) {
    out.push_back(pts[i]);
    std::size_t good = i + 1, step = 1;
    while (good + step <= n && chordHolds(pts, i, good + step, tolerance)) {
      good += step;
      step *= 2;
    }
    std::size_t bad = std::min(good + step, n + 1);  // fails, or past the end
    while (bad > good + 1) {
      const std::size_t mid = good + (bad - good) / 2;
      if (chordHolds(pts, i, mid, tolerance)) {
        good = mid;
      } else {
        bad = mid;
      }
    }
    i = good;
  }
  return out;
}

double obstacleGap(const Obstacle& o, const Vec2& p, Vec2* normal) {
  switch (o.kind) {
    case Obstacle::Kind::HalfPlane:
      if (normal) *normal = o.normal;
      return o.normal.dot(p - o.a);
    case Obstacle::Kind::Segment: {
      const Vec2 ab = o.b - o.a;
      const double t = std::clamp((p - o.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      const Vec2 d = p - (o.a + t * ab);
      const double g = d.norm();
      if (normal) *normal = g > 1e-15 ? Vec2(d / g) : Vec2(perp(ab).normalized());
      return g;
    }
    case Obstacle::Kind::Circle: {
      const Vec2 d = p - o.a;
      const double g = d.norm();
      if (normal) *normal = g > 1e-15 ? Vec2(d / g) : Vec2(0.0, 1.0);
      return g - o.radius;
    }
    case Obstacle::Kind::Polygon: return polygonGap(o.points, p, normal);
  }
  return 0.0;
}

}  // namespace sc::geometry
