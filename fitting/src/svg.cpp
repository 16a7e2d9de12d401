// SVG sketches: the page and its units, the walk through the document, hidden elements,
// <use> clones and <text> (docs/FORMATS.md, SVG sketches). Everything is converted to
// rendered-page pixels (CSS px, 96 per inch) through the root's viewBox and
// preserveAspectRatio (SVG 1.1 section 7.8). Numbers and flattening: svg_path.cpp; colours
// and the style cascade: svg_style.cpp.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "sketch_roles.h"
#include "svg_internal.h"

namespace sc::fitting {
using namespace sc::geometry;
namespace {
using namespace svg;

// The strokes of a <use> clone all take the use element's origin and name.
struct Clone {
  SketchOrigin origin;
  std::string name;
  int next = 0;  // strokes made so far (names "use1", "use1.1", ...)
  std::map<std::string, int> counts;
};

// What flows down the tree.
struct Frame {
  Affine xf;  // user units of the element -> page px
  Style style;
  std::optional<std::string> role;
  std::string layer;
  std::string hiddenBy;  // why an ancestor hides everything below it ("" when none does)
  Clone* clone = nullptr;
};

std::string localName(const pugi::xml_node& node) {
  std::string name = node.name();
  const auto colon = name.find(':');
  return colon == std::string::npos ? name : name.substr(colon + 1);
}

// Inkscape's and Sodipodi's own elements (namedview, path-effect, ...) draw nothing.
bool isEditorElement(const pugi::xml_node& node) {
  const std::string name = node.name();
  return name.rfind("inkscape:", 0) == 0 || name.rfind("sodipodi:", 0) == 0;
}

std::string href(const pugi::xml_node& node) {
  for (const pugi::xml_attribute& a : node.attributes()) {
    const std::string name = a.name();
    if (name == "href" || (name.size() > 5 && name.ends_with(":href"))) return a.value();
  }
  return "";
}

// XML whitespace handling of text without xml:space="preserve" (SVG 1.1 section 10.15).
std::string collapseSpace(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '\n' || c == '\r') continue;
    if (c == '\t') c = ' ';
    if (c == ' ' && (out.empty() || out.back() == ' ')) continue;
    out += c;
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

class SvgReader {
 public:
  explicit SvgReader(std::string source) : ctx_(std::move(source)) {}

