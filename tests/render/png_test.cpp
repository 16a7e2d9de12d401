// PNG encoding (png_encode.cpp): every file decodes to the exact pixels with libpng, and its
// chunks and zlib stream check out with zlib (CRC-32, inflate with the Adler-32 check, the
// Up-filtered rows recomputed here), at every compression and pixel order; the run-length
// path on drawings and the libdeflate fallback on noise; runs around the 258-byte match length.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <zlib.h>

#include "superclothoid/render/image.h"

namespace sc {
using namespace sc::render;
namespace {

std::uint32_t bigEndian(const std::uint8_t* p) {
  return std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 | std::uint32_t{p[2]} << 8 | p[3];
}

struct Parsed {
  std::uint32_t width = 0, height = 0;
  int colourType = -1;
  std::vector<std::uint8_t> zlib;  // the IDAT data, concatenated
};

// Walks the chunks, checking each CRC with zlib's crc32 (independent of libdeflate's).
Parsed parse(const std::vector<std::uint8_t>& file) {
  static const std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  Parsed out;
  EXPECT_GE(file.size(), 8u);
  EXPECT_TRUE(std::equal(kSignature, kSignature + 8, file.begin()));
  std::size_t at = 8;
  bool end = false;
  while (!end && at + 12 <= file.size()) {
    const std::uint32_t length = bigEndian(&file[at]);
    const std::string type(file.begin() + at + 4, file.begin() + at + 8);
    EXPECT_LE(at + 12 + length, file.size()) << type;
    const std::uint8_t* data = &file[at + 8];
    const auto crc = static_cast<std::uint32_t>(crc32(0, &file[at + 4], length + 4));
    EXPECT_EQ(crc, bigEndian(data + length)) << type;
    if (type == "IHDR") {
      EXPECT_EQ(length, 13u);
      out.width = bigEndian(data), out.height = bigEndian(data + 4);
      EXPECT_EQ(data[8], 8);  // bit depth
      out.colourType = data[9];
      EXPECT_EQ(data[10], 0);  // deflate
      EXPECT_EQ(data[11], 0);  // adaptive filtering
      EXPECT_EQ(data[12], 0);  // no interlace
    } else if (type == "IDAT") {
      out.zlib.insert(out.zlib.end(), data, data + length);
    } else if (type == "IEND") {
      end = true;
    }
    at += 12 + length;
  }
  EXPECT_TRUE(end);
  EXPECT_EQ(at, file.size());  // nothing after IEND
  return out;
}

// The rows as a PNG encoder with the Up filter must deflate them: filter-type byte (None on
// the top row, Up below), then R, G, B (and A) minus the pixel above.
std::vector<std::uint8_t> upFiltered(const Image& image, bool alpha) {
  const int channels = alpha ? 4 : 3;
  std::vector<std::uint8_t> out;
  for (int y = 0; y < image.height; ++y) {
    out.push_back(y == 0 ? 0 : 2);
    for (int x = 0; x < image.width; ++x)
      for (int c = 0; c < channels; ++c)
        out.push_back(static_cast<std::uint8_t>(image.pixel(x, y)[c] -
                                                (y > 0 ? image.pixel(x, y - 1)[c] : 0)));
  }
  return out;
}

// The same pixels in another byte order, 4 bytes each, rows `stride` bytes apart (padding
// filled with junk that must not show).
std::vector<std::uint8_t> reorder(const Image& image, PixelOrder order, int alphaAt,
                                  std::ptrdiff_t stride) {
  std::vector<std::uint8_t> out(static_cast<std::size_t>(stride) * image.height, 0xa5);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      std::uint8_t* p = &out[static_cast<std::size_t>(stride) * y + 4 * x];
      const std::uint8_t* q = image.pixel(x, y);
      p[order.r] = q[0], p[order.g] = q[1], p[order.b] = q[2];
      const int spare = 6 - order.r - order.g - order.b;                      // the fourth byte
      p[spare] = alphaAt >= 0 ? q[3] : static_cast<std::uint8_t>(x * 7 + y);  // junk if unused
    }
  return out;
}

// Encodes `image` (all orders, all compressions) and checks the result every way.
void checkAll(const Image& image, const std::string& what) {
  struct Layout {
    PixelOrder order;
    int alpha;
  };
  const Layout layouts[] = {{{0, 1, 2}, 3}, {{0, 1, 2}, -1}, {{2, 1, 0}, -1}, {{1, 2, 3}, -1}};
  for (const Layout& layout : layouts) {
    const bool alpha = layout.alpha >= 0;
    const std::ptrdiff_t stride = 4 * static_cast<std::ptrdiff_t>(image.width) + 12;
    const std::vector<std::uint8_t> pixels = reorder(image, layout.order, layout.alpha, stride);
    const std::vector<std::uint8_t> filtered = upFiltered(image, alpha);
    for (int compression = 0; compression <= 9; ++compression) {
      SCOPED_TRACE(what + ", order " + std::to_string(layout.order.r) +
                   std::to_string(layout.order.g) + std::to_string(layout.order.b) +
                   (alpha ? " with alpha" : "") + ", compression " + std::to_string(compression));
      const std::vector<std::uint8_t> file =
          encodePng(pixels.data(), stride, image.width, image.height, layout.order, layout.alpha,
                    compression);
      // zlib: CRCs, the header, the stream inflated (uncompress checks the Adler-32).
      const Parsed parsed = parse(file);
      EXPECT_EQ(parsed.width, static_cast<std::uint32_t>(image.width));
      EXPECT_EQ(parsed.height, static_cast<std::uint32_t>(image.height));
      EXPECT_EQ(parsed.colourType, alpha ? 6 : 2);
      std::vector<std::uint8_t> inflated(filtered.size() + 1);
      uLongf inflatedSize = inflated.size();
      ASSERT_EQ(uncompress(inflated.data(), &inflatedSize, parsed.zlib.data(), parsed.zlib.size()),
                Z_OK);
      inflated.resize(inflatedSize);
      EXPECT_EQ(inflated, filtered);
      // libpng: the pixels, exactly (opaque files read back with alpha 255).
      const Image back = decodeImage(file, what);
      ASSERT_EQ(back.width, image.width);
      ASSERT_EQ(back.height, image.height);
      std::size_t wrong = 0;
      for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
          for (int c = 0; c < 4; ++c)
            wrong += back.pixel(x, y)[c] != (c < 3 || alpha ? image.pixel(x, y)[c] : 255);
      EXPECT_EQ(wrong, 0u);
    }
  }
}

// A flat drawing: white page, filled shapes, a soft (anti-aliased-like) edge, a gradient.
Image drawing(int width, int height) {
  Image image(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      std::uint8_t* p = image.pixel(x, y);
      p[0] = p[1] = p[2] = 255, p[3] = 255;
      const double dx = x - 0.4 * width, dy = y - 0.5 * height;
      const double edge = std::sqrt(dx * dx + dy * dy) - 0.3 * std::min(width, height);
      if (edge < 1.0) {  // a red disc, its rim blended over 2 px
        const double k = std::clamp((1.0 - edge) / 2.0, 0.0, 1.0);
        p[1] = p[2] = static_cast<std::uint8_t>(255 - std::lround(200 * k));
        p[3] = static_cast<std::uint8_t>(128 + std::lround(127 * k));
      }
      if (y > 0.8 * height) p[0] = static_cast<std::uint8_t>(x), p[1] = 120, p[2] = 40;  // ground
    }
  return image;
}

Image noise(int width, int height, unsigned seed) {
  std::mt19937 rng(seed);
  Image image(width, height);
  for (std::uint8_t& v : image.rgba) v = static_cast<std::uint8_t>(rng());
  return image;
}

TEST(Png, DrawingsRoundTripExactly) {
  checkAll(drawing(97, 61), "drawing 97 x 61");
  checkAll(drawing(1, 1), "drawing 1 x 1");
  checkAll(drawing(1, 40), "drawing 1 x 40");
  checkAll(drawing(300, 2), "drawing 300 x 2");
}

TEST(Png, NoiseRoundTripsExactly) {
  checkAll(noise(64, 33, 7), "noise 64 x 33");
  checkAll(noise(3, 3, 8), "noise 3 x 3");
}

// Runs of every length from 1 to 800 bytes between literals: the match-length table (3..258),
// runs longer than one match (258 + a remainder of 0, 1, 2 or more), runs across row ends.
TEST(Png, RunsOfEveryLengthRoundTrip) {
  // One row of RGB pixels (opaque, BGRX-less RGBA layout, alpha dropped): the Up filter leaves
  // the top row as it is, so the stream is the row's bytes; below it a copy (all zeros).
  constexpr int kMaxRun = 800;
  std::vector<std::uint8_t> bytes;
  for (int run = 1; run <= kMaxRun; ++run) {
    bytes.push_back(static_cast<std::uint8_t>(run * 37 + 1));  // a literal, then the run
    bytes.insert(bytes.end(), static_cast<std::size_t>(run), static_cast<std::uint8_t>(run));
  }
  while (bytes.size() % 3) bytes.push_back(0);
  const int width = static_cast<int>(bytes.size() / 3);
  Image image(width, 2);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < width; ++x) {
      std::uint8_t* p = image.pixel(x, y);
      p[0] = bytes[3 * x], p[1] = bytes[3 * x + 1], p[2] = bytes[3 * x + 2], p[3] = 255;
    }
  const std::vector<std::uint8_t> file = encodePng(
      image.rgba.data(), 4 * static_cast<std::ptrdiff_t>(width), width, 2, {0, 1, 2}, -1, 1);
  const Parsed parsed = parse(file);
  // The run-length path wrote it: one final block with the fixed codes (BFINAL 1, BTYPE 01).
  ASSERT_GE(parsed.zlib.size(), 3u);
  EXPECT_EQ(parsed.zlib[2] & 7, 0b011);
  std::vector<std::uint8_t> inflated(3 * bytes.size() + 16);
  uLongf inflatedSize = inflated.size();
  ASSERT_EQ(uncompress(inflated.data(), &inflatedSize, parsed.zlib.data(), parsed.zlib.size()),
            Z_OK);
  inflated.resize(inflatedSize);
  EXPECT_EQ(inflated, upFiltered(image, false));
  const Image back = decodeImage(file, "runs");
  EXPECT_EQ(back.rgba, image.rgba);
}

