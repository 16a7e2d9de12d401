// The Cairo back end: every rod is one anti-aliased stroke of its exact Bezier path (round
// caps and joins, or its paint's); a tapered rod is a filled outline whose half-width varies
// linearly with arc length from root to tip, closed by round caps. Shapes are Cairo fills
// (nonzero or even-odd) and strokes of their polylines; text is laid out by Pango.
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include <Eigen/LU>
#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <pango/pangocairo.h>

#include "cairo_util.h"
#include "superclothoid/geometry/input_error.h"
#include "superclothoid/render/frame_renderer.h"

namespace sc::render {
using namespace sc::geometry;
namespace {

void setColor(cairo_t* cr, const Rgba& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

void appendPath(cairo_t* cr, const std::vector<CubicBezier>& path) {
  bool first = true;
  for (const CubicBezier& b : path) {
    if (first) {
      cairo_move_to(cr, b.p0.x(), b.p0.y());
      first = false;
    } else {
      double x, y;
      cairo_get_current_point(cr, &x, &y);
      if (std::abs(x - b.p0.x()) + std::abs(y - b.p0.y()) > 1e-9)
        cairo_line_to(cr, b.p0.x(), b.p0.y());
    }
    cairo_curve_to(cr, b.p1.x(), b.p1.y(), b.p2.x(), b.p2.y(), b.p3.x(), b.p3.y());
  }
}

// Outline of a stroke whose width goes from w0 at the root to w1 at the tip.
void fillTapered(cairo_t* cr, const RodDrawing& rod) {
  constexpr double kFlatten = 0.05;  // px: as close as the Bezier conversion itself
  const std::vector<Vec2> p = flattenBeziers(rod.path, kFlatten);
  if (p.size() < 2) return;
  std::vector<double> s(p.size(), 0.0);
  for (std::size_t i = 1; i < p.size(); ++i) s[i] = s[i - 1] + (p[i] - p[i - 1]).norm();
  const double L = std::max(s.back(), 1e-12);
  std::vector<Vec2> left, right;
  left.reserve(p.size());
  right.reserve(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 t = (p[std::min(i + 1, p.size() - 1)] - p[i > 0 ? i - 1 : 0]).normalized();
    const double h = 0.5 * (rod.rootWidth + (rod.tipWidth - rod.rootWidth) * s[i] / L);
    left.push_back(p[i] + h * perp(t));
    right.push_back(p[i] - h * perp(t));
  }
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
  cairo_move_to(cr, left[0].x(), left[0].y());
  for (std::size_t i = 1; i < left.size(); ++i) cairo_line_to(cr, left[i].x(), left[i].y());
  for (std::size_t i = right.size(); i-- > 0;) cairo_line_to(cr, right[i].x(), right[i].y());
  cairo_close_path(cr);
  cairo_new_sub_path(cr);
  cairo_arc(cr, p.front().x(), p.front().y(), 0.5 * rod.rootWidth, 0, 2 * M_PI);
  if (rod.tipWidth > 0.0) {
    cairo_new_sub_path(cr);
    cairo_arc(cr, p.back().x(), p.back().y(), 0.5 * rod.tipWidth, 0, 2 * M_PI);
  }
  cairo_fill(cr);
}

cairo_line_cap_t cairoCap(LineCap cap) {
  return cap == LineCap::Round    ? CAIRO_LINE_CAP_ROUND
         : cap == LineCap::Square ? CAIRO_LINE_CAP_SQUARE
                                  : CAIRO_LINE_CAP_BUTT;
}
cairo_line_join_t cairoJoin(LineJoin join) {
  return join == LineJoin::Round   ? CAIRO_LINE_JOIN_ROUND
         : join == LineJoin::Bevel ? CAIRO_LINE_JOIN_BEVEL
                                   : CAIRO_LINE_JOIN_MITER;
}
void setStroke(cairo_t* cr, double width, LineCap cap, LineJoin join, double miterLimit) {
  cairo_set_line_width(cr, width);
  cairo_set_line_cap(cr, cairoCap(cap));
  cairo_set_line_join(cr, cairoJoin(join));
  cairo_set_miter_limit(cr, miterLimit);
}

void drawRod(cairo_t* cr, const RodDrawing& rod) {
  if (rod.path.empty()) return;
  if (rod.fill) {
    appendPath(cr, rod.path);
    cairo_close_path(cr);
    cairo_set_fill_rule(cr, rod.evenOdd ? CAIRO_FILL_RULE_EVEN_ODD : CAIRO_FILL_RULE_WINDING);
    setColor(cr, *rod.fill);
    cairo_fill(cr);
  }
  if (!rod.stroked) return;
  setColor(cr, rod.color);
  if (std::abs(rod.tipWidth - rod.rootWidth) > 1e-9) {
    fillTapered(cr, rod);
  } else {
    appendPath(cr, rod.path);
    if (rod.closed) cairo_close_path(cr);
    setStroke(cr, rod.rootWidth, rod.cap, rod.join, rod.miterLimit);
    cairo_stroke(cr);
  }
}

void drawPath(cairo_t* cr, const PathDrawing& path) {
  cairo_new_path(cr);
  for (const PathDrawing::Subpath& sp : path.subpaths) {
    if (sp.points.empty()) continue;
    cairo_move_to(cr, sp.points[0].x(), sp.points[0].y());
    for (std::size_t k = 1; k < sp.points.size(); ++k)
      cairo_line_to(cr, sp.points[k].x(), sp.points[k].y());
    if (sp.closed) cairo_close_path(cr);
  }
  if (path.fill) {
    cairo_set_fill_rule(cr, path.evenOdd ? CAIRO_FILL_RULE_EVEN_ODD : CAIRO_FILL_RULE_WINDING);
    setColor(cr, *path.fill);
    cairo_fill_preserve(cr);
  }
  if (path.stroke) {
    setStroke(cr, path.strokeWidth, path.cap, path.join, path.miterLimit);
    setColor(cr, *path.stroke);
    cairo_stroke_preserve(cr);
  }
  cairo_new_path(cr);
}

// The Pango layout of a text on `cr` (its current transformation), and where the layout's
// top left goes relative to the anchor on the baseline.
PangoLayout* textLayout(cairo_t* cr, const TextDrawing& t, Vec2& topLeft) {
  PangoLayout* layout = pango_cairo_create_layout(cr);
  cairo_font_options_t* fo = cairo_font_options_create();
  cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_antialias(fo, CAIRO_ANTIALIAS_GRAY);
  pango_cairo_context_set_font_options(pango_layout_get_context(layout), fo);
  cairo_font_options_destroy(fo);
  pango_layout_context_changed(layout);
  PangoFontDescription* desc = pango_font_description_new();
  pango_font_description_set_family(desc, t.fontFamily.c_str());
  pango_font_description_set_weight(desc, t.bold ? PANGO_WEIGHT_BOLD : PANGO_WEIGHT_NORMAL);
  pango_font_description_set_style(desc, t.italic ? PANGO_STYLE_ITALIC : PANGO_STYLE_NORMAL);
  pango_font_description_set_absolute_size(desc, t.fontSize * PANGO_SCALE);
  pango_layout_set_font_description(layout, desc);
  pango_font_description_free(desc);
  // Pango warns on invalid UTF-8; such bytes are replaced first (libraries never print).
  gchar* valid = g_utf8_make_valid(t.text.c_str(), static_cast<gssize>(t.text.size()));
  pango_layout_set_text(layout, valid, -1);
  g_free(valid);
  PangoRectangle logical;
  pango_layout_get_extents(layout, nullptr, &logical);
  const double width = static_cast<double>(logical.width) / PANGO_SCALE;
  const double shift = t.anchor == "middle" ? 0.5 * width : t.anchor == "end" ? width : 0.0;
  topLeft = {-shift, -static_cast<double>(pango_layout_get_baseline(layout)) / PANGO_SCALE};
  return layout;
}

}  // namespace

namespace detail {

void drawText(cairo_t* cr, const TextDrawing& text) {
  if (text.text.empty()) return;
  cairo_save(cr);
  cairo_translate(cr, text.position.x(), text.position.y());
  cairo_rotate(cr, -text.angle);  // counter-clockwise as seen, y down
  Vec2 topLeft;
  PangoLayout* layout = textLayout(cr, text, topLeft);
  cairo_move_to(cr, topLeft.x(), topLeft.y());
  setColor(cr, text.color);
  pango_cairo_show_layout(cr, layout);
  g_object_unref(layout);
  cairo_restore(cr);
}

Image rasterizeText(const TextDrawing& text, int canvasWidth, int canvasHeight, int& x0, int& y0) {
  x0 = y0 = 0;
  if (text.text.empty()) return Image(0, 0);
  // Measured on a scratch context with the same font options (hint metrics off: the
  // layout does not depend on the surface).
  cairo_surface_t* scratch = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1);
  cairo_t* measure = cairo_create(scratch);
  Vec2 topLeft;
  PangoLayout* layout = textLayout(measure, text, topLeft);
  PangoRectangle ink;
  pango_layout_get_pixel_extents(layout, &ink, nullptr);
  g_object_unref(layout);
  cairo_destroy(measure);
  cairo_surface_destroy(scratch);
  const double c = std::cos(-text.angle), s = std::sin(-text.angle);
  double minX = 1e300, minY = 1e300, maxX = -1e300, maxY = -1e300;
  for (int corner = 0; corner < 4; ++corner) {
    const double x = topLeft.x() + ink.x + (corner & 1 ? ink.width : 0);
    const double y = topLeft.y() + ink.y + (corner & 2 ? ink.height : 0);
    const double px = text.position.x() + c * x - s * y, py = text.position.y() + s * x + c * y;
    minX = std::min(minX, px);
    maxX = std::max(maxX, px);
    minY = std::min(minY, py);
    maxY = std::max(maxY, py);
  }
  constexpr int kMargin = 2;  // px around the ink box: antialiasing and rounding of extents
  const int ax = std::max(0, static_cast<int>(std::floor(minX)) - kMargin);
  const int ay = std::max(0, static_cast<int>(std::floor(minY)) - kMargin);
  const int bx = std::min(canvasWidth, static_cast<int>(std::ceil(maxX)) + kMargin);
  const int by = std::min(canvasHeight, static_cast<int>(std::ceil(maxY)) + kMargin);
  if (bx <= ax || by <= ay) return Image(0, 0);
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, bx - ax, by - ay);
  cairo_t* cr = cairo_create(surface);
  cairo_translate(cr, -ax, -ay);
  drawText(cr, text);
  cairo_destroy(cr);
  Image image = surfaceToImage(surface);
  cairo_surface_destroy(surface);
  x0 = ax;
  y0 = ay;
  return image;
}

namespace {
// An RGBA image as a Cairo ARGB32 surface (premultiplied, native-endian words); `premultiply`
// false: the image's colours are premultiplied already.
cairo_surface_t* toSurface(const Image& image, bool premultiply) {
  cairo_surface_t* surface =
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, image.width, image.height);
  cairo_surface_flush(surface);
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int y = 0; y < image.height; ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      const std::uint32_t a = p[3];
      std::uint32_t r = p[0], g = p[1], b = p[2];
      if (premultiply) r = r * a / 255, g = g * a / 255, b = b * a / 255;
      row[x] = (a << 24) | (r << 16) | (g << 8) | b;
    }
  }
  cairo_surface_mark_dirty(surface);
  return surface;
}
}  // namespace

