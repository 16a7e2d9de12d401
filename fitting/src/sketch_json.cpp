// Sketch files: JSON reader and writer, and the dispatch on the file extension.
#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "sketch_roles.h"
#include "superclothoid/fitting/sketch.h"

namespace sc::fitting {
using namespace sc::geometry;

std::string SketchOrigin::describe() const {
  if (tag.empty()) return element;
  std::string s = tag + " '" + element + "'";
  if (line > 0) s += " (line " + std::to_string(line) + ")";
  return s;
}

namespace {

// "#rrggbb", as Paint keeps colours.
std::string hexColour(const JsonView& value) {
  const std::string s = value.string();
  if (s.size() != 7 || s[0] != '#' ||
      s.find_first_not_of("0123456789abcdefABCDEF", 1) != std::string::npos)
    value.fail("expected a colour \"#rrggbb\", got \"" + s + "\"");
  std::string out = s;
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

}  // namespace

Sketch parseSketchJson(const JsonView& root) {
  root.requireObject();
  Sketch sketch;
  if (auto w = root.find("width")) sketch.width = w->nonNegativeNumber();
  if (auto h = root.find("height")) sketch.height = h->nonNegativeNumber();
  if (auto c = root.find("page_color")) sketch.pageColor = hexColour(*c);
  const JsonView strokes = root.at("strokes");
  strokes.requireArray();
  for (const JsonView& stroke : strokes.elements()) {
    stroke.requireObject();
    SketchStroke out;
    out.points = stroke.at("points").points();
    out.name = stroke.string("name", "");
    out.closed = stroke.boolean("closed", false);
    if (auto c = stroke.find("color")) out.color = c->string();
    if (auto w = stroke.find("width")) out.width = w->positiveNumber();
    out.paint.stroke = out.color.value_or("#000000");
    out.paint.strokeWidth = out.width.value_or(1.0);
    out.paint.cap = LineCap::Round;
    out.paint.join = LineJoin::Round;
    if (auto f = stroke.find("fill")) out.paint.fill = hexColour(*f);
    if (auto o = stroke.find("opacity")) {
      out.paint.opacity = o->nonNegativeNumber();
      if (out.paint.opacity > 1.0) o->fail("expected a number between 0 and 1");
    }
    if (auto r = stroke.find("role")) {
      out.role = r->string();
      if (!isSketchRole(*out.role)) r->fail("\"" + *out.role + "\": " + kSketchRolesText);
    }
    out.origin.element = out.name;
    out.order = static_cast<int>(sketch.strokes.size());
    sketch.strokes.push_back(std::move(out));
  }
  return sketch;
}

std::string sketchToJson(const Sketch& sketch) {
  nlohmann::json strokes = nlohmann::json::array();
  for (const SketchStroke& stroke : sketch.strokes) {
    nlohmann::json points = nlohmann::json::array();
    for (const Vec2& p : stroke.points) points.push_back({p.x(), p.y()});
    nlohmann::json s = {{"points", points}};
    if (!stroke.name.empty()) s["name"] = stroke.name;
    if (stroke.closed) s["closed"] = true;
    if (stroke.color) s["color"] = *stroke.color;
    if (stroke.width) s["width"] = *stroke.width;
    if (stroke.paint.fill) s["fill"] = *stroke.paint.fill;
    if (stroke.paint.opacity != 1.0) s["opacity"] = stroke.paint.opacity;
    if (stroke.role) s["role"] = *stroke.role;
    strokes.push_back(std::move(s));
  }
  nlohmann::json doc = {{"width", sketch.width}, {"height", sketch.height}, {"strokes", strokes}};
  if (sketch.pageColor) doc["page_color"] = *sketch.pageColor;
  return doc.dump(1) + "\n";
}

Sketch readSketch(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".json") {
    const JsonView::Document doc = JsonView::parseFile(file);
    return parseSketchJson(doc.root());
  }
  if (ext == ".svg") {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError(file.string(), "", "cannot open the file");
    std::ostringstream text;
    text << in.rdbuf();
    return parseSvg(text.str(), file.string());
  }
  throw InputError(file.string(), "",
                   "unknown sketch format '" + ext + "' (expected .json or .svg)");
}

}  // namespace sc::fitting
