#include "superclothoid/render/image.h"

#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <system_error>

#include <jpeglib.h>
#include <png.h>

#include "superclothoid/geometry/input_error.h"

namespace sc::render {
using namespace sc::geometry;

Image readPng(const std::filesystem::path& file) {
  png_image img;
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, file.c_str()))
    throw InputError(file.string(), "", std::string("cannot read the PNG: ") + img.message);
  img.format = PNG_FORMAT_RGBA;
  Image out(static_cast<int>(img.width), static_cast<int>(img.height));
  if (!png_image_finish_read(&img, nullptr, out.rgba.data(), 0, nullptr)) {
    const std::string message = img.message;
    png_image_free(&img);
    throw InputError(file.string(), "", "cannot decode the PNG: " + message);
  }
  return out;
}

namespace {

struct JpegError {
  jpeg_error_mgr base;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX] = {};
};

Image decodeJpeg(const std::vector<std::uint8_t>& bytes, const std::string& source) {
  jpeg_decompress_struct info;
  JpegError error;
  info.err = jpeg_std_error(&error.base);
  error.base.error_exit = [](j_common_ptr c) {
    auto* e = reinterpret_cast<JpegError*>(c->err);
    (*c->err->format_message)(c, e->message);
    std::longjmp(e->jump, 1);
  };
  error.base.output_message = [](j_common_ptr) {};  // warnings: a library never prints
  // Declared before setjmp: a longjmp back here skips no constructor or destructor.
  Image out;
  std::vector<std::uint8_t> row;
  if (setjmp(error.jump)) {
    jpeg_destroy_decompress(&info);
    throw InputError(source, "", std::string("cannot decode the JPEG: ") + error.message);
  }
  jpeg_create_decompress(&info);
  jpeg_mem_src(&info, bytes.data(), static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&info, TRUE);
  info.out_color_space = JCS_RGB;
  jpeg_start_decompress(&info);
  constexpr unsigned kMaxSide = 16384;  // px, as RenderOptions
  if (info.output_width > kMaxSide || info.output_height > kMaxSide) {
    jpeg_destroy_decompress(&info);
    throw InputError(source, "", "the JPEG is larger than 16384 px on a side");
  }
  out = Image(static_cast<int>(info.output_width), static_cast<int>(info.output_height));
  row.resize(static_cast<std::size_t>(info.output_width) * 3);
  while (info.output_scanline < info.output_height) {
    const int y = static_cast<int>(info.output_scanline);
    JSAMPROW rows[1] = {row.data()};
    jpeg_read_scanlines(&info, rows, 1);
    std::uint8_t* p = out.pixel(0, y);
    for (unsigned x = 0; x < info.output_width; ++x, p += 4) {
      p[0] = row[3 * x], p[1] = row[3 * x + 1], p[2] = row[3 * x + 2], p[3] = 255;
    }
  }
  jpeg_finish_decompress(&info);
  jpeg_destroy_decompress(&info);
  return out;
}

}  // namespace

Image decodeImage(const std::vector<std::uint8_t>& bytes, const std::string& source) {
  static const std::uint8_t kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), kPng, 8) == 0) {
    png_image img;
    std::memset(&img, 0, sizeof img);
    img.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_memory(&img, bytes.data(), bytes.size()))
      throw InputError(source, "", std::string("cannot read the PNG: ") + img.message);
    img.format = PNG_FORMAT_RGBA;
    Image out(static_cast<int>(img.width), static_cast<int>(img.height));
    if (!png_image_finish_read(&img, nullptr, out.rgba.data(), 0, nullptr)) {
      const std::string message = img.message;
      png_image_free(&img);
      throw InputError(source, "", "cannot decode the PNG: " + message);
    }
    return out;
  }
  if (bytes.size() >= 3 && bytes[0] == 0xff && bytes[1] == 0xd8 && bytes[2] == 0xff)
    return decodeJpeg(bytes, source);
  throw InputError(source, "", "not a PNG or JPEG picture");
}

Image readImage(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", "cannot open the picture");
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                        std::istreambuf_iterator<char>());
  return decodeImage(bytes, file.string());
}

