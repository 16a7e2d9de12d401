#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

#include "superclothoid/geometry/angles.h"
#include "superclothoid/geometry/bezier.h"
#include "superclothoid/render/chart.h"
#include "superclothoid/render/frame_renderer.h"

namespace sc::render {
using namespace sc::geometry;
namespace {

using StyleMap = std::map<std::string, StyleValue>;

Rgba styleColor(const StyleMap& style, const char* key, Rgba fallback) {
  auto it = style.find(key);
  if (it == style.end() || !std::holds_alternative<std::string>(it->second)) return fallback;
  return parseColor(std::get<std::string>(it->second)).value_or(fallback);
}

double styleNumber(const StyleMap& style, const char* key, double fallback) {
  auto it = style.find(key);
  return it != style.end() && std::holds_alternative<double>(it->second)
             ? std::get<double>(it->second)
             : fallback;
}

// Sutherland-Hodgman: the part of `poly` where (x - p) . n <= 0.
std::vector<Vec2> clipInside(const std::vector<Vec2>& poly, const Vec2& p, const Vec2& n) {
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[(i + 1) % poly.size()];
    const double da = (a - p).dot(n), db = (b - p).dot(n);
    if (da <= 0.0) out.push_back(a);
    if ((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0))
      out.push_back(a + (b - a) * (da / (da - db)));
  }
  return out;
}

const RodStyle* findStyle(const TrajectoryScene& scene, const RodState& rod, std::size_t index) {
  for (const RodStyle& s : scene.rods)
    if (!rod.name.empty() && s.name == rod.name) return &s;
  return index < scene.rods.size() ? &scene.rods[index] : nullptr;
}

// Curvature (1/px) at the samples of a polyline, from turning angles.
std::vector<double> discreteCurvature(const std::vector<Vec2>& p) {
  std::vector<double> k(p.size(), 0.0);
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    const Vec2 a = p[i] - p[i - 1], b = p[i + 1] - p[i];
    const double turn = turnAngle(a, b);
    const double ds = 0.5 * (a.norm() + b.norm());
    k[i] = ds > 0.0 ? turn / ds : 0.0;
  }
  if (p.size() > 2) {
    k.front() = k[1];
    k.back() = k[p.size() - 2];
  }
  return k;
}

// A colour of a paint with its alpha: opacity (the paint's colours are checked when read).
Rgba paintColor(const std::string& hex, double alpha) {
  Rgba c = parseColor(hex).value_or(Rgba{});
  c.a *= std::clamp(alpha, 0.0, 1.0);
  return c;
}

const RodState* findRod(const TrajectoryFrame& frame, const std::string& name) {
  for (const RodState& r : frame.rods)
    if (r.name == name) return &r;
  return nullptr;
}

const RodStyle* findStyleByName(const TrajectoryScene& scene, const std::string& name) {
  for (const RodStyle& s : scene.rods)
    if (s.name == name) return &s;
  return nullptr;
}

// The rod's point (world metres) and tangent angle at abscissa s: from the exact curve when
// the frame has it, else interpolated between the samples (uniform in arc length over the
// rod's length, or over the polyline's when the length is unknown), the angle between the
// central-difference tangents of the two neighbouring samples.
std::pair<Vec2, double> rodFrameAt(const RodState& rod, const RodStyle* style, double s) {
  if (rod.curve) {
    const double t = std::clamp(s, 0.0, rod.curve->length());
    return {rod.curve->position(t), rod.curve->angle(t)};
  }
  const std::vector<Vec2>& p = rod.points;
  const std::size_t K = p.size();
  if (K < 2) return {K ? p[0] : Vec2(0.0, 0.0), 0.0};
  double L = style && style->length > 0.0 ? style->length : 0.0;
  if (L <= 0.0)
    for (std::size_t i = 1; i < K; ++i) L += (p[i] - p[i - 1]).norm();
  const double u = L > 0.0 ? std::clamp(s / L, 0.0, 1.0) * static_cast<double>(K - 1) : 0.0;
  const std::size_t k = std::min(static_cast<std::size_t>(u), K - 2);
  const double f = u - static_cast<double>(k);
  auto tangentAngle = [&](std::size_t i) {
    const Vec2 d = p[std::min(i + 1, K - 1)] - p[i > 0 ? i - 1 : 0];
    return std::atan2(d.y(), d.x());
  };
  const double a0 = tangentAngle(k);
  const double a1 = a0 + wrapAngle(tangentAngle(k + 1) - a0);
  return {p[k] + f * (p[k + 1] - p[k]), a0 + f * (a1 - a0)};
}

}  // namespace

