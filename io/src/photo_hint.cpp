// The photo's entry of the scene and trajectory files (docs/FORMATS.md, `render.photo`): the
// hint naming the photo's files and its traced parts, read and written here. Apart from the
// trajectory reader so that the studio engine, which has no picture decoder (docs/DESIGN.md,
// 14), reads and writes scenes with a photo as the command line does.
#include <cmath>

#include "json_parts.h"
#include "superclothoid/geometry/input_error.h"
#include "superclothoid/geometry/limits.h"
#include "superclothoid/io/trajectory_io.h"

namespace sc::io {
using namespace sc::geometry;
using namespace sc::render;
namespace {

using json = nlohmann::json;

json vec(const Vec2& v) { return {v.x(), v.y()}; }

}  // namespace

std::string pathFrom(const std::filesystem::path& file, const std::filesystem::path& fileDir) {
  const std::filesystem::path absolute = std::filesystem::absolute(file).lexically_normal();
  if (fileDir.empty()) return absolute.string();
  const std::filesystem::path relative =
      absolute.lexically_relative(std::filesystem::absolute(fileDir).lexically_normal());
  return relative.empty() ? absolute.string() : relative.string();
}

PhotoHint photoHintOf(const PhotoLayer& layer, const std::filesystem::path& fileDir) {
  PhotoHint hint;
  hint.image = pathFrom(layer.photoFile, fileDir);
  if (layer.cleanPlate && !layer.cleanPlateFile.empty())
    hint.cleanPlate = pathFrom(layer.cleanPlateFile, fileDir);
  hint.min = layer.min;
  hint.max = layer.max;
  hint.falloff = layer.falloff;
  for (const TracedPart& p : layer.parts) hint.parts.push_back({p.rod, p.width});
  return hint;
}

namespace detail {

PhotoHint parsePhotoHint(const JsonView& v) {
  v.requireObject();
  v.requireKeys({"image", "clean_plate", "min", "max", "falloff", "parts"});
  PhotoHint hint;
  hint.image = v.at("image").string();
  if (hint.image.empty()) v.at("image").fail("expected the photo's file name");
  if (auto c = v.find("clean_plate")) hint.cleanPlate = c->string();
  auto corner = [&](const char* key) {
    const JsonView c = v.at(key);
    const Vec2 p = c.vec2();
    for (const double x : {p.x(), p.y()})
      if (std::abs(x) > sc::limits::kFittingMaxCoordinate)
        c.fail("expected coordinates within +-" +
               readableNumber(sc::limits::kFittingMaxCoordinate) + " px");
    return p;
  };
  hint.min = corner("min");
  hint.max = corner("max");
  if (!(hint.max.x() > hint.min.x() && hint.max.y() > hint.min.y()))
    v.at("max").fail("the photo's rectangle is empty (max must exceed min in x and y)");
  if (auto f = v.find("falloff")) hint.falloff = f->numberIn(0.0, 1e4, "px");
  const JsonView parts = v.at("parts");
  for (const JsonView& p : parts.elements()) {
    p.requireObject();
    p.requireKeys({"rod", "width"});
    hint.parts.push_back(
        {p.at("rod").string(),
         p.find("width") ? p.at("width").numberIn(1e-6, sc::limits::kFittingMaxCoordinate, "px")
                         : 4.0});
    if (!(hint.parts.back().width > 0.0)) p.at("width").fail("expected a width > 0 px");
  }
  return hint;
}

json photoHintToJson(const PhotoHint& hint) {
  json parts = json::array();
  for (const PhotoHint::Part& p : hint.parts) parts.push_back({{"rod", p.rod}, {"width", p.width}});
  json j = {{"image", hint.image},
            {"min", vec(hint.min)},
            {"max", vec(hint.max)},
            {"falloff", hint.falloff},
            {"parts", std::move(parts)}};
  if (hint.cleanPlate) j["clean_plate"] = *hint.cleanPlate;
  return j;
}

}  // namespace detail

}  // namespace sc::io