namespace {

// toYuv420 with the channel offsets known at compile time (the loops vectorise).
template <int r, int g, int b>
[[gnu::always_inline]] inline void toYuv420Order(const std::uint8_t* rows, std::ptrdiff_t stride,
                                                 int width, int height,
                                                 std::vector<std::uint8_t>& out) {
  const int w2 = width + (width & 1), h2 = height + (height & 1);
  const std::size_t luma = static_cast<std::size_t>(w2) * h2;
  const std::size_t chroma = luma / 4;
  out.resize(luma + 2 * chroma);  // a no-op for a buffer of the same size (VideoPipe reuses them)
  std::uint8_t* yPlane = out.data();
  std::uint8_t* cbPlane = yPlane + luma;
  std::uint8_t* crPlane = cbPlane + chroma;
  // BT.709 (ITU-R BT.709-6, table 3: Kr = 0.2126, Kb = 0.0722) in limited range, 16-bit fixed
  // point: Y' = 16 + 219/255 (Kr R + (1 - Kr - Kb) G + Kb B); Cb = 128 + 224/255 (B - Y)/1.8556;
  // Cr = 128 + 224/255 (R - Y)/1.5748. Each chroma row sums to 0 (grey has no chroma);
  // rounding error below half a level.
  constexpr int kYr = 11966, kYg = 40254, kYb = 4064;
  constexpr int kBr = -6596, kBg = -22188, kBb = 28784;
  constexpr int kRr = 28784, kRg = -26145, kRb = -2639;
  constexpr int kHalf = 1 << 15;
  constexpr std::uint8_t kWhiteLuma = 235;
  // Y': one plain loop per row (vectorised by the compiler); the padding white.
  for (int y = 0; y < h2; ++y) {
    std::uint8_t* dst = yPlane + static_cast<std::size_t>(y) * w2;
    if (y >= height) {
      std::fill(dst, dst + w2, kWhiteLuma);
      continue;
    }
    const std::uint8_t* src = rows + stride * y;
    for (int x = 0; x < width; ++x) {
      const std::uint8_t* p = src + 4 * x;
      dst[x] =
          static_cast<std::uint8_t>(16 + ((kYr * p[r] + kYg * p[g] + kYb * p[b] + kHalf) >> 16));
    }
    if (w2 > width) dst[width] = kWhiteLuma;
  }
  // Cb, Cr from the mean of each 2 x 2 block (sums of 4: two more bits of shift); the padding
  // counts as white.
  const int cw = w2 / 2;
  for (int y = 0; y < h2; y += 2) {
    const std::uint8_t* row0 = rows + stride * y;
    const std::uint8_t* row1 = y + 1 < height ? rows + stride * (y + 1) : nullptr;
    std::uint8_t* cb = cbPlane + static_cast<std::size_t>(y / 2) * cw;
    std::uint8_t* cr = crPlane + static_cast<std::size_t>(y / 2) * cw;
    const int full = row1 ? width / 2 : 0;  // blocks with all four pixels inside the frame
    for (int x = 0; x < full; ++x) {
      const std::uint8_t* p = row0 + 8 * x;
      const std::uint8_t* q = row1 + 8 * x;
      const int sr = p[r] + p[4 + r] + q[r] + q[4 + r];
      const int sg = p[g] + p[4 + g] + q[g] + q[4 + g];
      const int sb = p[b] + p[4 + b] + q[b] + q[4 + b];
      cb[x] = static_cast<std::uint8_t>(128 + ((kBr * sr + kBg * sg + kBb * sb + 4 * kHalf) >> 18));
      cr[x] = static_cast<std::uint8_t>(128 + ((kRr * sr + kRg * sg + kRb * sb + 4 * kHalf) >> 18));
    }
    for (int x = full; x < cw; ++x) {
      int sr = 0, sg = 0, sb = 0;
      for (int k = 0; k < 4; ++k) {
        const int xx = 2 * x + (k & 1);
        const std::uint8_t* row = k < 2 ? row0 : row1;
        if (row && xx < width && y + k / 2 < height) {
          const std::uint8_t* p = row + 4 * xx;
          sr += p[r], sg += p[g], sb += p[b];
        } else {
          sr += 255, sg += 255, sb += 255;
        }
      }
      cb[x] = static_cast<std::uint8_t>(128 + ((kBr * sr + kBg * sg + kBb * sb + 4 * kHalf) >> 18));
      cr[x] = static_cast<std::uint8_t>(128 + ((kRr * sr + kRg * sg + kRb * sb + 4 * kHalf) >> 18));
    }
  }
}

}  // namespace

// Built twice (GCC function multiversioning): with AVX2 where the CPU has it (a third of the
// time at 1280 x 720: 2.1 against 3.3 ms on this machine under load), else for the baseline x86-64.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void toYuv420(const std::uint8_t* rows, std::ptrdiff_t stride, int width, int height,
              PixelOrder order, std::vector<std::uint8_t>& out) {
  if (order.r == 0 && order.g == 1 && order.b == 2)
    toYuv420Order<0, 1, 2>(rows, stride, width, height, out);
  else if (order.r == 2 && order.g == 1 && order.b == 0)
    toYuv420Order<2, 1, 0>(rows, stride, width, height, out);
  else if (order.r == 1 && order.g == 2 && order.b == 3)
    toYuv420Order<1, 2, 3>(rows, stride, width, height, out);
  else throw std::invalid_argument("toYuv420: unknown pixel order");
}

}  // namespace sc::render