std::optional<Rgba> parseColor(const std::string& text) {
  if ((text.size() != 7 && text.size() != 9) || text[0] != '#') return std::nullopt;
  auto hex = [&](std::size_t i) -> int {
    auto digit = [](char c) -> int {
      if (c >= '0' && c <= '9') return c - '0';
      if (c >= 'a' && c <= 'f') return c - 'a' + 10;
      if (c >= 'A' && c <= 'F') return c - 'A' + 10;
      return -1;
    };
    const int hi = digit(text[i]), lo = digit(text[i + 1]);
    return hi < 0 || lo < 0 ? -1 : hi * 16 + lo;
  };
  Rgba c;
  const int r = hex(1), g = hex(3), b = hex(5), a = text.size() == 9 ? hex(7) : 255;
  if (r < 0 || g < 0 || b < 0 || a < 0) return std::nullopt;
  c.r = r / 255.0;
  c.g = g / 255.0;
  c.b = b / 255.0;
  c.a = a / 255.0;
  return c;
}

std::vector<CubicBezier> catmullRomBeziers(const std::vector<Vec2>& p, bool closed) {
  std::vector<CubicBezier> out;
  const std::size_t n = p.size();
  if (n < 2) return out;
  const bool periodic = closed && n >= 4 && (p.front() - p.back()).norm() <= 1e-9;
  auto at = [&](long i) -> Vec2 {
    if (periodic && i < 0) return p[n - 2];
    if (periodic && i >= static_cast<long>(n)) return p[1];
    if (i < 0) return 2.0 * p[0] - p[1];
    if (i >= static_cast<long>(n)) return 2.0 * p[n - 1] - p[n - 2];
    return p[static_cast<std::size_t>(i)];
  };
  for (long i = 0; i + 1 < static_cast<long>(n); ++i) {
    const Vec2 p0 = at(i), p3 = at(i + 1);
    out.push_back({p0, p0 + (p3 - at(i - 1)) / 6.0, p3 - (at(i + 2) - p0) / 6.0, p3});
  }
  return out;
}

std::vector<Vec2> flattenBeziers(const std::vector<CubicBezier>& path, double tolerance) {
  std::vector<Vec2> out;
  for (const CubicBezier& b : path) {
    if (out.empty() || (out.back() - b.p0).norm() > 1e-9) out.push_back(b.p0);
    // Subdivision count from the second differences: the chord error of a cubic split into
    // n pieces is <= (3/4) max|P''| / (8 n^2) ... with max|B''| <= 6 max|p_i - 2 p_i+1 + p_i+2|.
    const double dd =
        std::max((b.p0 - 2.0 * b.p1 + b.p2).norm(), (b.p1 - 2.0 * b.p2 + b.p3).norm());
    const int n =
        std::clamp(static_cast<int>(std::ceil(std::sqrt(6.0 * dd / (8.0 * tolerance)))), 1, 256);
    for (int i = 1; i <= n; ++i) out.push_back(b.at(static_cast<double>(i) / n));
  }
  return out;
}

