#pragma once
// Internals of the SVG reader (docs/FORMATS.md, SVG sketches):
//   svg_path.cpp   numbers, lengths, transforms (SVG 1.1 section 7.6) and the flattening of
//                  path data (section 8.3, arcs after appendix F.6) and basic shapes (9);
//   svg_style.cpp  colours (CSS Color 3, the 147 named colours) and the style cascade
//                  (presentation attributes < style attribute, inheritance through groups);
//   svg.cpp        the document: page and units, the walk, hidden elements, use, text.
#include <cmath>
#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Dense>
#include <pugixml.hpp>

#include "superclothoid/fitting/sketch.h"

namespace sc::fitting::svg {

// Guards against adversarial files (fuzzing): flattening stops being meaningful long before.
constexpr std::size_t kMaxPointsPerDocument = 4'000'000;
constexpr int kMaxPiecesPerCurve = 4096;
constexpr int kMaxDepth = 256;
constexpr std::size_t kMaxElementVisits = 1'000'000;  // elements walked, clones included
// A coordinate, stroke width or font size beyond this on the rendered page is an error.
constexpr double kMaxPagePx = 1e15;

struct Affine {
  Eigen::Matrix2d a = Eigen::Matrix2d::Identity();
  Vec2 b{0, 0};
  Vec2 operator()(const Vec2& p) const { return a * p + b; }
  Affine then(const Affine& inner) const {  // this * inner
    Affine r;
    r.a = a * inner.a;
    r.b = a * inner.b + b;
    return r;
  }
  double maxScale() const {
    const Eigen::JacobiSVD<Eigen::Matrix2d> svd(a);
    return svd.singularValues()[0];
  }
  // The length scale of the map: sqrt |det|, the factor stroke widths and font sizes take.
  double areaScale() const { return std::sqrt(std::abs(a.determinant())); }
};

// Errors, numbers, lengths and the document's point budget.
class Context {
 public:
  explicit Context(std::string source) : source_(std::move(source)) {}
  const std::string& source() const { return source_; }
  [[noreturn]] void fail(const std::string& where, const std::string& what) const;
  void addPoints(std::size_t count, const std::string& where);

  // One SVG number at text[pos...]; false when none is there. Out of range: an error.
  bool scanNumber(std::string_view text, std::size_t& pos, double& value,
                  const std::string& where) const;
  std::vector<double> numberList(std::string_view text, const std::string& where) const;
  // A length in user units: a number with an optional unit (px or none; pt, pc, mm, cm, in at
  // 96 px per inch). `%` takes `percentOf` (nullopt: refused).
  double length(std::string_view text, const std::string& where,
                std::optional<double> percentOf = std::nullopt) const;
  Affine transform(std::string_view text, const std::string& where) const;