cairo_surface_t* imageToSurface(const Image& image) { return toSurface(image, true); }

Image surfaceToImage(cairo_surface_t* surface) {
  cairo_surface_flush(surface);
  const int w = cairo_image_surface_get_width(surface), h = cairo_image_surface_get_height(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  Image image(w, h);
  for (int y = 0; y < h; ++y) {
    const auto* row =
        reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    std::uint8_t* out = image.pixel(0, y);
    for (int x = 0; x < w; ++x, out += 4) {
      const std::uint32_t v = row[x];
      const std::uint32_t a = v >> 24;
      if (a == 255) {
        out[0] = (v >> 16) & 255;
        out[1] = (v >> 8) & 255;
        out[2] = v & 255;
      } else if (a == 0) {
        out[0] = out[1] = out[2] = 0;
      } else {
        out[0] = static_cast<std::uint8_t>((((v >> 16) & 255) * 255 + a / 2) / a);
        out[1] = static_cast<std::uint8_t>((((v >> 8) & 255) * 255 + a / 2) / a);
        out[2] = static_cast<std::uint8_t>(((v & 255) * 255 + a / 2) / a);
      }
      out[3] = static_cast<std::uint8_t>(a);
    }
  }
  return image;
}

cairo_surface_t* premultipliedToSurface(const Image& image) { return toSurface(image, false); }

TextureCache::~TextureCache() {
  for (auto& [key, entry] : surfaces) cairo_surface_destroy(entry.second);
}

cairo_surface_t* TextureCache::get(const std::shared_ptr<const Image>& image) {
  auto it = surfaces.find(image.get());
  if (it != surfaces.end() && it->second.first == image) return it->second.second;
  if (it != surfaces.end()) {
    cairo_surface_destroy(it->second.second);
    surfaces.erase(it);
  }
  constexpr std::size_t kMaxTextures = 4096;  // a new sequence's textures replace the old
  if (surfaces.size() >= kMaxTextures) {
    for (auto& [key, entry] : surfaces) cairo_surface_destroy(entry.second);
    surfaces.clear();
  }
  cairo_surface_t* s = premultipliedToSurface(*image);
  surfaces.emplace(image.get(), std::make_pair(image, s));
  return s;
}

void drawMeshes(cairo_t* cr, const std::vector<TexturedMesh>& meshes, TextureCache* cache) {
  if (meshes.empty()) return;
  TextureCache local;
  TextureCache& textures = cache ? *cache : local;
  cairo_save(cr);
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
  cairo_set_operator(cr, CAIRO_OPERATOR_OVER);
  for (const TexturedMesh& mesh : meshes) {
    if (!mesh.texture || mesh.texture->width <= 0 || mesh.texture->height <= 0) continue;
    cairo_pattern_t* pattern = cairo_pattern_create_for_surface(textures.get(mesh.texture));
    cairo_pattern_set_filter(pattern, CAIRO_FILTER_BILINEAR);
    cairo_pattern_set_extend(pattern, CAIRO_EXTEND_NONE);
    for (const auto& t : mesh.triangles) {
      const Vec2 p0 = mesh.positions[t[0]], p1 = mesh.positions[t[1]], p2 = mesh.positions[t[2]];
      const Vec2 u0 = mesh.uv[t[0]], u1 = mesh.uv[t[1]], u2 = mesh.uv[t[2]];
      Eigen::Matrix2d dp, du;
      dp << p1 - p0, p2 - p0;
      du << u1 - u0, u2 - u0;
      // Degenerate on either side (a folded or zero-length piece): nothing to map.
      constexpr double kMinArea = 1e-9;  // px^2 (twice the area)
      if (std::abs(dp.determinant()) < kMinArea || std::abs(du.determinant()) < kMinArea) continue;
      const Eigen::Matrix2d a = du * dp.inverse();  // canvas -> texture
      const Vec2 b = u0 - a * p0;
      cairo_matrix_t m;
      cairo_matrix_init(&m, a(0, 0), a(1, 0), a(0, 1), a(1, 1), b.x(), b.y());
      cairo_pattern_set_matrix(pattern, &m);
      cairo_set_source(cr, pattern);
      cairo_move_to(cr, p0.x(), p0.y());
      cairo_line_to(cr, p1.x(), p1.y());
      cairo_line_to(cr, p2.x(), p2.y());
      cairo_close_path(cr);
      cairo_fill(cr);
    }
    cairo_pattern_destroy(pattern);
  }
  cairo_restore(cr);
}

void drawFrame(cairo_t* cr, const FrameDrawing& d, cairo_surface_t* cached,
               TextureCache* textures) {
  cairo_save(cr);
  setColor(cr, d.background);
  cairo_set_operator(cr, CAIRO_OPERATOR_SOURCE);
  cairo_paint(cr);
  cairo_set_operator(cr, CAIRO_OPERATOR_OVER);
  if (d.picture && d.picture->width > 0 && d.picture->height > 0) {
    cairo_surface_t* pic = cached ? cairo_surface_reference(cached) : imageToSurface(*d.picture);
    cairo_save(cr);
    cairo_translate(cr, d.pictureMin.x(), d.pictureMin.y());
    cairo_scale(cr, (d.pictureMax.x() - d.pictureMin.x()) / d.picture->width,
                (d.pictureMax.y() - d.pictureMin.y()) / d.picture->height);
    cairo_set_source_surface(cr, pic, 0, 0);
    // Bilinear, as the GL back end (GL_LINEAR); GOOD blurs strongly upscaled pictures.
    cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_BILINEAR);
    cairo_pattern_set_extend(cairo_get_source(cr), CAIRO_EXTEND_PAD);
    cairo_paint(cr);
    cairo_restore(cr);
    cairo_surface_destroy(pic);
  }
  drawMeshes(cr, d.meshes, textures);
  for (std::size_t i = 0; i < d.polygons.size(); ++i) {
    const auto& poly = d.polygons[i];
    cairo_move_to(cr, poly[0].x(), poly[0].y());
    for (std::size_t k = 1; k < poly.size(); ++k) cairo_line_to(cr, poly[k].x(), poly[k].y());
    cairo_close_path(cr);
    setColor(cr, d.polygonColors[i]);
    cairo_fill(cr);
  }
  if (d.items.empty()) {
    for (const RodDrawing& rod : d.rods) drawRod(cr, rod);
  } else {
    for (const DrawItem& item : d.items) {
      switch (item.kind) {
        case DrawItem::Kind::Rod: drawRod(cr, d.rods.at(item.index)); break;
        case DrawItem::Kind::Path: drawPath(cr, d.paths.at(item.index)); break;
        case DrawItem::Kind::Text: drawText(cr, d.texts.at(item.index)); break;
      }
    }
  }
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (const Segment& s : d.segments) {
    setColor(cr, s.color);
    cairo_set_line_width(cr, s.width);
    cairo_move_to(cr, s.a.x(), s.a.y());
    cairo_line_to(cr, s.b.x(), s.b.y());
    cairo_stroke(cr);
  }
  for (const Disc& disc : d.discs) {
    setColor(cr, disc.color);
    cairo_new_sub_path(cr);
    cairo_arc(cr, disc.center.x(), disc.center.y(), disc.radius, 0, 2 * M_PI);
    cairo_fill(cr);
  }
  cairo_restore(cr);
}

}  // namespace detail

