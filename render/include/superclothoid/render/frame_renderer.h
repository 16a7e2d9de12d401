#pragma once
// Drawing one frame. A trajectory frame is first turned into a FrameDrawing in canvas pixels
// (y down), so the two back ends (Cairo, OpenGL through OSMesa) draw exactly the same thing.
// FrameRenderer hides the back end: an EGL renderer could replace OSMesa behind it.

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "superclothoid/geometry/bezier.h"
#include "superclothoid/geometry/paint.h"
#include "superclothoid/geometry/types.h"
#include "superclothoid/render/image.h"
#include "superclothoid/render/render_options.h"
#include "superclothoid/render/trajectory.h"

namespace sc::render {
using namespace sc::geometry;

struct Rgba {
  double r = 0.0, g = 0.0, b = 0.0, a = 1.0;  // 0..1, unpremultiplied
};
// "#rrggbb" or "#rrggbbaa"; std::nullopt when malformed.
std::optional<Rgba> parseColor(const std::string& text);

// One rod in canvas pixels: a smooth path of cubic Beziers (consecutive), widths in px.
// Without a paint (geometry/paint.h) it is stroked with round caps and joins; a rod of a
// drawing takes its caps, joins, opacity and fill (closed rods only) from its paint.
struct RodDrawing {
  std::vector<CubicBezier> path;
  Rgba color;  // of the stroke, its alpha the paint's stroke-opacity x opacity
  double rootWidth = 4.0;
  double tipWidth = 4.0;  // == rootWidth without taper
  bool ghost = false;     // drawn faded and thin (rest shape overlay)
  bool stroked = true;    // false: a paint without a stroke (only the fill is drawn)
  bool closed = false;    // a loop: the path ends where it starts, joined there, no caps
  LineCap cap = LineCap::Round;
  LineJoin join = LineJoin::Round;
  double miterLimit = 4.0;
  std::optional<Rgba> fill;  // closed rods of a drawing with a fill
  bool evenOdd = false;
};

// A shape of a drawing in canvas pixels: polylines filled and/or stroked (SVG painting:
// the fill first, then the stroke; each with its own opacity x the element's opacity).
struct PathDrawing {
  struct Subpath {
    std::vector<Vec2> points;
    bool closed = false;
  };
  std::vector<Subpath> subpaths;
  std::optional<Rgba> fill;  // alpha: fill-opacity x opacity
  bool evenOdd = false;
  std::optional<Rgba> stroke;  // alpha: stroke-opacity x opacity
  double strokeWidth = 1.0;    // px
  LineCap cap = LineCap::Butt;
  LineJoin join = LineJoin::Miter;
  double miterLimit = 4.0;
};

// A line of text in canvas pixels, filled with `color` (Pango through pangocairo).
struct TextDrawing {
  std::string text;
  Vec2 position;           // baseline anchor, px
  double angle = 0.0;      // rad, the baseline's direction counter-clockwise as seen (y down)
  double fontSize = 16.0;  // px
  std::string fontFamily = "sans-serif";
  bool bold = false, italic = false;
  std::string anchor = "start";  // "start" | "middle" | "end": where `position` is on the line
  Rgba color;
};

// Triangles cut out of a texture and placed on the canvas (a photo's moving part, photo.h):
// triangle t maps texture px uv[i] to canvas px positions[i] affinely (pixel (i, j) of the
// texture covers [i, i+1) x [j, j+1)); sampled bilinearly, transparent outside the texture.
struct TexturedMesh {
  std::shared_ptr<const Image> texture;  // premultiplied RGBA
  std::vector<Vec2> positions;           // canvas px
  std::vector<Vec2> uv;                  // texture px, one per position
  std::vector<std::array<int, 3>> triangles;
};

// One entry of a drawing's z order.
struct DrawItem {
  enum class Kind { Rod, Path, Text };
  Kind kind = Kind::Rod;
  std::size_t index = 0;  // into rods, paths or texts
};

struct Disc {
  Vec2 center;
  double radius;
  Rgba color;
};
struct Segment {
  Vec2 a, b;
  double width;
  Rgba color;
};

// Everything of one frame, in canvas pixels, in drawing order: background colour, picture,
// the photo's moving parts (meshes, over the picture), ground and obstacles (filled polygons), then rods, shapes and texts in the order of
// `items` (every rod in order when `items` is empty), then overlay segments and discs.
struct FrameDrawing {
  int width = 0;
  int height = 0;
  Rgba background{1.0, 1.0, 1.0, 1.0};
  std::shared_ptr<const Image> picture;  // scaled to pictureRect
  Vec2 pictureMin{0.0, 0.0}, pictureMax{0.0, 0.0};
  std::vector<TexturedMesh> meshes;         // a photo's traced parts at this frame's pose
  std::vector<std::vector<Vec2>> polygons;  // ground, half-planes (clipped to the canvas)
  std::vector<Rgba> polygonColors;
  std::vector<RodDrawing> rods;
  std::vector<PathDrawing> paths;
  std::vector<TextDrawing> texts;
  std::vector<DrawItem> items;    // z order (docs/DESIGN.md, 10)
  std::vector<Segment> segments;  // segment obstacles, comb hairs
  std::vector<Disc> discs;        // circle obstacles, nodes, contacts
};

// World metres <-> canvas pixels: px = (x * scale + offset.x, offset.y - y * scale).
struct CanvasMapping {
  double scale = 1000.0;  // px per metre
  Vec2 offset{0.0, 0.0};
  int width = 0, height = 0;                    // canvas px
  Vec2 sceneMin{0.0, 0.0}, sceneMax{0.0, 0.0};  // the scene's canvas inside ours (picture)
  Vec2 toPixels(const Vec2& world) const {
    return {world.x() * scale + offset.x(), offset.y() - world.y() * scale};
  }
};

// The canvas of a trajectory under the options: the scene's canvas (or one derived from the
// bounding box of all frames plus options.margin), scaled uniformly and centred into
// options.width x options.height when given.
CanvasMapping canvasMapping(const Trajectory& trajectory, const RenderOptions& options);

// Builds the drawing of one frame. picture may be null (no background).
FrameDrawing buildFrameDrawing(const Trajectory& trajectory, const TrajectoryFrame& frame,
                               const CanvasMapping& mapping, const RenderOptions& options,
                               std::shared_ptr<const Image> picture);

// A smooth curve through samples uniform in arc length: uniform Catmull-Rom -> cubic Beziers
// (C1, through every sample; the ends use reflected neighbours, or, when `closed` and the
// last sample repeats the first, the samples across the closure: C1 there too).
std::vector<CubicBezier> catmullRomBeziers(const std::vector<Vec2>& points, bool closed = false);
// A polyline within `tolerance` px of the Bezier path (both ends and every joint included).
std::vector<Vec2> flattenBeziers(const std::vector<CubicBezier>& path, double tolerance);

class FrameRenderer {
 public:
  virtual ~FrameRenderer() = default;
  // Renders into an RGBA image of drawing.width x drawing.height.
  virtual Image render(const FrameDrawing& drawing) = 0;
};

// Cairo: anti-aliased strokes of the exact Bezier paths, round caps and joins; tapered rods
// as filled outlines. Also writes vector frames (SVG, PDF).
class CairoRenderer final : public FrameRenderer {
 public:
  CairoRenderer();
  ~CairoRenderer() override;
  CairoRenderer(const CairoRenderer&) = delete;
  CairoRenderer& operator=(const CairoRenderer&) = delete;
  Image render(const FrameDrawing& drawing) override;
  // Renders and writes a PNG straight from Cairo's surface (no copy).
  void renderPng(const FrameDrawing& drawing, const std::filesystem::path& file,
                 int compression = 1);
  // Renders once and writes a PNG (when png is not null) and/or gives a video's frame (when
  // frame is not null): planar 4:2:0 when yuv420 (toYuv420 in image.h), else rows of B, G, R,
  // A bytes, premultiplied, tightly packed.
  void renderTo(const FrameDrawing& drawing, const std::filesystem::path* png, int compression,
                std::vector<std::uint8_t>* frame, bool yuv420 = false);
  void renderSvg(const FrameDrawing& drawing, const std::filesystem::path& file);
  void renderPdf(const FrameDrawing& drawing, const std::filesystem::path& file);

 private:
  struct Impl;  // the image surface, reused while the size stays (no page faults per frame)
  std::unique_ptr<Impl> impl_;
};

// OpenGL 3.3 core profile off-screen through OSMesa: rods as triangle strips with round
// joins and caps, 4x multisampling resolved by an FBO blit, rows flipped to top-first.
// One context per renderer; use a renderer from one thread at a time.
class GlRenderer final : public FrameRenderer {
 public:
  GlRenderer();  // throws std::runtime_error when no context can be created
  ~GlRenderer() override;
  GlRenderer(const GlRenderer&) = delete;
  GlRenderer& operator=(const GlRenderer&) = delete;
  Image render(const FrameDrawing& drawing) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

std::unique_ptr<FrameRenderer> makeRenderer(RenderBackend backend);

}  // namespace sc::render
