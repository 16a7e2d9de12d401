// Sketch files: JSON reader and writer, and the dispatch on the file extension.
#include <algorithm>
#include <cctype>
#include <fstream>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "sketch_roles.h"
#include "superclothoid/fitting/sketch.h"
#include "superclothoid/geometry/input_error.h"
#include "superclothoid/geometry/limits.h"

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

// A point of a stroke beyond the coordinate limit (limits.h): its index, or nullopt.
std::optional<std::size_t> pointBeyondLimit(const std::vector<Vec2>& points) {
  for (std::size_t j = 0; j < points.size(); ++j)
    if (!(points[j].cwiseAbs().maxCoeff() <= limits::kFittingMaxCoordinate)) return j;
  return std::nullopt;
}

std::string coordinateLimitText(const Vec2& p) {
  return "the point (" + readableNumber(p.x()) + ", " + readableNumber(p.y()) +
         ") lies beyond the coordinate limit |x|, |y| <= " +
         readableNumber(limits::kFittingMaxCoordinate) + " px";
}

// The fitting limits (limits.h) for a sketch read without them (SVG): at most
// kFittingMaxPointsPerStroke points per stroke and every coordinate within
// kFittingMaxCoordinate, else an InputError naming the element and the point.
void checkSketchLimits(const Sketch& sketch, const std::string& source) {
  for (const SketchStroke& stroke : sketch.strokes) {
    std::string where = stroke.origin.describe();
    if (stroke.origin.element != stroke.name && !stroke.name.empty())
      where += " (stroke '" + stroke.name + "')";
    if (stroke.points.size() > limits::kFittingMaxPointsPerStroke)
      throw InputError(source, where,
                       std::to_string(stroke.points.size()) + " points, more than the limit of " +
                           std::to_string(limits::kFittingMaxPointsPerStroke) +
                           " points per stroke");
    if (const auto j = pointBeyondLimit(stroke.points))
      throw InputError(
          source, where,
          "point " + std::to_string(*j) + ": " + coordinateLimitText(stroke.points[*j]));
  }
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
    const JsonView points = stroke.at("points");
    // The limits (limits.h) before the points are converted.
    if (points.size() > limits::kFittingMaxPointsPerStroke)
      points.fail(std::to_string(points.size()) + " points, more than the limit of " +
                  std::to_string(limits::kFittingMaxPointsPerStroke) + " points per stroke");
    out.points = points.points();
    if (const auto j = pointBeyondLimit(out.points))
      points.at(*j).fail(coordinateLimitText(out.points[*j]));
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
    Sketch sketch = parseSvg(text.str(), file.string());
    checkSketchLimits(sketch, file.string());
    return sketch;
  }
  throw InputError(file.string(), "",
                   "unknown sketch format '" + ext + "' (expected .json or .svg)");
}

}  // namespace sc::fitting