struct CairoRenderer::Impl {
  cairo_surface_t* surface = nullptr;
  // The background picture converted once (sequences share one picture across frames).
  std::shared_ptr<const Image> picture;
  cairo_surface_t* pictureSurface = nullptr;
  detail::TextureCache textures;
  ~Impl() {
    if (surface) cairo_surface_destroy(surface);
    if (pictureSurface) cairo_surface_destroy(pictureSurface);
  }
  cairo_surface_t* draw(const FrameDrawing& drawing) {
    if (!surface || cairo_image_surface_get_width(surface) != drawing.width ||
        cairo_image_surface_get_height(surface) != drawing.height) {
      if (surface) cairo_surface_destroy(surface);
      surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, drawing.width, drawing.height);
      if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) {
        cairo_surface_destroy(surface);
        surface = nullptr;
        throw std::runtime_error("cannot create a " + std::to_string(drawing.width) + "x" +
                                 std::to_string(drawing.height) + " Cairo surface");
      }
    }
    if (drawing.picture && drawing.picture != picture) {
      if (pictureSurface) cairo_surface_destroy(pictureSurface);
      pictureSurface = detail::imageToSurface(*drawing.picture);
      picture = drawing.picture;
    }
    cairo_t* cr = cairo_create(surface);
    detail::drawFrame(cr, drawing, drawing.picture ? pictureSurface : nullptr, &textures);
    cairo_destroy(cr);
    cairo_surface_flush(surface);
    return surface;
  }
};