CanvasMapping canvasMapping(const Trajectory& trajectory, const RenderOptions& options) {
  const TrajectoryScene& scene = trajectory.scene;
  CanvasMapping m;
  m.scale = scene.pixelsPerMeter;
  double w0 = scene.width, h0 = scene.height;
  if (w0 > 0.0 && h0 > 0.0) {
    m.offset = {0.0, h0};
  } else {
    BoundingBox box;
    bool first = true;
    for (const TrajectoryFrame& f : trajectory.frames)
      for (const RodState& r : f.rods)
        for (const Vec2& p : r.points) {
          if (first) box.min = box.max = p;
          box.extend(p);
          first = false;
        }
    for (const Shape& sh : scene.shapes)  // as drawn (attached shapes move with their rods)
      for (const ShapePath& path : sh.paths)
        for (const Vec2& p : path.points) {
          if (first) box.min = box.max = p;
          box.extend(p);
          first = false;
        }
    const double mg = options.margin;
    w0 = std::max(16.0, std::ceil(box.width() * m.scale + 2.0 * mg));
    h0 = std::max(16.0, std::ceil(box.height() * m.scale + 2.0 * mg));
    m.offset = {mg - box.min.x() * m.scale, mg + box.max.y() * m.scale};
  }
  m.sceneMin = {0.0, 0.0};
  m.sceneMax = {w0, h0};
  m.width = static_cast<int>(std::lround(w0));
  m.height = static_cast<int>(std::lround(h0));
  if (options.width > 0 && options.height > 0) {
    const double s = std::min(options.width / w0, options.height / h0);
    const Vec2 shift((options.width - w0 * s) / 2.0, (options.height - h0 * s) / 2.0);
    m.scale *= s;
    m.offset = m.offset * s + shift;
    m.sceneMin = shift;
    m.sceneMax = shift + Vec2(w0 * s, h0 * s);
    m.width = options.width;
    m.height = options.height;
  }
  return m;
}

