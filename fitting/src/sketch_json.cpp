// Sketch files: JSON reader and writer, and the dispatch on the file extension.
#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "superclothoid/fitting/sketch.h"

namespace sc::fitting {
using namespace sc::geometry;

std::string SketchOrigin::describe() const {
  if (tag.empty()) return element;
  std::string s = tag + " '" + element + "'";
  if (line > 0) s += " (line " + std::to_string(line) + ")";
  return s;
}

Sketch parseSketchJson(const JsonView& root) {
  root.requireObject();
  Sketch sketch;
  if (auto w = root.find("width")) sketch.width = w->nonNegativeNumber();
  if (auto h = root.find("height")) sketch.height = h->nonNegativeNumber();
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
    strokes.push_back(std::move(s));
  }
  nlohmann::json doc = {{"width", sketch.width}, {"height", sketch.height}, {"strokes", strokes}};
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