CairoRenderer::CairoRenderer() : impl_(std::make_unique<Impl>()) {}
CairoRenderer::~CairoRenderer() = default;

Image CairoRenderer::render(const FrameDrawing& drawing) {
  return detail::surfaceToImage(impl_->draw(drawing));
}

void CairoRenderer::renderPng(const FrameDrawing& drawing, const std::filesystem::path& file,
                              int compression) {
  renderTo(drawing, &file, compression, nullptr);
}

void CairoRenderer::renderTo(const FrameDrawing& drawing, const std::filesystem::path* png,
                             int compression, std::vector<std::uint8_t>* frame, bool yuv420) {
  cairo_surface_t* s = impl_->draw(drawing);
  const bool littleEndian = [] {
    const std::uint32_t one = 1;
    return *reinterpret_cast<const unsigned char*>(&one) == 1;
  }();
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  if (frame && yuv420) {
    // ARGB32 is a native-endian word: B, G, R, A bytes on a little-endian machine.
    toYuv420(data, stride, drawing.width, drawing.height,
             littleEndian ? PixelOrder{2, 1, 0} : PixelOrder{1, 2, 3}, *frame);
  } else if (frame) {
    const std::size_t row = static_cast<std::size_t>(drawing.width) * 4;
    frame->resize(row * drawing.height);
    for (int y = 0; y < drawing.height; ++y)
      std::memcpy(frame->data() + row * y, data + static_cast<std::ptrdiff_t>(y) * stride, row);
  }
  if (!png) return;
  const std::filesystem::path& file = *png;
  if (drawing.background.a >= 1.0 && littleEndian) {
    // Opaque: premultiplied equals straight colour; write B, G, R, X rows as RGB.
    detail::writePngBgrx(file, cairo_image_surface_get_data(s), cairo_image_surface_get_stride(s),
                         drawing.width, drawing.height, compression);
  } else {
    writePng(file, detail::surfaceToImage(s), compression);
  }
}