FrameDrawing buildFrameDrawing(const Trajectory& trajectory, const TrajectoryFrame& frame,
                               const CanvasMapping& mapping, const RenderOptions& options,
                               std::shared_ptr<const Image> picture) {
  const TrajectoryScene& scene = trajectory.scene;
  const StyleMap& style = scene.style;
  FrameDrawing d;
  d.width = mapping.width;
  d.height = mapping.height;
  const std::uint32_t bg = options.backgroundColor;
  Rgba page{((bg >> 16) & 255) / 255.0, ((bg >> 8) & 255) / 255.0, (bg & 255) / 255.0,
            ((bg >> 24) & 255) / 255.0};
  if (scene.pageColor) page = parseColor(*scene.pageColor).value_or(page);
  d.background = styleColor(style, "background_color", page);
  if (picture) {
    d.picture = std::move(picture);
    d.pictureMin = mapping.sceneMin;
    d.pictureMax = mapping.sceneMax;
  }
  const double W = d.width, H = d.height;
  const std::vector<Vec2> canvas{{0, 0}, {W, 0}, {W, H}, {0, H}};
  const Rgba groundColor = styleColor(style, "ground_color", {0.55, 0.47, 0.38, 1.0});
  const Rgba obstacleColor = styleColor(style, "obstacle_color", {0.45, 0.45, 0.5, 1.0});
  if (scene.groundY) {
    // Solid below y = groundY: in pixels, below the row of the ground line.
    const Vec2 p = mapping.toPixels({0.0, *scene.groundY});
    auto poly = clipInside(canvas, p, {0.0, -1.0});
    if (poly.size() >= 3) {
      d.polygons.push_back(std::move(poly));
      d.polygonColors.push_back(groundColor);
    }
  }
  const double scale = mapping.scale;
  // Polygon obstacles are filled paths (even-odd, as obstacleGap's inside), first in the z
  // order: the convex-only polygon list above would not fill a non-convex outline in GL.
  std::vector<DrawItem> obstacleItems;
  for (const Obstacle& o : scene.obstacles) {
    if (!o.visible) continue;  // a drawn shape made an obstacle: the drawing paints it
    switch (o.kind) {
      case Obstacle::Kind::HalfPlane: {
        // Free space on the normal's side; flip the normal's y for pixels.
        auto poly = clipInside(canvas, mapping.toPixels(o.a), {o.normal.x(), -o.normal.y()});
        if (poly.size() >= 3) {
          d.polygons.push_back(std::move(poly));
          d.polygonColors.push_back(obstacleColor);
        }
        break;
      }
      case Obstacle::Kind::Segment:
        d.segments.push_back({mapping.toPixels(o.a), mapping.toPixels(o.b),
                              styleNumber(style, "segment_width", 4.0), obstacleColor});
        break;
      case Obstacle::Kind::Circle:
        d.discs.push_back({mapping.toPixels(o.a), o.radius * scale, obstacleColor});
        break;
      case Obstacle::Kind::Polygon: {
        PathDrawing pd;
        PathDrawing::Subpath sp;
        sp.closed = true;
        for (const Vec2& q : o.points) sp.points.push_back(mapping.toPixels(q));
        pd.subpaths.push_back(std::move(sp));
        pd.fill = obstacleColor;
        pd.evenOdd = true;
        obstacleItems.push_back({DrawItem::Kind::Path, d.paths.size()});
        d.paths.push_back(std::move(pd));
        break;
      }
    }
  }

  const double defaultWidth = styleNumber(style, "rod_width", options.defaultRodWidth);
  const double tolerance = options.curveTolerance;
  auto rodPath = [&](const RodState& rod) {
    if (rod.curve) return toCubicBeziers(rod.curve->mapped(scale, true, mapping.offset), tolerance);
    std::vector<Vec2> px;
    px.reserve(rod.points.size());
    for (const Vec2& p : rod.points) px.push_back(mapping.toPixels(p));
    // A loop (first sample == last) is smooth across its closure.
    constexpr double kLoopGap = 1e-9;  // m
    return catmullRomBeziers(
        px, !px.empty() && (rod.points.front() - rod.points.back()).norm() <= kLoopGap);
  };

  std::vector<RodDrawing> ghosts;
  for (std::size_t i = 0; i < frame.rods.size(); ++i) {
    const RodState& rod = frame.rods[i];
    const RodStyle* rs = findStyle(scene, rod, i);
    RodDrawing r;
    r.path = rodPath(rod);
    r.color = Chart::paletteColor(i);
    if (rs && rs->color) r.color = parseColor(*rs->color).value_or(r.color);
    r.rootWidth = rs && rs->width ? *rs->width : defaultWidth;
    r.rootWidth *= scale / scene.pixelsPerMeter;  // widths follow a --width/--height zoom
    if (rs && rs->paint) {
      // A rod of a drawing: its paint's stroke (colour, opacity, width, caps, joins) and, when
      // it is a loop, its fill.
      const Paint& paint = *rs->paint;
      r.stroked = paint.hasStroke();
      if (paint.stroke) r.color = paintColor(*paint.stroke, paint.strokeOpacity * paint.opacity);
      r.rootWidth = paint.strokeWidth * scale / scene.pixelsPerMeter;
      r.cap = paint.cap;
      r.join = paint.join;
      r.miterLimit = paint.miterLimit;
      constexpr double kLoopGap = 1e-9;  // m: a rod whose ends meet closer is a loop (as above)
      if (rod.curve || !rod.points.empty()) {
        const Vec2 first = rod.curve ? rod.curve->position(0.0) : rod.points.front();
        const Vec2 last = rod.curve ? rod.curve->position(rod.curve->length()) : rod.points.back();
        r.closed = (first - last).norm() <= kLoopGap;
      }
      if (r.closed && paint.hasFill()) {
        r.fill = paintColor(*paint.fill, paint.fillOpacity * paint.opacity);
        r.evenOdd = paint.evenOdd;
      }
    }
    if (scene.photo && std::any_of(scene.photo->parts.begin(), scene.photo->parts.end(),
                                   [&](const TracedPart& p) { return p.rod == rod.name; })) {
      r.stroked = false;  // a traced part: the photo's ribbon shows it (photo.h)
      r.fill.reset();
    }
    r.tipWidth = r.rootWidth;
    if (options.taper && rs && rs->tipWidth)
      r.tipWidth = *rs->tipWidth * scale / scene.pixelsPerMeter;

    if (options.overlays.ghost) {
      RodDrawing g;
      if (rs && rs->restCurve) {
        g.path = toCubicBeziers(rs->restCurve->mapped(scale, true, mapping.offset), tolerance);
      } else {
        const TrajectoryFrame& f0 = trajectory.frames.front();
        const RodState* first = i < f0.rods.size() ? &f0.rods[i] : nullptr;
        for (const RodState& r0 : f0.rods)
          if (!rod.name.empty() && r0.name == rod.name) first = &r0;
        if (first) g.path = rodPath(*first);
      }
      // Faded by mixing with the background colour (opaque), so overlapping pieces of the
      // stroke (GL join discs) do not darken where a translucent colour would.
      constexpr double kGhostInk = 0.3;
      g.color = {kGhostInk * r.color.r + (1 - kGhostInk) * d.background.r,
                 kGhostInk * r.color.g + (1 - kGhostInk) * d.background.g,
                 kGhostInk * r.color.b + (1 - kGhostInk) * d.background.b, 1.0};
      g.rootWidth = g.tipWidth = std::max(1.0, 0.6 * r.rootWidth);
      g.ghost = true;
      if (!g.path.empty()) ghosts.push_back(std::move(g));
    }

    if (options.overlays.comb) {
      // Hairs along -normal * curvature: length (px) = combScale * kappa (1/px).
      const double combScale = styleNumber(style, "comb_scale", 3000.0);  // px^2
      const Rgba combColor{0.2, 0.2, 0.8, 0.8};
      std::vector<Vec2> pts;
      std::vector<double> kappa;
      if (rod.curve) {
        const AngleBasisCurve c = rod.curve->mapped(scale, true, mapping.offset);
        constexpr int kHairs = 64;
        for (int h = 0; h <= kHairs; ++h) {
          const double s = c.length() * h / kHairs;
          pts.push_back(c.position(s));
          kappa.push_back(c.curvature(s));
        }
        std::vector<Vec2> normals;
        for (int h = 0; h <= kHairs; ++h)
          normals.push_back(perp(c.tangent(c.length() * h / kHairs)));
        for (std::size_t h = 0; h < pts.size(); ++h)
          d.segments.push_back(
              {pts[h], pts[h] - combScale * kappa[h] * normals[h], 1.0, combColor});
      } else {
        for (const Vec2& p : rod.points) pts.push_back(mapping.toPixels(p));
        kappa = discreteCurvature(pts);
        for (std::size_t h = 0; h < pts.size(); ++h) {
          const Vec2 t =
              (pts[std::min(h + 1, pts.size() - 1)] - pts[h > 0 ? h - 1 : 0]).normalized();
          d.segments.push_back({pts[h], pts[h] - combScale * kappa[h] * perp(t), 1.0, combColor});
        }
      }
    }
    if (options.overlays.nodes) {
      const Rgba nodeColor{0.1, 0.1, 0.1, 1.0};
      const double radius = std::max(2.5, 0.45 * r.rootWidth);
      if (rod.curve) {
        for (const Vec2& p : rod.curve->nodePositions())
          d.discs.push_back({mapping.toPixels(p), radius, nodeColor});
      } else if (rs && rs->elements > 0 && rod.points.size() >= 2) {
        // Without the exact curve: nodes of equal elements, interpolated along the samples.
        const std::size_t K = rod.points.size();
        for (int e = 0; e <= rs->elements; ++e) {
          const double u = static_cast<double>(e) / rs->elements * (K - 1);
          const std::size_t k = std::min(static_cast<std::size_t>(u), K - 2);
          const Vec2 p = rod.points[k] + (u - k) * (rod.points[k + 1] - rod.points[k]);
          d.discs.push_back({mapping.toPixels(p), radius, nodeColor});
        }
      }
    }
    if (options.overlays.contacts)
      for (const Vec2& p : rod.contacts)
        d.discs.push_back({mapping.toPixels(p), 4.0, {0.85, 0.1, 0.1, 1.0}});
    d.rods.push_back(std::move(r));
  }
  d.rods.insert(d.rods.begin(), std::make_move_iterator(ghosts.begin()),
                std::make_move_iterator(ghosts.end()));

  // Shapes: static ones where they are, attached ones moved rigidly with their rod's frame
  // at their abscissa (trajectory.h, Shape; docs/DESIGN.md, 10).
  const double zoom = scale / scene.pixelsPerMeter;
  std::vector<std::pair<std::size_t, DrawItem>> shapeItems;  // (index into scene.shapes, item)
  for (std::size_t i = 0; i < scene.shapes.size(); ++i) {
    const Shape& shape = scene.shapes[i];
    Vec2 anchor(0.0, 0.0), moved(0.0, 0.0);
    double turn = 0.0;
    if (shape.attachment) {
      const Shape::Attachment& a = *shape.attachment;
      if (const RodState* rod = findRod(frame, a.rod)) {
        const auto [point, angle] = rodFrameAt(*rod, findStyleByName(scene, a.rod), a.s);
        anchor = a.anchor;
        moved = point;
        turn = angle - a.angle;
      }
    }
    const double c = std::cos(turn), sn = std::sin(turn);
    auto place = [&](const Vec2& w) {
      const Vec2 q = w - anchor;
      return mapping.toPixels(moved + Vec2(c * q.x() - sn * q.y(), sn * q.x() + c * q.y()));
    };
    const Paint& paint = shape.paint;
    if (!shape.paths.empty() && (paint.hasFill() || paint.hasStroke())) {
      PathDrawing pd;
      for (const ShapePath& path : shape.paths) {
        PathDrawing::Subpath sp;
        sp.closed = path.closed;
        sp.points.reserve(path.points.size());
        for (const Vec2& w : path.points) sp.points.push_back(place(w));
        pd.subpaths.push_back(std::move(sp));
      }
      if (paint.hasFill()) pd.fill = paintColor(*paint.fill, paint.fillOpacity * paint.opacity);
      pd.evenOdd = paint.evenOdd;
      if (paint.hasStroke())
        pd.stroke = paintColor(*paint.stroke, paint.strokeOpacity * paint.opacity);
      pd.strokeWidth = paint.strokeWidth * zoom;
      pd.cap = paint.cap;
      pd.join = paint.join;
      pd.miterLimit = paint.miterLimit;
      shapeItems.push_back({i, {DrawItem::Kind::Path, d.paths.size()}});
      d.paths.push_back(std::move(pd));
    }
    if (shape.text && !shape.text->text.empty() && paint.hasFill()) {
      const ShapeText& t = *shape.text;
      TextDrawing td;
      td.text = t.text;
      td.position = place(t.position);
      td.angle = t.angle + turn;
      td.fontSize = t.fontSize * zoom;
      td.fontFamily = t.fontFamily;
      td.bold = t.bold;
      td.italic = t.italic;
      td.anchor = t.anchor;
      td.color = paintColor(*paint.fill, paint.fillOpacity * paint.opacity);
      shapeItems.push_back({i, {DrawItem::Kind::Text, d.texts.size()}});
      d.texts.push_back(std::move(td));
    }
  }

  // The z order: polygon obstacles, ghosts; then shapes and rods with an order by increasing order (a tie
  // keeps shapes before rods, each in file order); then rods without an order, in file order.
  d.items = std::move(obstacleItems);
  for (std::size_t g = 0; g < ghosts.size(); ++g) d.items.push_back({DrawItem::Kind::Rod, g});
  struct Keyed {
    bool unordered;
    long long order;
    std::size_t sequence;
    DrawItem item;
  };
  std::vector<Keyed> keyed;
  for (const auto& [shapeIndex, item] : shapeItems)
    keyed.push_back({false, scene.shapes[shapeIndex].order, keyed.size(), item});
  for (std::size_t i = 0; i < frame.rods.size(); ++i) {
    const RodStyle* rs = findStyle(scene, frame.rods[i], i);
    keyed.push_back({!(rs && rs->order),
                     rs && rs->order ? *rs->order : 0,
                     keyed.size(),
                     {DrawItem::Kind::Rod, ghosts.size() + i}});
  }
  std::sort(keyed.begin(), keyed.end(), [](const Keyed& a, const Keyed& b) {
    return std::tie(a.unordered, a.order, a.sequence) < std::tie(b.unordered, b.order, b.sequence);
  });
  for (const Keyed& k : keyed) d.items.push_back(k.item);
  return d;
}

}  // namespace sc::render
