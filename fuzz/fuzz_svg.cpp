// libFuzzer target: the SVG sketch reader must either return a sketch or throw InputError.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "superclothoid/fitting/sketch.h"

// The libraries this program uses, under the sc:: names it writes.
namespace sc {
using namespace sc::geometry;
using namespace sc::fitting;
}  // namespace sc

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const sc::Sketch sketch = sc::parseSvg(text, "fuzz.svg");
    // The reader promises finite points, widths and text positions, and opacities in [0, 1].
    for (const auto& stroke : sketch.strokes) {
      for (const auto& p : stroke.points)
        if (!p.allFinite()) __builtin_trap();
      const auto& paint = stroke.paint;
      if (!std::isfinite(paint.strokeWidth) || !(paint.opacity >= 0.0 && paint.opacity <= 1.0) ||
          !(paint.fillOpacity >= 0.0 && paint.fillOpacity <= 1.0) ||
          !(paint.strokeOpacity >= 0.0 && paint.strokeOpacity <= 1.0))
        __builtin_trap();
    }
    for (const auto& text : sketch.texts)
      if (!text.position.allFinite() || !std::isfinite(text.fontSize) || !std::isfinite(text.angle))
        __builtin_trap();
    if (!std::isfinite(sketch.width) || !std::isfinite(sketch.height) ||
        !std::isfinite(sketch.pixelsPerUnit))
      __builtin_trap();
  } catch (const sc::geometry::InputError&) {
  }
  return 0;
}
