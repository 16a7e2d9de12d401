// The WebAssembly engine decodes no pictures (docs/DESIGN.md, 14): a drawing with a photograph
// (an SVG <image>, docs/DESIGN.md 9) is imported through the native server. pipeline's
// assembleScene names photoLayerOf for such drawings; this definition stands in for
// pipeline/src/photo.cpp (PNG and JPEG decoding, render) in the wasm build only. JSON sketches,
// all the studio sends, have no images, so it is never reached from the page.
#include "photo.h"
#include "superclothoid/geometry/input_error.h"

namespace sc::pipeline {

std::shared_ptr<render::PhotoLayer> photoLayerOf(const fitting::Sketch&,
                                                 const std::filesystem::path&,
                                                 const std::string& source,
                                                 std::vector<render::TracedPart>) {
  throw geometry::InputError(source, "",
                             "the WebAssembly engine reads no photographs: import the drawing "
                             "through the studio server");
}

}  // namespace sc::pipeline
