// libFuzzer target: the JSON sketch reader, and the fitter on what it reads (bounded size).
#include <cstddef>
#include <cstdint>
#include <string>

#include "superclothoid/fitting/fit.h"
#include "superclothoid/fitting/sketch.h"

// The libraries this program uses, under the sc:: names it writes.
namespace sc {
using namespace sc::geometry;
using namespace sc::fitting;
}  // namespace sc

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto doc = sc::JsonView::parseString(text, "fuzz.json");
    const sc::Sketch sketch = sc::parseSketchJson(doc.root());
    sc::FitOptions options;
    options.maxSegments = 4;  // keep each input fast
    for (const auto& stroke : sketch.strokes) {
      if (stroke.points.size() > 2000) continue;
      const sc::StrokeFit fit = sc::fitStroke(stroke.points, options, stroke.closed);
      if (fit.status != sc::FitStatus::Skipped && !(fit.rmsError >= 0.0)) __builtin_trap();
    }
  } catch (const sc::geometry::InputError&) {
  }
  return 0;
}