 private:
  std::string source_;
  std::size_t total_ = 0;
};

// ---- the page (svg_page.cpp) ------------------------------------------------------------

struct Page {
  Affine canvas;                     // user units -> page px
  double width = 0.0, height = 0.0;  // page px, 0 when unknown
  double pixelsPerUnit = 1.0;
  Vec2 viewport{0, 0};  // user units: what percentages refer to
};
Page readPage(const Context& ctx, const pugi::xml_node& root, const std::string& where);

// ---- flattening (svg_path.cpp) ----------------------------------------------------------

struct Subpath {
  std::vector<Vec2> points;  // user units
  bool closed = false;
  int index = 0;  // counts every subpath of the path data, kept or not (names "id.<index>")
};
// `tol`: largest chord error, user units. Path data must start with a moveto.
std::vector<Subpath> flattenPath(Context& ctx, std::string_view d, double tol,
                                 const std::string& where);
std::vector<Vec2> flattenEllipse(Context& ctx, const Vec2& centre, double rx, double ry, double tol,
                                 const std::string& where);
// A rectangle with corner radii rx, ry (already clamped to half the sides; 0: sharp).
std::vector<Vec2> flattenRect(Context& ctx, double x, double y, double w, double h, double rx,
                              double ry, double tol, const std::string& where);

// ---- style (svg_style.cpp) ---------------------------------------------------------------

// A colour with its alpha (rgba(), #rrggbbaa), or currentColor, or none.
struct PaintValue {
  enum class Kind { None, Colour, CurrentColour } kind = Kind::None;
  std::string hex;  // "#rrggbb" for Kind::Colour
  double alpha = 1.0;
};
// CSS colour syntax: #rgb, #rgba, #rrggbb, #rrggbbaa, rgb(), rgba() (numbers or
// percentages), the 147 named colours, transparent, currentColor. std::nullopt: not a colour.
std::optional<PaintValue> parseColour(std::string_view text);

// The computed style of an element as far as the sketch needs it (SVG 1.1 chapters 11, 10,
// 14.5). Lengths are in the element's user units.
struct Style {
  // Inherited properties.
  PaintValue fill{PaintValue::Kind::Colour, "#000000", 1.0};  // SVG's initial fill is black
  double fillOpacity = 1.0;
  bool evenOdd = false;
  PaintValue stroke;  // initial: none
  double strokeOpacity = 1.0;
  double strokeWidth = 1.0;
  LineCap cap = LineCap::Butt;
  LineJoin join = LineJoin::Miter;
  double miterLimit = 4.0;
  PaintValue colour{PaintValue::Kind::Colour, "#000000", 1.0};  // the `color` property
  std::string visibility = "visible";
  double fontSize = 16.0;
  std::string fontFamily = "sans-serif";
  bool bold = false, italic = false;
  std::string anchor = "start";
  // Not inherited, accumulated: the product of the opacities of the element and its groups.
  double opacity = 1.0;
};

// The declarations of an element: presentation attributes, overridden by the `style`
// attribute (SVG 1.1 section 6.4).
struct Declaration {
  std::string value;
  bool inStyle = false;  // from style="..." (for messages: "style fill" or "attribute fill")
};
using Declarations = std::map<std::string, Declaration>;

// The rules of the document's <style> elements (CSS 2.1) with simple selectors: a type or
// `*`, classes and an id (`path`, `.st0`, `#stem`, `g.leaf`, lists with commas). Rules with
// other selectors (combinators, attributes, pseudo-classes) and @-rules are left out.
class StyleSheet {
 public:
  void add(std::string_view css);
  // Adds the declarations of the matching rules to `props`, by specificity, then in order.
  void apply(const pugi::xml_node& node, Declarations& props) const;
  std::size_t size() const { return rules_.size(); }

 private:
  struct Rule {
    std::string tag;  // "" or "*": any
    std::vector<std::string> classes;
    std::string id;
    int specificity = 0;  // CSS 2.1 section 6.4.3: 100 per id, 10 per class, 1 per type
    int order = 0;
    std::vector<std::pair<std::string, std::string>> declarations;
  };
  std::vector<Rule> rules_;
};

// Presentation attributes < the style sheet's rules < the style attribute.
Declarations declarations(const pugi::xml_node& node, const StyleSheet* sheet = nullptr);
// "path 'x' (line 3) attribute fill" or "path 'x' (line 3) style fill".
std::string describeProperty(const std::string& where, const Declarations& props,
                             const std::string& name);

// A paint server `url(#id)` seen as one flat colour (the gradient's stops averaged); nullopt
// when the id is not a gradient.
using GradientLookup = std::function<std::optional<PaintValue>(const std::string& id)>;

// The style of an element from its declarations and its parent's style. Bad values of
// numeric properties and unknown colours are errors naming `where` and the property.
Style cascade(const Context& ctx, const Declarations& props, const Style& parent,
              const std::string& where, const GradientLookup& gradient, double viewportDiagonal);

// A resolved paint: std::nullopt for none; the alpha goes to `opacity`.
std::optional<std::string> resolvePaint(const PaintValue& value, const Style& style,
                                        double& opacity);

}  // namespace sc::fitting::svg
