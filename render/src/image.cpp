#include "superclothoid/render/image.h"

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <system_error>

#include <jpeglib.h>
#include <png.h>

#include "cairo_util.h"
#include "superclothoid/geometry/input_error.h"

namespace sc::render {
using namespace sc::geometry;

namespace {

// rows(y) gives row y; bgrx: 4-byte B, G, R, X rows written as RGB, else RGBA rows.
template <class Rows>
void writePngRows(const std::filesystem::path& file, int width, int height, bool bgrx,
                  int compression, Rows rows) {
  const std::filesystem::path temp = file.string() + ".tmp";
  FILE* fp = std::fopen(temp.c_str(), "wb");
  if (!fp)
    throw std::runtime_error(file.string() + ": cannot open for writing: " + std::strerror(errno));
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(fp);
    std::filesystem::remove(temp);
    throw std::runtime_error(file.string() + ": PNG encoding failed");
  }
  png_init_io(png, fp);
  png_set_IHDR(png, info, width, height, 8, bgrx ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGB_ALPHA,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, compression);
  // SUB filtering + run-length zlib: flat drawings compress nearly as well as with the
  // defaults (adaptive filters, level 6) at a fraction of the time (bench_render).
  png_set_filter(png, 0, PNG_FILTER_SUB);
  png_set_compression_strategy(png, 3 /* Z_RLE */);
  png_write_info(png, info);
  if (bgrx) {
    png_set_bgr(png);
    png_set_filler(png, 0, PNG_FILLER_AFTER);
  }
  for (int y = 0; y < height; ++y) png_write_row(png, const_cast<png_bytep>(rows(y)));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  const bool closed = std::fclose(fp) == 0;
  std::error_code ec;
  if (closed) std::filesystem::rename(temp, file, ec);
  if (!closed || ec) {
    std::filesystem::remove(temp, ec);
    throw std::runtime_error(file.string() + ": cannot write the file");
  }
}

}  // namespace

void writePng(const std::filesystem::path& file, const Image& image, int compression) {
  writePngRows(file, image.width, image.height, false, compression,
               [&](int y) { return image.pixel(0, y); });
}

namespace detail {
void writePngBgrx(const std::filesystem::path& file, const unsigned char* data, int stride,
                  int width, int height, int compression) {
  writePngRows(file, width, height, true, compression,
               [&](int y) { return data + static_cast<std::ptrdiff_t>(y) * stride; });
}
}  // namespace detail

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

}  // namespace sc::render