namespace detail {

void writePicture(const std::filesystem::path& file, PictureFormat format, int width, int height,
                  const std::function<void(cairo_t*)>& draw, const std::string& what) {
  // A folder that is not there is the caller's mistake (exit 2), not a failed write.
  const std::filesystem::path folder = file.has_parent_path() ? file.parent_path() : ".";
  if (std::error_code ec; !std::filesystem::is_directory(folder, ec))
    throw geometry::InputError(
        file.string(), "",
        "cannot write the " + what + ": the folder " + folder.string() + " does not exist");
  const std::filesystem::path temp = file.string() + ".tmp";
  cairo_surface_t* surface = format == PictureFormat::Svg
                                 ? cairo_svg_surface_create(temp.c_str(), width, height)
                             : format == PictureFormat::Pdf
                                 ? cairo_pdf_surface_create(temp.c_str(), width, height)
                                 : cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
  if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(surface);
    throw std::runtime_error(file.string() + ": cannot create the " + what);
  }
  cairo_t* cr = cairo_create(surface);
  draw(cr);
  cairo_destroy(cr);
  cairo_status_t status;
  if (format == PictureFormat::Png) {
    status = cairo_surface_write_to_png(surface, temp.c_str());
  } else {
    cairo_surface_finish(surface);
    status = cairo_surface_status(surface);
  }
  cairo_surface_destroy(surface);
  std::error_code ec;
  if (status == CAIRO_STATUS_SUCCESS) std::filesystem::rename(temp, file, ec);
  if (status != CAIRO_STATUS_SUCCESS || ec) {
    std::filesystem::remove(temp, ec);
    throw std::runtime_error(file.string() + ": cannot write the " + what);
  }
}

}  // namespace detail

void CairoRenderer::renderSvg(const FrameDrawing& drawing, const std::filesystem::path& file) {
  detail::writePicture(
      file, detail::PictureFormat::Svg, drawing.width, drawing.height,
      [&](cairo_t* cr) { detail::drawFrame(cr, drawing); }, "file");
}

void CairoRenderer::renderPdf(const FrameDrawing& drawing, const std::filesystem::path& file) {
  detail::writePicture(
      file, detail::PictureFormat::Pdf, drawing.width, drawing.height,
      [&](cairo_t* cr) { detail::drawFrame(cr, drawing); }, "file");
}

std::unique_ptr<FrameRenderer> makeRenderer(RenderBackend backend) {
  if (backend == RenderBackend::Gl) return std::make_unique<GlRenderer>();
  return std::make_unique<CairoRenderer>();
}

}  // namespace sc::render
