// Roles and connectivity of a drawing (drawing.h states the rule; docs/DESIGN.md, 9.2).
#include "superclothoid/pipeline/drawing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace sc::pipeline {
using namespace sc::geometry;
using namespace sc::fitting;
namespace {

constexpr double kTouchPx = 3.0;  // the "within max(3 px, the stroke width)"

double strokeWidthOf(const SketchStroke& s) {
  return s.paint.hasStroke() ? s.paint.strokeWidth : s.width.value_or(0.0);
}

// Tolerance for "touches" between a and b: max(3 px, the wider stroke).
double touchTolerance(const SketchStroke& a, const SketchStroke& b) {
  return std::max({kTouchPx, strokeWidthOf(a), strokeWidthOf(b)});
}

// Closed (Z, a polygon, a circle), filled, or drawn so that its ends meet (within the touch
// tolerance: a petal drawn as one curve out and back) and not a mere dot.
}  // namespace

bool isShape(const SketchStroke& s) {
  if (s.closed || s.paint.hasFill()) return true;
  if (s.points.size() < 3) return false;
  const double tol = std::max(kTouchPx, strokeWidthOf(s));
  double extent = 0.0;
  for (const Vec2& p : s.points) extent = std::max(extent, (p - s.points.front()).norm());
  return (s.points.back() - s.points.front()).norm() <= tol && extent > 2.0 * tol;
}

