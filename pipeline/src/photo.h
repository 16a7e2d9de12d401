#pragma once
// A drawing with a photograph (docs/DESIGN.md, 9, a drawing with a photograph): the <image> under the tracing becomes
// the trajectory's PhotoLayer (render/photo.h), its traced strokes the parts that move it.

#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "superclothoid/fitting/sketch.h"
#include "superclothoid/render/photo.h"

namespace sc::pipeline {

// The picture an <image> names: a file beside the drawing (relative to `baseDir`) or a
// data: URI (base64 or percent-encoded), PNG or JPEG. Throws InputError naming the element.
// `file`, when given, receives the absolute path of the file read (empty for a data: URI).
render::Image loadSketchImage(const fitting::SketchImage& image,
                              const std::filesystem::path& baseDir, const std::string& source,
                              std::filesystem::path* file = nullptr);

// The photo of a drawing: its first <image> that is not a clean plate, placed in its
// viewport (preserveAspectRatio "none" stretches it, anything else fits it inside, centred),
// with the clean plate (data-role="clean-plate") when one is given, and the files they were
// read from (PhotoLayer::photoFile, cleanPlateFile; empty for data: URIs). `parts` are the traced
// rods (name, painted width in page px). Null when the drawing has no photo.
std::shared_ptr<render::PhotoLayer> photoLayerOf(const fitting::Sketch& sketch,
                                                 const std::filesystem::path& baseDir,
                                                 const std::string& source,
                                                 std::vector<render::TracedPart> parts);

// Base64 (RFC 4648, whitespace ignored); throws InputError naming `where` when malformed.
std::vector<std::uint8_t> decodeBase64(const std::string& text, const std::string& source,
                                       const std::string& where);

}  // namespace sc::pipeline
