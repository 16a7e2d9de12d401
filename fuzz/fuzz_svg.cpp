// libFuzzer target: the SVG sketch reader must either return a sketch or throw InputError.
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
    for (const auto& stroke : sketch.strokes)
      for (const auto& p : stroke.points)
        if (!p.allFinite()) __builtin_trap();  // the reader promises finite points
  } catch (const sc::geometry::InputError&) {
  }
  return 0;
}
