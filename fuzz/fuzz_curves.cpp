// libFuzzer target: the curves-file reader (geometry/curves_file.h, docs/FORMATS.md "Curves
// file"). A document is read or refused with an InputError; what is read is finite, written
// back and read again to the same curves, and evaluates to finite points.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "superclothoid/geometry/curves_file.h"

namespace sc {
using namespace sc::geometry;
}  // namespace sc

namespace {

// The total turning int |kappa| ds (clothoid: a bound from the nodal curvatures; polyline: the
// joint angles). Above kMaxTurning the curve's evaluation and bounding box are skipped: their
// time grows with the turning (issue 19: kappa 1e7 > 60 s) and the lead adds a limit for it;
// below, a unit stays well under a second under ASan.
constexpr double kMaxTurning = 1e4;  // rad

double turningBound(const sc::AngleBasisCurve& curve) {
  const auto& c = curve.coordinates();
  const auto& l = curve.lengths();
  double total = 0.0;
  for (std::size_t e = 0; e < l.size(); ++e) switch (curve.model()) {
      case sc::CurveModel::Clothoid:
        total += l[e] * std::max(std::abs(c[e]), std::abs(c[e + 1]));
        break;
      case sc::CurveModel::Arcs: total += l[e] * std::abs(c[e]); break;
      case sc::CurveModel::Polyline:
        if (e > 0) total += std::abs(c[e - 1]);
        break;
    }
  return total + std::abs(curve.startAngle());
}

bool sameCurve(const sc::AngleBasisCurve& a, const sc::AngleBasisCurve& b) {
  return a.model() == b.model() && a.origin() == b.origin() && a.startAngle() == b.startAngle() &&
         a.lengths() == b.lengths() && a.coordinates() == b.coordinates();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  sc::CurvesDocument document;
  try {
    const auto doc = sc::JsonView::parseString(text, "fuzz-curves.json");
    document = sc::parseCurvesDocument(doc.root());
  } catch (const sc::InputError&) {
    return 0;
  }
  if (!std::isfinite(document.width) || !std::isfinite(document.height)) __builtin_trap();
  // Written and read again: the same curves (the writer's numbers are exact doubles).
  const std::string written = sc::toJson(document).dump();
  const auto again = sc::JsonView::parseString(written, "written.json");
  const sc::CurvesDocument reread = sc::parseCurvesDocument(again.root());
  if (reread.curves.size() != document.curves.size()) __builtin_trap();
  for (std::size_t i = 0; i < document.curves.size(); ++i) {
    const auto& curve = document.curves[i].curve;
    if (!sameCurve(curve, reread.curves[i].curve)) __builtin_trap();
    if (!(curve.length() > 0.0) || !std::isfinite(curve.length())) __builtin_trap();
    if (curve.elementCount() > 10000 || !(turningBound(curve) <= kMaxTurning)) continue;
    for (const auto& p : curve.sample(9))
      if (!p.allFinite()) __builtin_trap();
    const auto box = curve.boundingBox();
    if (!box.min.allFinite() || !box.max.allFinite()) __builtin_trap();
  }
  return 0;
}
