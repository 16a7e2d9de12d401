// The WebAssembly engine has no SVG reader (docs/DESIGN.md, 14): pugixml exists here only as
// a native library, and the studio imports SVG through the native server (POST /api/import).
// fitting's readSketch names parseSvg for .svg files; this definition stands in for
// fitting/src/svg.cpp in the wasm build only, so no library source needs an #if.
#include "superclothoid/fitting/sketch.h"
#include "superclothoid/geometry/input_error.h"

namespace sc::fitting {

Sketch parseSvg(const std::string&, const std::string& source) {
  throw InputError(source, "",
                   "the WebAssembly engine reads no SVG: import it through the studio server");
}

}  // namespace sc::fitting
