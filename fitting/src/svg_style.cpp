// SVG colours and the style cascade: presentation attributes, the style attribute (which
// wins), inheritance through groups (SVG 1.1 sections 6.4, 11.2-11.4, 14.5; CSS Color 3).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "svg_internal.h"

namespace sc::fitting::svg {
namespace {

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  const auto e = s.find_last_not_of(" \t\r\n");
  return b == std::string_view::npos ? std::string() : std::string(s.substr(b, e - b + 1));
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string hexByte(int v) {
  static const char* digits = "0123456789abcdef";
  v = std::clamp(v, 0, 255);
  return std::string{digits[(v >> 4) & 15], digits[v & 15]};
}

bool isHex(std::string_view s) {
  return !s.empty() && s.find_first_not_of("0123456789abcdef") == std::string_view::npos;
}

// A plain number, or nullopt.
std::optional<double> toNumber(std::string_view s) {
  s = std::string_view(s).substr(0, s.size());
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

// rgb(r, g, b), rgba(r, g, b, a), with numbers or percentages, commas or spaces (and "/ a").
std::optional<PaintValue> functional(const std::string& args) {
  std::vector<std::string> parts;
  std::string token;
  for (char c : args) {
    if (c == ',' || c == '/' || std::isspace(static_cast<unsigned char>(c))) {
      if (!token.empty()) parts.push_back(token);
      token.clear();
    } else {
      token += c;
    }
  }
  if (!token.empty()) parts.push_back(token);
  if (parts.size() != 3 && parts.size() != 4) return std::nullopt;
  PaintValue out{PaintValue::Kind::Colour, "#", 1.0};
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const bool percent = parts[i].back() == '%';
    const auto v = toNumber(percent ? std::string_view(parts[i]).substr(0, parts[i].size() - 1)
                                    : std::string_view(parts[i]));
    if (!v) return std::nullopt;
    if (i < 3) out.hex += hexByte(static_cast<int>(std::lround(percent ? *v / 100.0 * 255.0 : *v)));
    else out.alpha = std::clamp(percent ? *v / 100.0 : *v, 0.0, 1.0);
  }
  return out;
}

// Opacity: a number or a percentage, clamped to [0, 1] (CSS Color 3, section 3.2).
double opacityValue(const Context& ctx, const std::string& text, const std::string& where) {
  const bool percent = !text.empty() && text.back() == '%';
  const auto v = toNumber(percent ? std::string_view(text).substr(0, text.size() - 1)
                                  : std::string_view(text));
  if (!v) ctx.fail(where, "expected an opacity between 0 and 1, got '" + text + "'");
  return std::clamp(percent ? *v / 100.0 : *v, 0.0, 1.0);
}

}  // namespace

std::optional<PaintValue> parseColour(std::string_view text) {
  std::string value = lower(trim(text));
  value.erase(
      std::remove_if(value.begin(), value.end(), [](unsigned char c) { return std::isspace(c); }),
      value.end());
  if (value == "currentcolor") return PaintValue{PaintValue::Kind::CurrentColour, "", 1.0};
  if (value == "transparent") return PaintValue{PaintValue::Kind::Colour, "#000000", 0.0};
  if (!value.empty() && value[0] == '#' && isHex(std::string_view(value).substr(1))) {
    const std::string h = value.substr(1);
    auto byte = [](const std::string& two) { return std::stoi(two, nullptr, 16) / 255.0; };
    if (h.size() == 3 || h.size() == 4) {
      std::string full;
      for (char c : h) full += std::string(2, c);
      return PaintValue{PaintValue::Kind::Colour, "#" + full.substr(0, 6),
                        h.size() == 4 ? byte(full.substr(6, 2)) : 1.0};
    }
    if (h.size() == 6 || h.size() == 8)
      return PaintValue{PaintValue::Kind::Colour, "#" + h.substr(0, 6),
                        h.size() == 8 ? byte(h.substr(6, 2)) : 1.0};
    return std::nullopt;
  }
  for (const char* fn : {"rgba(", "rgb("}) {
    const std::string prefix(fn);
    if (value.rfind(prefix, 0) == 0 && value.back() == ')') {
      // Split again from the original text: spaces separate the arguments of CSS Color 4.
      std::string original = lower(trim(text));
      const auto open = original.find('(');
      return functional(original.substr(open + 1, original.size() - open - 2));
    }
  }
  // CSS Color 3, section 4.3: the 147 SVG colour keywords.
  static const std::map<std::string, std::string> kNamed = {
#include "svg_colour_names.inc"
  };
  const auto it = kNamed.find(value);
  if (it != kNamed.end()) return PaintValue{PaintValue::Kind::Colour, it->second, 1.0};
  return std::nullopt;
}

namespace {

// "a: b; c: d" -> [(a, b), (c, d)], names in lower case, !important dropped.
std::vector<std::pair<std::string, std::string>> declarationList(std::string_view text) {
  std::vector<std::pair<std::string, std::string>> out;
  std::stringstream in{std::string(text)};
  std::string decl;
  while (std::getline(in, decl, ';')) {
    const auto colon = decl.find(':');
    if (colon == std::string::npos) continue;
    std::string value = trim(decl.substr(colon + 1));
    if (const auto bang = value.find("!important"); bang != std::string::npos)
      value = trim(value.substr(0, bang));
    out.emplace_back(lower(trim(decl.substr(0, colon))), value);
  }
  return out;
}

}  // namespace

void StyleSheet::add(std::string_view css) {
  std::string text(css);
  for (auto open = text.find("/*"); open != std::string::npos; open = text.find("/*", open)) {
    const auto close = text.find("*/", open + 2);
    text.erase(open, close == std::string::npos ? std::string::npos : close + 2 - open);
  }
  std::size_t pos = 0;
  while (pos < text.size()) {
    const auto open = text.find('{', pos);
    if (open == std::string::npos) break;
    // The block, to its matching brace (an @media block holds rules of its own).
    std::size_t close = open + 1;
    int depth = 1;
    for (; close < text.size(); ++close) {
      depth += text[close] == '{' ? 1 : text[close] == '}' ? -1 : 0;
      if (depth == 0) break;
    }
    const std::string prelude = trim(std::string_view(text).substr(pos, open - pos));
    const std::string body = text.substr(open + 1, close - open - 1);
    pos = close + 1;
    if (prelude.empty() || prelude[0] == '@') continue;
    const auto decls = declarationList(body);
    std::stringstream selectors(prelude);
    std::string selector;
    while (std::getline(selectors, selector, ',')) {
      selector = trim(selector);
      if (selector.empty() || selector.find_first_of(" \t\r\n>+~[]:()") != std::string::npos)
        continue;  // not a simple selector
      Rule rule;
      std::size_t i = 0;
      auto name = [&] {
        const std::size_t start = i;
        while (i < selector.size() && selector[i] != '.' && selector[i] != '#') ++i;
        return selector.substr(start, i - start);
      };
      rule.tag = name();
      if (!rule.tag.empty() && rule.tag != "*") rule.specificity += 1;
      bool valid = true;
      while (i < selector.size()) {
        const char kind = selector[i++];
        const std::string part = name();
        if (part.empty()) valid = false;
        if (kind == '.') {
          rule.classes.push_back(part);
          rule.specificity += 10;
        } else {
          if (!rule.id.empty()) valid = false;
          rule.id = part;
          rule.specificity += 100;
        }
      }
      if (!valid) continue;
      rule.order = static_cast<int>(rules_.size());
      rule.declarations = decls;
      rules_.push_back(std::move(rule));
    }
  }
}

void StyleSheet::apply(const pugi::xml_node& node, Declarations& props) const {
  if (rules_.empty()) return;
  std::string tag = node.name();
  if (const auto colon = tag.find(':'); colon != std::string::npos) tag = tag.substr(colon + 1);
  std::vector<std::string> classes;
  {
    std::stringstream in(node.attribute("class").value());
    std::string c;
    while (in >> c) classes.push_back(c);
  }
  const std::string id = node.attribute("id").value();
  std::vector<const Rule*> matching;
  for (const Rule& rule : rules_) {
    if (!rule.tag.empty() && rule.tag != "*" && rule.tag != tag) continue;
    if (!rule.id.empty() && rule.id != id) continue;
    if (!std::all_of(rule.classes.begin(), rule.classes.end(), [&](const std::string& c) {
          return std::find(classes.begin(), classes.end(), c) != classes.end();
        }))
      continue;
    matching.push_back(&rule);
  }
  std::stable_sort(matching.begin(), matching.end(), [](const Rule* a, const Rule* b) {
    return a->specificity != b->specificity ? a->specificity < b->specificity : a->order < b->order;
  });
  for (const Rule* rule : matching)
    for (const auto& [name, value] : rule->declarations) props[name] = {value, true};
}

Declarations declarations(const pugi::xml_node& node, const StyleSheet* sheet) {
  static const char* kProperties[] = {"fill",           "fill-opacity",    "fill-rule",
                                      "stroke",         "stroke-width",    "stroke-opacity",
                                      "stroke-linecap", "stroke-linejoin", "stroke-miterlimit",
                                      "opacity",        "color",           "visibility",
                                      "display",        "font-size",       "font-family",
                                      "font-weight",    "font-style",      "text-anchor",
                                      "stop-color",     "stop-opacity"};
  Declarations props;
  for (const char* name : kProperties)
    if (auto a = node.attribute(name)) props[name] = {trim(a.value()), false};
  if (sheet) sheet->apply(node, props);
  if (auto a = node.attribute("style"))
    for (const auto& [name, value] : declarationList(a.value())) props[name] = {value, true};
  return props;
}

std::string describeProperty(const std::string& where, const Declarations& props,
                             const std::string& name) {
  const auto it = props.find(name);
  const bool inStyle = it != props.end() && it->second.inStyle;
  return where + (inStyle ? " style " : " attribute ") + name;
}

Style cascade(const Context& ctx, const Declarations& props, const Style& parent,
              const std::string& where, const GradientLookup& gradient, double viewportDiagonal) {
  Style style = parent;
  style.opacity = parent.opacity;  // multiplied by the element's own below
  const Style initial;
  for (const auto& [name, decl] : props) {
    const std::string value = decl.value;
    const std::string key = lower(value);
    const std::string at = describeProperty(where, props, name);
    if (key == "inherit" || key == "unset" || value.empty()) continue;
    const bool reset = key == "initial";
    auto paint = [&](PaintValue initialValue) -> PaintValue {
      if (reset) return initialValue;
      if (key == "none" || key == "context-fill" || key == "context-stroke") return PaintValue{};
      std::string rest = value;
      if (lower(rest).rfind("url(", 0) == 0) {
        const auto close = rest.find(')');
        if (close == std::string::npos) ctx.fail(at, "missing ')' in '" + value + "'");
        std::string ref = trim(std::string_view(rest).substr(4, close - 4));
        if (!ref.empty() && (ref.front() == '"' || ref.front() == '\''))
          ref = ref.substr(1, ref.size() >= 2 ? ref.size() - 2 : 0);
        const std::string fallback = trim(std::string_view(rest).substr(close + 1));
        if (!ref.empty() && ref.front() == '#')
          if (auto flat = gradient(ref.substr(1))) return *flat;
        if (fallback.empty() || lower(fallback) == "none") return PaintValue{};
        rest = fallback;
      }
      // "#rrggbb icc-color(...)": the sRGB colour is the fallback of the ICC one.
      if (const auto icc = lower(rest).find("icc-color("); icc != std::string::npos && icc > 0)
        rest = trim(std::string_view(rest).substr(0, icc));
      if (auto c = parseColour(rest)) return *c;
      ctx.fail(at, "unknown colour '" + value + "'");
    };
    if (name == "fill") {
      style.fill = paint(initial.fill);
    } else if (name == "stroke") {
      style.stroke = paint(initial.stroke);
    } else if (name == "color") {
      if (reset) {
        style.colour = initial.colour;
      } else if (auto c = parseColour(value)) {
        if (c->kind != PaintValue::Kind::CurrentColour) style.colour = *c;
      } else {
        ctx.fail(at, "unknown colour '" + value + "'");
      }
    } else if (name == "fill-opacity") {
      style.fillOpacity = reset ? 1.0 : opacityValue(ctx, value, at);
    } else if (name == "stroke-opacity") {
      style.strokeOpacity = reset ? 1.0 : opacityValue(ctx, value, at);
    } else if (name == "opacity") {
      // Group opacity composites the group as one picture; multiplying it into each
      // descendant is the approximation used here (it differs only where they overlap).
      style.opacity = parent.opacity * (reset ? 1.0 : opacityValue(ctx, value, at));
    } else if (name == "fill-rule") {
      if (reset || key == "nonzero") style.evenOdd = false;
      else if (key == "evenodd") style.evenOdd = true;
      else ctx.fail(at, "expected nonzero or evenodd, got '" + value + "'");
    } else if (name == "stroke-width") {
      style.strokeWidth = reset ? 1.0 : ctx.length(value, at, viewportDiagonal);
      if (style.strokeWidth < 0.0) ctx.fail(at, "must be >= 0, got '" + value + "'");
    } else if (name == "stroke-linecap") {
      const auto cap = parseLineCap(key);
      if (!reset && !cap) ctx.fail(at, "expected butt, round or square, got '" + value + "'");
      style.cap = cap.value_or(initial.cap);
    } else if (name == "stroke-linejoin") {
      const auto join = parseLineJoin(key);
      if (!reset && !join) ctx.fail(at, "expected miter, round or bevel, got '" + value + "'");
      style.join = join.value_or(initial.join);
    } else if (name == "stroke-miterlimit") {
      const auto v = toNumber(value);
      if (!reset && !(v && *v >= 1.0)) ctx.fail(at, "expected a number >= 1, got '" + value + "'");
      style.miterLimit = reset ? initial.miterLimit : *v;
    } else if (name == "visibility") {
      if (reset) style.visibility = "visible";
      else if (key == "visible" || key == "hidden" || key == "collapse") style.visibility = key;
      else ctx.fail(at, "expected visible, hidden or collapse, got '" + value + "'");
    } else if (name == "font-size") {
      // CSS 2.1 section 15.7: keywords on the scale medium = 16 px, factor 1.2.
      static const std::map<std::string, double> kSizes = {
          {"xx-small", 9.0}, {"x-small", 10.0}, {"small", 13.0},   {"medium", 16.0},
          {"large", 18.0},   {"x-large", 24.0}, {"xx-large", 32.0}};
      if (reset) {
        style.fontSize = initial.fontSize;
      } else if (auto it = kSizes.find(key); it != kSizes.end()) {
        style.fontSize = it->second;
      } else if (key == "larger" || key == "smaller") {
        style.fontSize = parent.fontSize * (key == "larger" ? 1.2 : 1.0 / 1.2);
      } else if (key.size() > 2 && (key.ends_with("em") || key.ends_with("ex"))) {
        const auto v = toNumber(std::string_view(key).substr(0, key.size() - 2));
        if (!v) ctx.fail(at, "expected a font size, got '" + value + "'");
        style.fontSize = *v * parent.fontSize * (key.ends_with("ex") ? 0.5 : 1.0);
      } else {
        style.fontSize = ctx.length(value, at, parent.fontSize);
      }
      if (!(style.fontSize >= 0.0)) ctx.fail(at, "must be >= 0, got '" + value + "'");
    } else if (name == "font-family") {
      std::string first = reset ? initial.fontFamily : trim(value.substr(0, value.find(',')));
      if (first.size() >= 2 && (first.front() == '\'' || first.front() == '"'))
        first = first.substr(1, first.size() - 2);
      if (!first.empty()) style.fontFamily = first;
    } else if (name == "font-weight") {
      if (reset || key == "normal" || key == "lighter") {
        style.bold = false;
      } else if (key == "bold" || key == "bolder") {
        style.bold = true;
      } else if (const auto w = toNumber(key)) {
        style.bold = *w >= 600.0;
      } else {
        ctx.fail(at, "expected normal, bold or a weight, got '" + value + "'");
      }
    } else if (name == "font-style") {
      style.italic = !reset && (key == "italic" || key == "oblique");
    } else if (name == "text-anchor") {
      if (reset || key == "start" || key == "middle" || key == "end")
        style.anchor = reset ? initial.anchor : key;
      else ctx.fail(at, "expected start, middle or end, got '" + value + "'");
    }
    // display is read by the walk; other properties do not change the sketch.
  }
  return style;
}

std::optional<std::string> resolvePaint(const PaintValue& value, const Style& style,
                                        double& opacity) {
  switch (value.kind) {
    case PaintValue::Kind::None: return std::nullopt;
    case PaintValue::Kind::CurrentColour: opacity *= style.colour.alpha; return style.colour.hex;
    case PaintValue::Kind::Colour: opacity *= value.alpha; return value.hex;
  }
  return std::nullopt;
}

}  // namespace sc::fitting::svg