namespace {

struct Box {
  Vec2 min{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  Vec2 max{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  void add(const Vec2& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  bool near(const Box& o, double tol) const {
    return min.x() <= o.max.x() + tol && o.min.x() <= max.x() + tol && min.y() <= o.max.y() + tol &&
           o.min.y() <= max.y() + tol;
  }
};

Box boxOf(const std::vector<Vec2>& pts) {
  Box b;
  for (const Vec2& p : pts) b.add(p);
  return b;
}

double segmentDistance(const Vec2& p, const Vec2& a, const Vec2& b, double* t = nullptr) {
  const Vec2 d = b - a;
  const double len2 = d.squaredNorm();
  const double u = len2 > 0.0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  if (t) *t = u;
  return (a + u * d - p).norm();
}

// Even-odd point-in-polygon (the polygon closed implicitly).
bool inside(const std::vector<Vec2>& poly, const Vec2& p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

// Distance from p to the element: 0 inside a shape's outline.
double distanceToElement(const SketchStroke& e, const Vec2& p) {
  if (isShape(e) && e.points.size() >= 3 && inside(e.points, p)) return 0.0;
  return nearestOnPolyline(e.points, p).distance;
}

// Smallest distance between two elements (0 when they cross or one holds a point of the
// other inside its outline). Polylines are compared vertex to segment both ways, which is
// exact for segments that do not cross; crossing is caught by the inside test or by a vertex
// within the flattening spacing (the reader's points are <= a few px apart).
double elementDistance(const SketchStroke& a, const SketchStroke& b) {
  double best = std::numeric_limits<double>::infinity();
  for (const Vec2& p : a.points) best = std::min(best, distanceToElement(b, p));
  for (const Vec2& p : b.points) best = std::min(best, distanceToElement(a, p));
  return best;
}

struct UnionFind {
  std::vector<std::size_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  std::size_t find(std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void unite(std::size_t a, std::size_t b) { parent[find(a)] = find(b); }
};

// A nearly level open stroke across half the page in its lower half: a drawn ground.
bool isDrawnGround(const SketchStroke& s, const Sketch& sketch) {
  if (sketch.width <= 0.0 || sketch.height <= 0.0 || s.points.size() < 2) return false;
  const Box b = boxOf(s.points);
  return b.max.x() - b.min.x() >= 0.5 * sketch.width &&
         b.max.y() - b.min.y() <= 0.05 * sketch.height && b.min.y() >= 0.5 * sketch.height;
}

std::string label(const SketchStroke& s) { return "'" + s.name + "'"; }

}  // namespace

std::optional<Role> parseRole(const std::string& name) {
  if (name == "rod") return Role::Rod;
  if (name == "attached") return Role::Attached;
  if (name == "static") return Role::Static;
  if (name == "loop") return Role::Loop;
  if (name == "hidden") return Role::Hidden;
  return std::nullopt;
}

const char* roleName(Role role) {
  switch (role) {
    case Role::Rod: return "rod";
    case Role::Attached: return "attached";
    case Role::Static: return "static";
    case Role::Loop: return "loop";
    case Role::Hidden: return "hidden";
  }
  return "?";
}

PolylinePoint nearestOnPolyline(const std::vector<Vec2>& polyline, const Vec2& p) {
  PolylinePoint best;
  best.distance = std::numeric_limits<double>::infinity();
  if (polyline.empty()) return best;
  if (polyline.size() == 1) return {(polyline[0] - p).norm(), 0.0, polyline[0]};
  double s = 0.0;
  for (std::size_t i = 0; i + 1 < polyline.size(); ++i) {
    double t = 0.0;
    const double d = segmentDistance(p, polyline[i], polyline[i + 1], &t);
    const double len = (polyline[i + 1] - polyline[i]).norm();
    if (d < best.distance)
      best = {d, s + t * len, polyline[i] + t * (polyline[i + 1] - polyline[i])};
    s += len;
  }
  return best;
}

DrawingPlan planDrawing(const Sketch& sketch, const RoleOverrides& overrides) {
  const std::size_t n = sketch.strokes.size();
  DrawingPlan plan;
  plan.strokes.resize(n);
  std::vector<Box> boxes(n);
  for (std::size_t i = 0; i < n; ++i) boxes[i] = boxOf(sketch.strokes[i].points);

  // 1-2. Roles: explicit, else from the element's form.
  for (std::size_t i = 0; i < n; ++i) {
    const SketchStroke& s = sketch.strokes[i];
    ElementPlan& e = plan.strokes[i];
    if (const auto it = overrides.find(i); it != overrides.end()) {
      e.role = it->second;
      e.explicitRole = true;
    } else if (s.role) {
      e.role = parseRole(*s.role).value_or(Role::Static);
      e.explicitRole = true;
    } else if (isShape(s)) {
      e.role = Role::Attached;  // provisional: step 4 decides static or riding
    } else if (isDrawnGround(s, sketch)) {
      e.role = Role::Static;
      e.ground = true;
      e.reason = "static: a drawn ground";
    } else {
      e.role = Role::Rod;
    }
  }
  // 2b. An open stroke drawn entirely inside a shape's outline is a detail of that shape (a
  // mouth, an eyebrow): it goes with it.
  std::vector<std::optional<std::size_t>> detailOf(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (plan.strokes[i].role != Role::Rod || plan.strokes[i].explicitRole) continue;
    for (std::size_t k = 0; k < n && !detailOf[i]; ++k) {
      const SketchStroke& shape = sketch.strokes[k];
      if (k == i || !isShape(shape) || shape.points.size() < 3 ||
          shape.origin.layer != sketch.strokes[i].origin.layer || !boxes[k].near(boxes[i], 0.0))
        continue;
      const auto& pts = sketch.strokes[i].points;
      if (std::all_of(pts.begin(), pts.end(),
                      [&](const Vec2& p) { return inside(shape.points, p); })) {
        detailOf[i] = k;
        plan.strokes[i].role = Role::Attached;
      }
    }
  }
  auto isRod = [&](std::size_t i) { return plan.strokes[i].role == Role::Rod; };
  auto isClusterRole = [&](std::size_t i) {
    const Role r = plan.strokes[i].role;
    return r == Role::Attached || r == Role::Static;
  };
  auto touches = [&](std::size_t a, std::size_t b) {
    const double tol = touchTolerance(sketch.strokes[a], sketch.strokes[b]);
    return boxes[a].near(boxes[b], tol) &&
           elementDistance(sketch.strokes[a], sketch.strokes[b]) <= tol;
  };

  // 3. Clusters of touching shapes (static strokes such as a drawn ground are clusters too:
  // they hold what touches them).
  UnionFind uf(n);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b)
      if (isClusterRole(a) && isClusterRole(b) && isShape(sketch.strokes[a]) &&
          isShape(sketch.strokes[b]) && touches(a, b))
        uf.unite(a, b);
  for (std::size_t i = 0; i < n; ++i)
    if (detailOf[i]) uf.unite(i, *detailOf[i]);
  std::map<std::size_t, int> clusterOfRoot;
  for (std::size_t i = 0; i < n; ++i) {
    if (!isClusterRole(i)) continue;
    const auto [it, added] =
        clusterOfRoot.emplace(uf.find(i), static_cast<int>(plan.clusters.size()));
    if (added) plan.clusters.push_back({});
    plan.clusters[it->second].strokes.push_back(i);
    plan.strokes[i].cluster = it->second;
  }

  // Which rod ends touch which cluster, and which clusters touch the page's bottom edge.
  auto endPoint = [&](std::size_t rod, bool last) {
    const auto& p = sketch.strokes[rod].points;
    return last ? p.back() : p.front();
  };
  // The member of cluster c that the rod's end touches, if any.
  auto endTouch = [&](std::size_t rod, bool last, int c) -> std::optional<std::size_t> {
    const Vec2 p = endPoint(rod, last);
    for (std::size_t m : plan.clusters[c].strokes) {
      const double tol = touchTolerance(sketch.strokes[rod], sketch.strokes[m]);
      if (distanceToElement(sketch.strokes[m], p) <= tol) return m;
    }
    return std::nullopt;
  };
  auto endTouchesCluster = [&](std::size_t rod, bool last, int c) {
    return endTouch(rod, last, c).has_value();
  };
  auto onBottom = [&](const Vec2& p, double tol) {
    return sketch.height > 0.0 && p.y() >= sketch.height - tol;
  };

  // 4. Static clusters.
  for (ClusterPlan& c : plan.clusters) {
    const int ci = static_cast<int>(&c - plan.clusters.data());
    bool fixed = false;
    for (std::size_t m : c.strokes) {
      const ElementPlan& e = plan.strokes[m];
      if (e.role == Role::Static) fixed = true;
      for (const Vec2& p : sketch.strokes[m].points)
        if (onBottom(p, std::max(kTouchPx, strokeWidthOf(sketch.strokes[m])))) fixed = true;
    }
    if (!fixed && std::all_of(c.strokes.begin(), c.strokes.end(), [&](std::size_t m) {
          return plan.strokes[m].explicitRole && plan.strokes[m].role == Role::Attached;
        })) {
      c.isStatic = false;  // attached by request: rides on the nearest rod
      continue;
    }
    int endTouches = 0, bodyTouches = 0;
    for (std::size_t r = 0; r < n; ++r) {
      if (!isRod(r)) continue;
      const bool end = endTouchesCluster(r, false, ci) || endTouchesCluster(r, true, ci);
      bool body = end;
      if (!body)
        for (std::size_t m : c.strokes) body = body || touches(r, m);
      endTouches += end;
      bodyTouches += body;
    }
    c.isStatic = fixed || endTouches >= 2 || bodyTouches == 0;
  }
  for (ClusterPlan& c : plan.clusters)
    for (std::size_t m : c.strokes) {
      ElementPlan& e = plan.strokes[m];
      if (!e.explicitRole || e.role == Role::Attached)
        e.role = c.isStatic ? Role::Static : Role::Attached;
    }

  // 5. Support flows from what is fixed. Candidate holders of each unheld rod end, best first:
  // a static cluster, the page's bottom edge or a drawn ground, a held rod.
  std::vector<bool> held(n, false);
  struct Candidate {
    int rank = 99;  // 0 static shape, 1 page bottom / ground, 2 rod
    bool last = false;
    Holder holder = Holder::Nothing;
    std::size_t parent = 0;
    double y = 0.0;  // px, the end's height on the page (larger is lower)
  };
  // Between two ends held alike: by shapes at both ends, the end the stroke was drawn from
  // (hair, legs and whiskers are drawn from their roots outwards); on the ground or on rods,
  // the lower end.
  auto better = [](const Candidate& a, const Candidate& b) {
    if (a.rank != b.rank) return a.rank < b.rank;
    return a.rank == 0 ? !a.last : a.y > b.y;
  };
  auto candidateFor = [&](std::size_t r) {
    Candidate best;
    for (const bool last : {false, true}) {
      const Vec2 p = endPoint(r, last);
      const double tol = std::max(kTouchPx, strokeWidthOf(sketch.strokes[r]));
      Candidate c;
      c.last = last;
      c.y = p.y();
      for (std::size_t k = 0; k < plan.clusters.size() && c.rank > 0; ++k)
        if (const auto member =
                plan.clusters[k].isStatic ? endTouch(r, last, static_cast<int>(k)) : std::nullopt) {
          const bool ground =
              std::any_of(plan.clusters[k].strokes.begin(), plan.clusters[k].strokes.end(),
                          [&](std::size_t m) { return plan.strokes[m].ground; });
          c = {ground ? 1 : 0, last, ground ? Holder::Ground : Holder::Shape, *member, p.y()};
        }
      if (c.rank > 1 && onBottom(p, tol)) c = {1, last, Holder::PageBottom, 0, p.y()};
      if (c.rank > 2)
        for (std::size_t q = 0; q < n; ++q)
          if (q != r && held[q] && isRod(q) && boxes[q].near(boxes[r], tol) &&
              nearestOnPolyline(sketch.strokes[q].points, p).distance <=
                  touchTolerance(sketch.strokes[r], sketch.strokes[q])) {
            c = {2, last, Holder::Rod, q, p.y()};
            break;
          }
      if (c.rank < 99 && better(c, best)) best = c;
    }
    return best;
  };
  auto hold = [&](std::size_t r, const Candidate& c, const std::string& why) {
    ElementPlan& e = plan.strokes[r];
    e.rootIsLast = c.last;
    e.holder = c.holder;
    e.parent = c.parent;
    e.joint = endPoint(r, c.last);
    e.reason = why;
    held[r] = true;
    plan.rodOrder.push_back(r);
  };
  for (std::size_t i = 0; i < n; ++i)
    if (plan.strokes[i].role == Role::Loop) {  // loops are free: nothing holds them
      held[i] = true;
      plan.strokes[i].reason = "loop: a closed rod, free";
      plan.rodOrder.push_back(i);
    }
  for (;;) {
    bool progress = true;
    while (progress) {
      progress = false;
      for (std::size_t r = 0; r < n; ++r) {
        if (!isRod(r) || held[r]) continue;
        const Candidate c = candidateFor(r);
        if (c.holder == Holder::Nothing) continue;
        const std::string end = c.last ? "last" : "first";
        std::string why;
        switch (c.holder) {
          case Holder::Shape:
            why = "held at its " + end + " point by " + label(sketch.strokes[c.parent]);
            break;
          case Holder::Ground:
            why = "held at its " + end + " point by the drawn ground " +
                  label(sketch.strokes[c.parent]);
            break;
          case Holder::PageBottom:
            why = "held at its " + end + " point by the page's bottom edge";
            break;
          case Holder::Rod:
            why = "joined at its " + end + " point to " + label(sketch.strokes[c.parent]) +
                  " at the drawn angle";
            break;
          case Holder::Nothing: break;
        }
        hold(r, c, why);
        progress = true;
      }
    }
    // Free-standing: the unheld rod with the lowest end, held at that end.
    std::optional<std::size_t> lowest;
    double lowestY = -std::numeric_limits<double>::infinity();
    for (std::size_t r = 0; r < n; ++r) {
      if (!isRod(r) || held[r] || sketch.strokes[r].points.empty()) continue;
      const double y = std::max(endPoint(r, false).y(), endPoint(r, true).y());
      if (y > lowestY) lowestY = y, lowest = r;
    }
    if (!lowest) break;
    Candidate c;
    c.holder = Holder::Nothing;
    if (!sketch.images.empty()) {
      // Traced over a photo (docs/DESIGN.md 9): whiskers, tails and stems are traced from the root.
      c.last = false;
      hold(*lowest, c, "traced over the photo: held where the tracing starts (its first point)");
      continue;
    }
    c.last = endPoint(*lowest, true).y() > endPoint(*lowest, false).y();
    hold(*lowest, c,
         std::string("free-standing (touches nothing that holds it): held at its lower (") +
             (c.last ? "last" : "first") + ") point");
  }

  // 6. Riding clusters: on the nearest held rod, the latest held among equally near ones.
  for (ClusterPlan& c : plan.clusters) {
    if (c.isStatic) continue;
    std::vector<std::pair<std::size_t, double>> near;  // (rod, distance), in held order
    // A rod whose bounding box lies farther than the best distance so far (plus the widest
    // touch tolerance) cannot be among the nearest: the exact distance is skipped for it.
    Box clusterBox;
    for (std::size_t m : c.strokes)
      for (const Vec2& p : sketch.strokes[m].points) clusterBox.add(p);
    double best = std::numeric_limits<double>::infinity();
    for (const std::size_t r : plan.rodOrder) {
      if (plan.strokes[r].role != Role::Rod) continue;
      const double slack = std::max(kTouchPx, strokeWidthOf(sketch.strokes[r]));
      if (std::isfinite(best) && !boxes[r].near(clusterBox, best + slack)) continue;
      double d = std::numeric_limits<double>::infinity();
      for (std::size_t m : c.strokes)
        d = std::min(d, elementDistance(sketch.strokes[r], sketch.strokes[m]));
      near.emplace_back(r, d);
      best = std::min(best, d);
    }
    for (const auto& [r, d] : near)  // equally near: within the touch tolerance of the best
      if (d <= best + std::max(kTouchPx, strokeWidthOf(sketch.strokes[r]))) c.carrier = r;
    if (!c.carrier) {
      c.isStatic = true;  // no rod in the drawing: nothing can carry it
      for (std::size_t m : c.strokes) plan.strokes[m].role = Role::Static;
      continue;
    }
    // The carrier's point nearest to the cluster.
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t m : c.strokes)
      for (const Vec2& p : sketch.strokes[m].points) {
        const PolylinePoint q = nearestOnPolyline(sketch.strokes[*c.carrier].points, p);
        if (q.distance < nearest) nearest = q.distance, c.attachPoint = q.point;
      }
    for (std::size_t m : c.strokes)
      plan.strokes[m].reason = "rides on " + label(sketch.strokes[*c.carrier]);
  }
  for (ClusterPlan& c : plan.clusters)
    if (c.isStatic)
      for (std::size_t m : c.strokes)
        if (plan.strokes[m].reason.empty())
          plan.strokes[m].reason = plan.strokes[m].explicitRole ? "static (as asked)" : "static";
  return plan;
}

}  // namespace sc::pipeline
