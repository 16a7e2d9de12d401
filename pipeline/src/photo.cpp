// A drawing's photograph (photo.h; docs/DESIGN.md, 9, a drawing with a photograph).
#include "photo.h"

#include <algorithm>
#include <cctype>

#include "superclothoid/geometry/input_error.h"

namespace sc::pipeline {
using namespace sc::geometry;

std::vector<std::uint8_t> decodeBase64(const std::string& text, const std::string& source,
                                       const std::string& where) {
  std::vector<std::uint8_t> out;
  out.reserve(text.size() * 3 / 4);
  unsigned buffer = 0;
  int bits = 0;
  for (const char c : text) {
    if (std::isspace(static_cast<unsigned char>(c))) continue;
    if (c == '=') break;
    int v;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    else if (c >= '0' && c <= '9') v = c - '0' + 52;
    else if (c == '+' || c == '-') v = 62;
    else if (c == '/' || c == '_') v = 63;
    else throw InputError(source, where, std::string("bad base64 character '") + c + "'");
    buffer = (buffer << 6) | static_cast<unsigned>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<std::uint8_t>((buffer >> bits) & 0xff));
    }
  }
  return out;
}

render::Image loadSketchImage(const fitting::SketchImage& image,
                              const std::filesystem::path& baseDir, const std::string& source,
                              std::filesystem::path* file) {
  if (file) file->clear();
  const std::string where = image.origin.describe() + " attribute href";
  const std::string& href = image.href;
  if (href.rfind("data:", 0) == 0) {
    const std::size_t comma = href.find(',');
    if (comma == std::string::npos) throw InputError(source, where, "a data: URI without a comma");
    const std::string header = href.substr(5, comma - 5);
    const std::string payload = href.substr(comma + 1);
    std::vector<std::uint8_t> bytes;
    if (header.size() >= 7 && header.compare(header.size() - 7, 7, ";base64") == 0) {
      bytes = decodeBase64(payload, source, where);
    } else {
      for (std::size_t i = 0; i < payload.size(); ++i) {  // percent-encoded
        if (payload[i] == '%' && i + 2 < payload.size()) {
          bytes.push_back(
              static_cast<std::uint8_t>(std::stoi(payload.substr(i + 1, 2), nullptr, 16)));
          i += 2;
        } else {
          bytes.push_back(static_cast<std::uint8_t>(payload[i]));
        }
      }
    }
    try {
      return render::decodeImage(bytes, source);
    } catch (const InputError& e) {
      throw InputError(source, where, e.what());
    }
  }
  std::string path = href;
  if (path.rfind("file://", 0) == 0) path = path.substr(7);
  const std::filesystem::path picture =
      std::filesystem::path(path).is_relative() ? baseDir / path : std::filesystem::path(path);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(picture, ec))
    throw InputError(source, where, "the picture \"" + picture.string() + "\" does not exist");
  render::Image decoded = render::readImage(picture);
  if (file) *file = std::filesystem::absolute(picture).lexically_normal();
  return decoded;
}

std::shared_ptr<render::PhotoLayer> photoLayerOf(const fitting::Sketch& sketch,
                                                 const std::filesystem::path& baseDir,
                                                 const std::string& source,
                                                 std::vector<render::TracedPart> parts) {
  const fitting::SketchImage* photo = nullptr;
  const fitting::SketchImage* plate = nullptr;
  for (const fitting::SketchImage& im : sketch.images) {
    if (im.role && *im.role == "clean-plate") {
      if (!plate) plate = &im;
    } else if (!photo) {
      photo = &im;
    }
  }
  if (!photo) return nullptr;
  auto layer = std::make_shared<render::PhotoLayer>();
  auto picture =
      std::make_shared<render::Image>(loadSketchImage(*photo, baseDir, source, &layer->photoFile));
  if (picture->width <= 0 || picture->height <= 0)
    throw InputError(source, photo->origin.describe(), "the picture is empty");
  layer->min = photo->min;
  layer->max = photo->max;
  if (photo->keepAspect) {
    // xMidYMid meet (SVG 1.1 section 7.8): the largest rectangle of the picture's aspect
    // inside the viewport, centred.
    const Vec2 size = photo->max - photo->min;
    const double s = std::min(size.x() / picture->width, size.y() / picture->height);
    const Vec2 fitted(picture->width * s, picture->height * s);
    layer->min = photo->min + 0.5 * (size - fitted);
    layer->max = layer->min + fitted;
  }
  layer->photo = picture;
  if (plate) {
    auto clean = std::make_shared<render::Image>(
        loadSketchImage(*plate, baseDir, source, &layer->cleanPlateFile));
    if (clean->width != picture->width || clean->height != picture->height)
      throw InputError(source, plate->origin.describe(),
                       "the clean plate must have the photo's size (" +
                           std::to_string(picture->width) + "x" + std::to_string(picture->height) +
                           " px)");
    layer->cleanPlate = clean;
  }
  layer->parts = std::move(parts);
  return layer;
}

}  // namespace sc::pipeline
