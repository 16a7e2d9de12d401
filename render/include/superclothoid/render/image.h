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

// Writes 8-bit RGBA through a temporary file and a rename. compression 0..9: 1 (the default)
// is the fastest (run-length for drawings, libdeflate level 1 for photographs), 0 stores, 2..9
// are libdeflate's levels (9: the smallest files); see encodePng. Throws std::runtime_error
// naming the file.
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
// A PNG file in memory (docs/DESIGN.md 10, PNG frames) from width x height 4-byte pixels,
// rows `stride` bytes apart, R, G, B at `order` and alpha at byte `alpha` of each pixel, or
// alpha < 0: written as 8-bit RGB (the pixels opaque, their fourth byte ignored); else 8-bit
// RGBA (straight alpha). Every row Up-filtered; `compression` as writePng's. The pixel orders
// supported: RGBA with or without alpha, BGRX and XRGB without. Throws std::invalid_argument
// for another order, an empty image or a compression outside 0..9.
std::vector<std::uint8_t> encodePng(const std::uint8_t* rows, std::ptrdiff_t stride, int width,
                                    int height, PixelOrder order, int alpha, int compression);
// A frame as the H.264 encoder takes it (docs/DESIGN.md 10, video from memory): planar
// Y'CbCr 4:2:0, BT.709 matrix, limited range (Y' 16-235, Cb, Cr 16-240), chroma the mean of
// each 2 x 2 block; the size rounded up to even with white (yuv420p needs even sides; ffmpeg's
// pad filter did that before). Alpha is ignored (frames are opaque). `out` is resized to
// w2 h2 3 / 2 bytes (w2, h2 the even sides): the Y' plane, then Cb, then Cr.
void toYuv420(const std::uint8_t* rows, std::ptrdiff_t stride, int width, int height,
              PixelOrder order, std::vector<std::uint8_t>& out);

}  // namespace sc::render
