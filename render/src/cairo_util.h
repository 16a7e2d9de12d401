#pragma once
// Internal: conversions between sc::Image and Cairo surfaces, and frame drawing on any
// Cairo context (image, SVG, PDF).
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include <cairo.h>

#include "superclothoid/render/frame_renderer.h"

namespace sc::render::detail {
using namespace sc::geometry;

cairo_surface_t* imageToSurface(const Image& image);  // caller destroys
// A premultiplied RGBA image (TexturedMesh::texture) as an ARGB32 surface; caller destroys.
cairo_surface_t* premultipliedToSurface(const Image& image);

// Mesh textures converted once and kept while a drawing still holds them (sequences share
// one texture per traced part across frames).
struct TextureCache {
  std::map<const Image*, std::pair<std::shared_ptr<const Image>, cairo_surface_t*>> surfaces;
  TextureCache() = default;
  TextureCache(const TextureCache&) = delete;
  TextureCache& operator=(const TextureCache&) = delete;
  ~TextureCache();
  cairo_surface_t* get(const std::shared_ptr<const Image>& image);  // owned by the cache
};
// The meshes of a drawing: per triangle, the texture as a source pattern whose matrix maps the
// triangle's canvas vertices onto its texture vertices, filled without antialiasing (pixel
// centres inside: neighbouring triangles neither overlap nor leave a gap, so no seam; the
// ribbon's own alpha fades its outer edge).
void drawMeshes(cairo_t* cr, const std::vector<TexturedMesh>& meshes, TextureCache* cache);
Image surfaceToImage(cairo_surface_t* surface);  // an ARGB32 image surface
// picture: the drawing's picture already as a surface (reused across frames), or null.
void drawFrame(cairo_t* cr, const FrameDrawing& drawing, cairo_surface_t* picture = nullptr,
               TextureCache* textures = nullptr);
// PNG from 4-byte pixels B, G, R, X in memory (Cairo ARGB32 on little-endian machines) whose
// alpha is 255 everywhere: written as 8-bit RGB. Through a temporary file and a rename.
void writePngBgrx(const std::filesystem::path& file, const unsigned char* data, int stride,
                  int width, int height, int compression);

// One line of text on a Cairo context, with Pango (pangocairo): the font at its size in px,
// hinting off so that the advance widths scale (the same on every surface and in the GL
// back end's textures), the anchor on the baseline, rotated about it.
void drawText(cairo_t* cr, const TextDrawing& text);
// The text rasterised alone (straight RGBA) into the pixel box [x0, x0 + width) x
// [y0, y0 + height) of the canvas that holds its ink (clipped to the canvas); an empty image
// when no ink is on the canvas. For the GL back end, which draws it as a textured quad.
Image rasterizeText(const TextDrawing& text, int canvasWidth, int canvasHeight, int& x0, int& y0);

enum class PictureFormat { Png, Svg, Pdf };
// Draws a width x height picture with `draw` on a Cairo surface of `format` and writes it to
// `file` through a temporary file and a rename, so a failure leaves no partial file. Throws
// std::runtime_error "<file>: cannot write the <what>".
void writePicture(const std::filesystem::path& file, PictureFormat format, int width, int height,
                  const std::function<void(cairo_t*)>& draw, const std::string& what);

}  // namespace sc::render::detail
