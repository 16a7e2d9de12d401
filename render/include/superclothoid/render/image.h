#pragma once
// An 8-bit RGBA picture in memory (rows top to bottom, unpremultiplied), and PNG I/O.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace sc::render {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4, row-major, top row first

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(static_cast<std::size_t>(w) * h * 4, 0) {}
  const std::uint8_t* pixel(int x, int y) const {
    return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4;
  }
  std::uint8_t* pixel(int x, int y) {
    return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4;
  }
};

// Writes through a temporary file and a rename. compression: zlib level 0..9.
// Throws std::runtime_error naming the file.
void writePng(const std::filesystem::path& file, const Image& image, int compression = 1);
// Throws InputError when the file is missing or not a PNG.
Image readPng(const std::filesystem::path& file);
// A PNG or JPEG (by its first bytes) in memory; `source` names it in errors (InputError).
Image decodeImage(const std::vector<std::uint8_t>& bytes, const std::string& source);
// A PNG or JPEG file (by its first bytes). Throws InputError naming the file.
Image readImage(const std::filesystem::path& file);

// Where R, G and B sit in a 4-byte pixel: RGBA (an Image, GL), BGRA (Cairo's ARGB32 on a
// little-endian machine), ARGB (on a big-endian one).
struct PixelOrder {
  int r = 0, g = 1, b = 2;
};
// A frame as the H.264 encoder takes it (docs/DESIGN.md 10, video from memory): planar
// Y'CbCr 4:2:0, BT.709 matrix, limited range (Y' 16-235, Cb, Cr 16-240), chroma the mean of
// each 2 x 2 block; the size rounded up to even with white (yuv420p needs even sides; ffmpeg's
// pad filter did that before). Alpha is ignored (frames are opaque). `out` is resized to
// w2 h2 3 / 2 bytes (w2, h2 the even sides): the Y' plane, then Cb, then Cr.
void toYuv420(const std::uint8_t* rows, std::ptrdiff_t stride, int width, int height,
              PixelOrder order, std::vector<std::uint8_t>& out);

}  // namespace sc::render