  Sketch read(const std::string& text) {
    for (std::size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n') newlines_.push_back(static_cast<std::ptrdiff_t>(i));
    pugi::xml_document doc;
    const pugi::xml_parse_result parsed =
        doc.load_buffer(text.data(), text.size(), pugi::parse_default, pugi::encoding_utf8);
    if (!parsed)
      ctx_.fail("line " + std::to_string(lineOf(parsed.offset)),
                std::string("XML error: ") + parsed.description());
    const pugi::xml_node root = doc.document_element();
    if (localName(root) != "svg")
      ctx_.fail("<" + std::string(root.name()) + ">", "the root element is not <svg>");
    // Every id of the document (the first element with an id wins), iteratively: a deep file
    // must not overflow the stack here.
    for (pugi::xml_node n = root; n;) {
      if (n.type() == pugi::node_element) {
        const std::string id = n.attribute("id").value();
        if (!id.empty()) ids_.emplace(id, n);
        if (localName(n) == "style")
          for (pugi::xml_node t = n.first_child(); t; t = t.next_sibling())
            if (t.type() == pugi::node_pcdata || t.type() == pugi::node_cdata)
              sheet_.add(t.value());
      }
      if (n.first_child()) {
        n = n.first_child();
        continue;
      }
      while (n && n != root && !n.next_sibling()) n = n.parent();
      n = n == root ? pugi::xml_node() : n.next_sibling();
    }
    Frame frame;
    const std::string where = "svg (line " + std::to_string(lineOf(root)) + ")";
    const Page pg = readPage(ctx_, root, where);
    frame.xf = pg.canvas;
    sketch_.width = pg.width;
    sketch_.height = pg.height;
    sketch_.pixelsPerUnit = pg.pixelsPerUnit;
    viewport_ = pg.viewport;
    diagonal_ = pg.viewport.norm() / std::sqrt(2.0);  // SVG 1.1 section 7.10
    const Declarations props = declarations(root, &sheet_);
    frame.style = cascade(ctx_, props, Style{}, where, gradientLookup(), diagonal_);
    frame.role = role(root, where);
    if (auto it = props.find("display"); it != props.end() && it->second.value == "none")
      frame.hiddenBy = "display:none on the root svg";
    for (pugi::xml_node child = root.first_child(); child; child = child.next_sibling())
      if (child.type() == pugi::node_element && localName(child) == "namedview")
        if (auto colour = child.attribute("pagecolor")) pageColour(colour.value(), child);
    children(root, frame, 0);
    return std::move(sketch_);
  }

 private:
  int lineOf(std::ptrdiff_t offset) const {
    if (offset < 0) return 0;
    return static_cast<int>(std::upper_bound(newlines_.begin(), newlines_.end(), offset) -
                            newlines_.begin()) +
           1;
  }
  int lineOf(const pugi::xml_node& node) const { return lineOf(node.offset_debug()); }

  // ---- the page colour --------------------------------------------------------------------

  void pageColour(const std::string& value, const pugi::xml_node& node) {
    const auto c = parseColour(value);
    if (!c || c->kind != PaintValue::Kind::Colour)
      ctx_.fail(
          "sodipodi:namedview (line " + std::to_string(lineOf(node)) + ") attribute pagecolor",
          "unknown colour '" + value + "'");
    sketch_.pageColor = c->hex;
  }

  // ---- style helpers ----------------------------------------------------------------------

  GradientLookup gradientLookup() {
    return [this](const std::string& id) -> std::optional<PaintValue> {
      pugi::xml_node g;
      if (auto it = ids_.find(id); it != ids_.end()) g = it->second;
      const std::string tag = g ? localName(g) : "";
      if (tag != "linearGradient" && tag != "radialGradient") return std::nullopt;
      // Inkscape keeps the stops in a gradient the others refer to (xlink:href).
      for (int hops = 0; hops < 16 && g; ++hops) {
        double rgb[3] = {0, 0, 0}, alpha = 0.0;
        int stops = 0;
        for (pugi::xml_node s = g.child("stop"); s; s = s.next_sibling("stop")) {
          const Declarations props = declarations(s, &sheet_);
          const std::string where = briefly(s);
          PaintValue c{PaintValue::Kind::Colour, "#000000", 1.0};
          if (auto it = props.find("stop-color"); it != props.end()) {
            const auto parsed = parseColour(it->second.value);
            if (!parsed)
              ctx_.fail(describeProperty(where, props, "stop-color"),
                        "unknown colour '" + it->second.value + "'");
            if (parsed->kind == PaintValue::Kind::Colour) c = *parsed;  // currentColor: black
          }
          double opacity = c.alpha;
          if (auto it = props.find("stop-opacity"); it != props.end())
            opacity *=
                ctx_.length(it->second.value, describeProperty(where, props, "stop-opacity"), 1.0);
          opacity = std::clamp(opacity, 0.0, 1.0);
          for (int k = 0; k < 3; ++k) rgb[k] += std::stoi(c.hex.substr(1 + 2 * k, 2), nullptr, 16);
          alpha += opacity;
          ++stops;
        }
        if (stops > 0) {
          // Flat approximation of the gradient: the average of its stops.
          std::string hex = "#";
          static const char* digits = "0123456789abcdef";
          for (double c : rgb) {
            const int v = static_cast<int>(std::lround(c / stops));
            hex += digits[(v >> 4) & 15];
            hex += digits[v & 15];
          }
          return PaintValue{PaintValue::Kind::Colour, hex, alpha / stops};
        }
        const std::string next = href(g);
        if (next.size() < 2 || next[0] != '#') break;
        auto it = ids_.find(next.substr(1));
        g = it == ids_.end() ? pugi::xml_node() : it->second;
      }
      return PaintValue{};  // a gradient without stops paints nothing (SVG 1.1 section 13.2.4)
    };
  }

  std::optional<std::string> role(const pugi::xml_node& node, const std::string& where) const {
    const pugi::xml_attribute a = node.attribute("data-role");
    if (!a) return std::nullopt;
    const std::string value = a.value();
    if (!isSketchRole(value)) ctx_.fail(where, "data-role \"" + value + "\": " + kSketchRolesText);
    return value;
  }

  Paint paint(const Style& style, const Affine& xf, const std::string& where) const {
    Paint p;
    p.fillOpacity = style.fillOpacity;
    p.fill = resolvePaint(style.fill, style, p.fillOpacity);
    p.evenOdd = style.evenOdd;
    p.strokeOpacity = style.strokeOpacity;
    p.stroke = resolvePaint(style.stroke, style, p.strokeOpacity);
    p.strokeWidth = style.strokeWidth * xf.areaScale();
    if (!std::isfinite(p.strokeWidth) || p.strokeWidth > kMaxPagePx)
      ctx_.fail(where + " stroke-width", "is beyond 1e15 px on the page after the transform");
    p.cap = style.cap;
    p.join = style.join;
    p.miterLimit = style.miterLimit;
    p.opacity = style.opacity;
    return p;
  }

  // Why a drawable element is left out, or "" when it is drawn.
  std::string hiddenReason(const Frame& f, const Paint& p, bool canFill) const {
    if (!f.hiddenBy.empty()) return f.hiddenBy;
    if (f.role && *f.role == "hidden") return "data-role hidden";
    if (f.style.visibility != "visible") return "visibility:" + f.style.visibility;
    if (!(f.style.opacity > 0.0)) return "opacity 0";
    if (!(canFill && p.hasFill()) && !p.hasStroke())
      return canFill ? "nothing to paint (no fill and no stroke, or both transparent)"
                     : "nothing to paint (a line without a stroke)";
    return "";
  }

  std::string unique(std::string name) {
    if (names_.insert(name).second) return name;
    for (int k = 2;; ++k)
      if (names_.insert(name + "~" + std::to_string(k)).second)
        return name + "~" + std::to_string(k);
  }

  // "path 'stem' (line 12)" before the element's ordinal is known.
  std::string briefly(const pugi::xml_node& node) const {
    const std::string id = node.attribute("id").value();
    return localName(node) + (id.empty() ? "" : " '" + id + "'") + " (line " +
           std::to_string(lineOf(node)) + ")";
  }

  // ---- the walk ---------------------------------------------------------------------------

  void children(const pugi::xml_node& node, const Frame& frame, int depth) {
    for (pugi::xml_node child = node.first_child(); child; child = child.next_sibling())
      if (child.type() == pugi::node_element) element(child, frame, depth + 1, false);
  }

  double attr(const pugi::xml_node& node, const char* name, const std::string& where,
              std::optional<double> percentOf, double fallback = 0.0) const {
    const pugi::xml_attribute a = node.attribute(name);
    if (!a) return fallback;
    return ctx_.length(a.value(), where + " attribute " + name, percentOf);
  }

  void element(const pugi::xml_node& node, const Frame& parent, int depth, bool referenced) {
    if (depth > kMaxDepth)
      ctx_.fail(briefly(node), "elements nested deeper than " + std::to_string(kMaxDepth));
    if (++visits_ > kMaxElementVisits)
      ctx_.fail(briefly(node), "more than " + std::to_string(kMaxElementVisits) +
                                   " elements to draw (use clones included)");
    if (isEditorElement(node)) return;
    const std::string tag = localName(node);
    static const char* kSkipped[] = {"defs",    "clipPath", "mask",           "marker",
                                     "pattern", "metadata", "title",          "desc",
                                     "style",   "script",   "linearGradient", "radialGradient",
                                     "filter",  "tspan",    "textPath",       "stop"};
    if (std::find(std::begin(kSkipped), std::end(kSkipped), tag) != std::end(kSkipped)) return;
    // Drawn content the sketch cannot hold: said in the hidden list, not silently dropped.
    if (tag == "foreignObject" || tag == "flowRoot") {
      sketch_.hidden.push_back(briefly(node) + ": " +
                               (tag == "flowRoot" ? "flowed text is not read (Inkscape: Text > "
                                                    "Convert to Text)"
                                                  : tag + " is not read"));
      return;
    }
    if (tag == "symbol" && !referenced) return;  // symbols are drawn only through <use>
    // Who this is: its own origin (for messages), and the origin its strokes carry.
    const std::string id = node.attribute("id").value();
    SketchOrigin self;
    self.tag = tag;
    self.line = lineOf(node);
    self.layer = parent.layer;
    std::string where;
    SketchOrigin origin;
    std::string name;
    if (parent.clone) {
      const int ordinal = ++parent.clone->counts[tag];
      self.element = id.empty() ? tag + std::to_string(ordinal) : id;
      origin = parent.clone->origin;
      where = self.describe() + " in " + origin.describe();
    } else {
      const int ordinal = ++counts_[tag];
      self.element = id.empty() ? tag + std::to_string(ordinal) : id;
      origin = self;
      name = self.element;
      where = self.describe();
    }
    Frame frame = parent;
    if (auto t = node.attribute("transform")) {
      frame.xf = parent.xf.then(ctx_.transform(t.value(), where + " attribute transform"));
      if (!frame.xf.a.allFinite() || !frame.xf.b.allFinite())
        ctx_.fail(where + " attribute transform", "is not finite once composed with its groups'");
    }
    const Declarations props = declarations(node, &sheet_);
    frame.style = cascade(ctx_, props, parent.style, where, gradientLookup(), diagonal_);
    // An image's data-role may also say "clean-plate" (the photo without its traced parts).
    const bool cleanPlate =
        tag == "image" && std::string(node.attribute("data-role").value()) == "clean-plate";
    if (!cleanPlate)
      if (auto r = role(node, where)) frame.role = r;
    if (frame.hiddenBy.empty())
      if (auto it = props.find("display"); it != props.end() && it->second.value == "none")
        frame.hiddenBy = "display:none";
    if (tag == "g" && std::string(node.attribute("inkscape:groupmode").value()) == "layer") {
      const std::string label = node.attribute("inkscape:label").value();
      frame.layer = label.empty() ? self.element : label;
    }
    const bool ownDisplayNone = frame.hiddenBy == "display:none" && parent.hiddenBy.empty();

    if (tag == "g" || tag == "svg" || tag == "a" || tag == "switch" || tag == "symbol") {
      // Below a hidden group, each element is listed with the group that hides it.
      if (ownDisplayNone)
        frame.hiddenBy = tag == "g" && frame.layer != parent.layer
                             ? "display:none (hidden layer '" + frame.layer + "')"
                             : "display:none on " + where;
      children(node, frame, depth);
      return;
    }
    if (tag == "use") {
      use(node, frame, self, where, depth);
      return;
    }
    if (tag == "text") {
      text(node, frame, origin, where);
      return;
    }
    if (tag == "image") {
      image(node, frame, origin, where);
      return;
    }
    static const char* kShapes[] = {"path", "polyline", "polygon", "line",
                                    "rect", "circle",   "ellipse"};
    if (std::find(std::begin(kShapes), std::end(kShapes), tag) == std::end(kShapes))
      return;  // other elements draw nothing
    const Paint look = paint(frame.style, frame.xf, where);
    if (const std::string why = hiddenReason(frame, look, tag != "line"); !why.empty()) {
      sketch_.hidden.push_back(where + ": " + why);
      return;
    }
    shape(node, tag, frame, look, origin, name, where);
  }

  void shape(const pugi::xml_node& node, const std::string& tag, const Frame& frame,
             const Paint& look, const SketchOrigin& origin, const std::string& name,
             const std::string& where) {
    const double tol = kSvgFlatteningTolerance / std::max(frame.xf.maxScale(), 1e-300);
    const double vw = viewport_.x(), vh = viewport_.y();
    std::vector<Subpath> parts;
    std::string geometry = where;  // the attribute the points come from, for messages
    if (tag == "path") {
      geometry = where + " attribute d";
      parts = flattenPath(ctx_, node.attribute("d").value(), tol, geometry);
    } else if (tag == "polyline" || tag == "polygon") {
      geometry = where + " attribute points";
      const std::vector<double> v = ctx_.numberList(node.attribute("points").value(), geometry);
      if (v.size() % 2 != 0)
        ctx_.fail(geometry, "expected an even count of numbers, got " + std::to_string(v.size()));
      ctx_.addPoints(v.size() / 2, geometry);
      Subpath s;
      for (std::size_t i = 0; i + 1 < v.size(); i += 2) s.points.emplace_back(v[i], v[i + 1]);
      s.closed = tag == "polygon";
      if (s.closed && s.points.size() >= 2 && s.points.back() != s.points.front())
        s.points.push_back(s.points.front());
      parts.push_back(std::move(s));
    } else if (tag == "line") {
      const Vec2 a(attr(node, "x1", where, vw), attr(node, "y1", where, vh));
      const Vec2 b(attr(node, "x2", where, vw), attr(node, "y2", where, vh));
      ctx_.addPoints(2, where);
      parts.push_back({{a, b}, false, 0});
    } else if (tag == "rect") {
      const double x = attr(node, "x", where, vw), y = attr(node, "y", where, vh);
      const double w = attr(node, "width", where, vw), h = attr(node, "height", where, vh);
      if (!(w > 0.0) || !(h > 0.0)) return;  // SVG: a zero-size rect is not rendered
      // SVG 1.1 section 9.2: a missing radius takes the other's value; both clamp to half.
      std::optional<double> rx, ry;
      if (node.attribute("rx")) rx = attr(node, "rx", where, vw);
      if (node.attribute("ry")) ry = attr(node, "ry", where, vh);
      if ((rx && *rx < 0.0) || (ry && *ry < 0.0)) ctx_.fail(where, "rx and ry must be >= 0");
      const double rxv = std::min(rx.value_or(ry.value_or(0.0)), w / 2);
      const double ryv = std::min(ry.value_or(rx.value_or(0.0)), h / 2);
      parts.push_back({flattenRect(ctx_, x, y, w, h, rxv, ryv, tol, where), true, 0});
    } else if (tag == "circle" || tag == "ellipse") {
      const double diag = diagonal_;
      const double rx =
          tag == "circle" ? attr(node, "r", where, diag) : attr(node, "rx", where, vw);
      const double ry = tag == "circle" ? rx : attr(node, "ry", where, vh);
      if (!(rx > 0.0) || !(ry > 0.0)) return;  // SVG: not rendered
      const Vec2 c(attr(node, "cx", where, vw), attr(node, "cy", where, vh));
      parts.push_back({flattenEllipse(ctx_, c, rx, ry, tol, where), true, 0});
    }
    const int order = order_++;
    for (Subpath& part : parts) {
      if (part.points.size() < 2) continue;
      SketchStroke stroke;
      for (Vec2& p : part.points) {
        p = frame.xf(p);
        if (!p.allFinite() || std::abs(p.x()) > kMaxPagePx || std::abs(p.y()) > kMaxPagePx)
          ctx_.fail(geometry, "a point lies beyond 1e15 px on the page after the transform");
      }
      if (frame.clone) {
        const int k = frame.clone->next++;
        stroke.name = frame.clone->name + (k == 0 ? "" : "." + std::to_string(k));
        stroke.subpath = k;
      } else {
        stroke.name = part.index == 0 ? name : name + "." + std::to_string(part.index);
        stroke.subpath = part.index;
      }
      stroke.name = unique(stroke.name);
      stroke.points = std::move(part.points);
      stroke.closed = part.closed;
      stroke.paint = look;
      if (look.hasStroke()) {
        stroke.color = look.stroke;
        stroke.width = look.strokeWidth;
      }
      stroke.role = frame.role;
      stroke.origin = origin;
      stroke.order = order;
      sketch_.strokes.push_back(std::move(stroke));
    }
  }

  // <image>: a photograph (x, y, width, height in user units, SVG 1.1 section 5.7), placed
  // through the transforms; only translations and scalings keep it a rectangle of the page.
  void image(const pugi::xml_node& node, const Frame& frame, const SketchOrigin& origin,
             const std::string& where) {
    if (!frame.hiddenBy.empty() || (frame.role && *frame.role == "hidden") ||
        frame.style.visibility != "visible" || !(frame.style.opacity > 0.0)) {
      sketch_.hidden.push_back(where + ": " +
                               (frame.hiddenBy.empty() ? "hidden image" : frame.hiddenBy));
      return;
    }
    SketchImage im;
    im.href = href(node);
    if (im.href.empty()) ctx_.fail(where, "an image without href");
    const double vw = viewport_.x(), vh = viewport_.y();
    const double x = attr(node, "x", where, vw), y = attr(node, "y", where, vh);
    const double w = attr(node, "width", where, vw), h = attr(node, "height", where, vh);
    if (!(w > 0.0) || !(h > 0.0)) {
      sketch_.hidden.push_back(where + ": an image of zero size");
      return;
    }
    constexpr double kShear = 1e-9;  // relative: a rotated or skewed image has off-diagonals
    if (std::abs(frame.xf.a(0, 1)) > kShear * frame.xf.maxScale() ||
        std::abs(frame.xf.a(1, 0)) > kShear * frame.xf.maxScale())
      ctx_.fail(where + " attribute transform",
                "a rotated or skewed image is not supported (only translate and scale)");
    const Vec2 a = frame.xf(Vec2(x, y)), b = frame.xf(Vec2(x + w, y + h));
    im.min = a.cwiseMin(b);
    im.max = a.cwiseMax(b);
    if (!im.min.allFinite() || !im.max.allFinite())
      ctx_.fail(where, "the image's place on the page is not finite");
    const std::string aspect = node.attribute("preserveAspectRatio").value();
    im.keepAspect = aspect.rfind("none", 0) != 0;
    im.role = std::string(node.attribute("data-role").value()) == "clean-plate"
                  ? std::optional<std::string>("clean-plate")
                  : frame.role;
    im.origin = origin;
    im.order = order_++;
    sketch_.images.push_back(std::move(im));
  }

  // <use>: the referenced element drawn as a child of the use, moved by x, y (SVG 1.1
  // section 5.6); its style inherits from the use element.
  void use(const pugi::xml_node& node, Frame frame, const SketchOrigin& self,
           const std::string& where, int depth) {
    const std::string ref = href(node);
    if (ref.empty()) {
      sketch_.hidden.push_back(where + ": no href");
      return;
    }
    if (ref[0] != '#')
      ctx_.fail(where + " attribute href",
                "\"" + ref + "\": only references into the same file (#id) are supported");
    const auto it = ids_.find(ref.substr(1));
    if (it == ids_.end())
      ctx_.fail(where + " attribute href", "\"" + ref + "\": no element has this id");
    const pugi::xml_node target = it->second;
    for (pugi::xml_node up = node; up; up = up.parent())
      if (up == target)
        ctx_.fail(where + " attribute href", "\"" + ref + "\" contains the use element itself");
    if (std::find(active_.begin(), active_.end(), target) != active_.end())
      ctx_.fail(where + " attribute href", "\"" + ref + "\" refers back to itself through use");
    Affine shift;
    shift.b = Vec2(attr(node, "x", where, viewport_.x()), attr(node, "y", where, viewport_.y()));
    frame.xf = frame.xf.then(shift);
    Clone clone;
    if (!frame.clone) {
      clone.origin = self;
      clone.name = self.element;
      frame.clone = &clone;
    }
    active_.push_back(target);
    element(target, frame, depth + 1, true);
    active_.pop_back();
  }

  // <text> -> SketchText, one per line: the text's own characters and plain tspans join the
  // current line; a tspan with sodipodi:role="line" or its own y starts a new one.
  void text(const pugi::xml_node& node, const Frame& frame, const SketchOrigin& origin,
            const std::string& where) {
    struct Line {
      std::string chars;
      Style style;
      Vec2 at;
      SketchOrigin self;
    };
    auto first = [&](const pugi::xml_node& n, const char* a, double fallback) {
      const pugi::xml_attribute attrib = n.attribute(a);
      if (!attrib) return fallback;
      const std::vector<double> v = ctx_.numberList(attrib.value(), where + " attribute " + a);
      return v.empty() ? fallback : v[0];
    };
    auto position = [&](const pugi::xml_node& n, const Vec2& fallback) {
      return Vec2(first(n, "x", fallback.x()) + first(n, "dx", 0.0),
                  first(n, "y", fallback.y()) + first(n, "dy", 0.0));
    };
    std::vector<Line> lines{{"", frame.style, position(node, Vec2(0, 0)), origin}};
    // The characters of a tspan and its descendants, leaving out display:none ones.
    std::function<void(const pugi::xml_node&, std::string&)> collect = [&](const pugi::xml_node& n,
                                                                           std::string& out) {
      for (pugi::xml_node c = n.first_child(); c; c = c.next_sibling()) {
        if (c.type() == pugi::node_pcdata || c.type() == pugi::node_cdata) {
          out += c.value();
        } else if (c.type() == pugi::node_element &&
                   (localName(c) == "tspan" || localName(c) == "textPath")) {
          const Declarations props = declarations(c, &sheet_);
          if (auto it = props.find("display"); it != props.end() && it->second.value == "none")
            continue;
          collect(c, out);
        }
      }
    };
    for (pugi::xml_node c = node.first_child(); c; c = c.next_sibling()) {
      if (c.type() == pugi::node_pcdata || c.type() == pugi::node_cdata) {
        lines.back().chars += c.value();
        continue;
      }
      if (c.type() != pugi::node_element) continue;
      const std::string tag = localName(c);
      if (tag != "tspan" && tag != "textPath") continue;
      const Declarations props = declarations(c, &sheet_);
      if (auto it = props.find("display"); it != props.end() && it->second.value == "none")
        continue;
      const bool newLine =
          tag == "tspan" &&
          (std::string(c.attribute("sodipodi:role").value()) == "line" || c.attribute("y"));
      if (newLine) {
        SketchOrigin self = origin;
        const std::string at = where + " tspan (line " + std::to_string(lineOf(c)) + ")";
        Line line{"", cascade(ctx_, props, frame.style, at, gradientLookup(), diagonal_),
                  position(c, lines.back().at), self};
        // Inkscape writes the first line's tspan where the text starts: it replaces the
        // empty line the text opened.
        if (collapseSpace(lines.back().chars).empty()) lines.back() = line;
        else lines.push_back(line);
      }
      collect(c, lines.back().chars);
    }
    // A line is hidden as an element is (Inkscape often puts the fill on the tspans); the
    // text is listed as hidden when every line with characters is.
    std::string why;
    std::vector<SketchText> shown;
    const Vec2 xAxis = frame.xf.a.col(0);
    for (const Line& line : lines) {
      SketchText out;
      out.text = collapseSpace(line.chars);
      if (!out.text.empty() && out.text.front() == ' ') out.text.erase(0, 1);
      if (out.text.empty()) continue;
      Frame lineFrame = frame;
      lineFrame.style = line.style;
      out.paint = paint(line.style, frame.xf, where);
      if (const std::string reason = hiddenReason(lineFrame, out.paint, true); !reason.empty()) {
        if (why.empty()) why = reason;
        continue;
      }
      out.position = frame.xf(line.at);
      if (!out.position.allFinite() || out.position.cwiseAbs().maxCoeff() > kMaxPagePx)
        ctx_.fail(where + " attribute x", "the position lies beyond 1e15 px on the page");
      out.angle = std::atan2(xAxis.y(), xAxis.x());
      out.fontSize = line.style.fontSize * frame.xf.areaScale();
      if (!std::isfinite(out.fontSize) || out.fontSize > kMaxPagePx)
        ctx_.fail(where + " font-size", "is beyond 1e15 px on the page after the transform");
      out.fontFamily = line.style.fontFamily;
      out.bold = line.style.bold;
      out.italic = line.style.italic;
      out.anchor = line.style.anchor;
      out.role = frame.role;
      out.origin = origin;
      shown.push_back(std::move(out));
    }
    if (shown.empty()) {
      if (!why.empty()) sketch_.hidden.push_back(where + ": " + why);
      return;
    }
    const int order = order_++;
    for (SketchText& out : shown) {
      out.order = order;
      sketch_.texts.push_back(std::move(out));
    }
  }

  Context ctx_;
  Sketch sketch_;
  std::vector<std::ptrdiff_t> newlines_;
  std::map<std::string, pugi::xml_node> ids_;
  std::map<std::string, int> counts_;
  std::set<std::string> names_;
  StyleSheet sheet_;
  std::vector<pugi::xml_node> active_;  // <use> targets being drawn (recursion guard)
  Vec2 viewport_{0, 0};                 // user units, for percentages
  double diagonal_ = 0.0;
  std::size_t visits_ = 0;
  int order_ = 0;
};

}  // namespace

Sketch parseSvg(const std::string& text, const std::string& source) {
  return SvgReader(source).read(text);
}

}  // namespace sc::fitting
