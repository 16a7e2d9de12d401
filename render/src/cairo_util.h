#pragma once
// Internal: conversions between sc::Image and Cairo surfaces, and frame drawing on any
// Cairo context (image, SVG, PDF).
#include <cairo.h>

#include "superclothoid/render/frame_renderer.h"

namespace sc::detail {

cairo_surface_t* imageToSurface(const Image& image);  // caller destroys
Image surfaceToImage(cairo_surface_t* surface);       // an ARGB32 image surface
void drawFrame(cairo_t* cr, const FrameDrawing& drawing);

}  // namespace sc::detail
