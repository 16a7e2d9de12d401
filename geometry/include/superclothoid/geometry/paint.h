#pragma once
// How a drawn element looks, as SVG resolves it (SVG 1.1 sections 11.2-11.4, 14.5; CSS
// inheritance through groups). The SVG reader fills it (fitting/sketch.h), the pipeline
// carries it to the trajectory and the renderer draws with it (docs/DESIGN.md, 10).

#include <optional>
#include <string>

namespace sc::geometry {

enum class LineCap { Butt, Round, Square };
enum class LineJoin { Miter, Round, Bevel };

struct Paint {
  std::optional<std::string> fill;    // "#rrggbb"; std::nullopt: no fill
  double fillOpacity = 1.0;           // 0..1
  bool evenOdd = false;               // fill-rule: evenodd (else nonzero)
  std::optional<std::string> stroke;  // "#rrggbb"; std::nullopt: no stroke
  double strokeOpacity = 1.0;         // 0..1
  double strokeWidth = 1.0;           // rendered-page px
  LineCap cap = LineCap::Butt;
  LineJoin join = LineJoin::Miter;
  double miterLimit = 4.0;
  double opacity = 1.0;  // the element's own opacity times its groups' (0..1)

  bool hasFill() const { return fill && fillOpacity * opacity > 0.0; }
  bool hasStroke() const { return stroke && strokeOpacity * opacity > 0.0 && strokeWidth > 0.0; }
};

// "butt" | "round" | "square" and "miter" | "round" | "bevel" (std::nullopt otherwise).
inline std::optional<LineCap> parseLineCap(const std::string& s) {
  if (s == "butt") return LineCap::Butt;
  if (s == "round") return LineCap::Round;
  if (s == "square") return LineCap::Square;
  return std::nullopt;
}
inline std::optional<LineJoin> parseLineJoin(const std::string& s) {
  if (s == "miter" || s == "miter-clip" || s == "arcs") return LineJoin::Miter;
  if (s == "round") return LineJoin::Round;
  if (s == "bevel") return LineJoin::Bevel;
  return std::nullopt;
}
inline const char* lineCapName(LineCap c) {
  return c == LineCap::Round ? "round" : c == LineCap::Square ? "square" : "butt";
}
inline const char* lineJoinName(LineJoin j) {
  return j == LineJoin::Round ? "round" : j == LineJoin::Bevel ? "bevel" : "miter";
}

}  // namespace sc::geometry