// Compression 1 on a drawing: the run-length block, and small; on noise: libdeflate instead
// (the run-length stream would pass 1/8 of the data), whose output for incompressible data is
// stored blocks (BTYPE 00) no bigger than the data plus its framing.
TEST(Png, FastPathOnDrawingsFallbackOnNoise) {
  const Image flat = drawing(400, 300);
  const auto file = encodePng(flat.rgba.data(), 4 * 400, 400, 300, {0, 1, 2}, -1, 1);
  const Parsed parsed = parse(file);
  EXPECT_EQ(parsed.zlib[2] & 7, 0b011);
  constexpr double kDrawingRatio = 1.0 / 8;  // the fallback threshold (png_encode.cpp)
  EXPECT_LT(parsed.zlib.size(), kDrawingRatio * (400 * 3 + 1) * 300);

  const Image random = noise(400, 300, 3);
  const auto noisy = encodePng(random.rgba.data(), 4 * 400, 400, 300, {0, 1, 2}, -1, 1);
  const Parsed parsedNoise = parse(noisy);
  EXPECT_EQ((parsedNoise.zlib[2] >> 1) & 3, 0);  // stored
  // Stored blocks: 5 bytes per 65535 and the zlib header and Adler-32.
  const double raw = (400 * 3 + 1) * 300.0;
  EXPECT_LE(parsedNoise.zlib.size(), raw + 5 * std::ceil(raw / 65535) + 6);
}

