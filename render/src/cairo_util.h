#pragma once
// Internal: conversions between sc::Image and Cairo surfaces, and frame drawing on any
// Cairo context (image, SVG, PDF).
#include <filesystem>
#include <functional>
#include <string>

#include <cairo.h>

#include "superclothoid/render/frame_renderer.h"

namespace sc::render::detail {
using namespace sc::geometry;

cairo_surface_t* imageToSurface(const Image& image);  // caller destroys
Image surfaceToImage(cairo_surface_t* surface);       // an ARGB32 image surface
// picture: the drawing's picture already as a surface (reused across frames), or null.
void drawFrame(cairo_t* cr, const FrameDrawing& drawing, cairo_surface_t* picture = nullptr);
// PNG from 4-byte pixels B, G, R, X in memory (Cairo ARGB32 on little-endian machines) whose
// alpha is 255 everywhere: written as 8-bit RGB. Through a temporary file and a rename.
void writePngBgrx(const std::filesystem::path& file, const unsigned char* data, int stride,
                  int width, int height, int compression);

enum class PictureFormat { Png, Svg, Pdf };
// Draws a width x height picture with `draw` on a Cairo surface of `format` and writes it to
// `file` through a temporary file and a rename, so a failure leaves no partial file. Throws
// std::runtime_error "<file>: cannot write the <what>".
void writePicture(const std::filesystem::path& file, PictureFormat format, int width, int height,
                  const std::function<void(cairo_t*)>& draw, const std::string& what);

}  // namespace sc::render::detail