// Higher efforts make files no larger on a drawing; 0 stores.
TEST(Png, CompressionLevelsOrderFileSizes) {
  const Image flat = drawing(320, 200);
  std::vector<std::size_t> sizes;
  for (int compression = 0; compression <= 9; ++compression)
    sizes.push_back(
        encodePng(flat.rgba.data(), 4 * 320, 320, 200, {0, 1, 2}, -1, compression).size());
  EXPECT_GT(sizes[0], (320 * 3 + 1) * 200u);  // stored: the data plus framing
  EXPECT_LT(sizes[1], sizes[0] / 8);
  EXPECT_LE(sizes[9], sizes[2]);
  EXPECT_LE(sizes[9], sizes[1]);
}

TEST(Png, WriteAndReadBack) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("sc_png_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const Image image = drawing(50, 40);
  writePng(dir / "a.png", image);
  const Image back = readPng(dir / "a.png");
  EXPECT_EQ(back.rgba, image.rgba);
  EXPECT_FALSE(std::filesystem::exists(dir / "a.png.tmp"));
  try {
    writePng(dir / "missing" / "b.png", image);
    ADD_FAILURE() << "no error for a missing folder";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("b.png"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(Png, BadArguments) {
  const Image image = drawing(4, 4);
  EXPECT_THROW(encodePng(image.rgba.data(), 16, 4, 4, {0, 1, 2}, -1, 10), std::invalid_argument);
  EXPECT_THROW(encodePng(image.rgba.data(), 16, 4, 4, {0, 1, 2}, -1, -1), std::invalid_argument);
  EXPECT_THROW(encodePng(image.rgba.data(), 16, 0, 4, {0, 1, 2}, -1, 1), std::invalid_argument);
  EXPECT_THROW(encodePng(image.rgba.data(), 16, 4, 4, {2, 1, 0}, 3, 1), std::invalid_argument);
}

}  // namespace
}  // namespace sc
