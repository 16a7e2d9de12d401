// PNG encoding of frames (docs/DESIGN.md 10, PNG frames): the PNG container (the PNG
// specification, W3C / ISO/IEC 15948: signature, IHDR, IDAT, IEND chunks with CRC-32), the
// rows below the top one with the Up filter (filter type 2), and the zlib stream (RFC 1950)
// compressed one of two ways:
//  - effort 1 (the default), run-length: one deflate block with the fixed Huffman codes
//    (RFC 1951, 3.2.6) holding literals and matches at distance 1 only (the matches zlib's
//    Z_RLE finds). A flat drawing filtered with Up is mostly long runs of zeros, which this
//    skips 8 bytes at a time; zlib's deflate and libdeflate spend 4.5-13 ms on the 3.5 MB of a
//    905 x 1280 frame whatever their level, this ~1 ms with the filter (docs/PERFORMANCE.md,
//    PNG frames). Files are ~1.25x zlib's on the flowers demo (no dynamic Huffman codes).
//    When the picture does not compress 8:1 this way (a photograph), the frame is compressed
//    again with libdeflate at level 1.
//  - effort 0 or 2..9: libdeflate at that level (0 stores, 9 the smallest files here).
// libdeflate also gives the Adler-32 and CRC-32 (vectorised; zlib's Adler-32 was 15 % of its
// encode). The result is read back with libpng in the tests (tests/render/png_test.cpp).

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <system_error>

#include <libdeflate.h>

#include "cairo_util.h"
#include "superclothoid/render/image.h"

namespace sc::render {
namespace {

// The fixed Huffman codes of RFC 1951, 3.2.6, bit-reversed for an LSB-first bit writer:
// literals 0..255, and each match length 3..258 at distance 1 as one code (the length
// symbol, its extra bits, and distance code 0 in 5 bits, which is 00000).
struct FixedCodes {
  struct Code {
    std::uint32_t bits;
    int length;
  };
  std::array<Code, 256> literal;
  std::array<Code, 259> match;  // by length; 0..2 unused
  Code endOfBlock;

  static std::uint32_t reversed(std::uint32_t code, int length) {
    std::uint32_t r = 0;
    for (int i = 0; i < length; ++i) r |= ((code >> i) & 1u) << (length - 1 - i);
    return r;
  }
  static Code symbol(int s) {
    if (s < 144) return {reversed(0x30 + s, 8), 8};
    if (s < 256) return {reversed(0x190 + s - 144, 9), 9};
    if (s < 280) return {reversed(s - 256, 7), 7};
    return {reversed(0xc0 + s - 280, 8), 8};
  }
  FixedCodes() {
    for (int s = 0; s < 256; ++s) literal[s] = symbol(s);
    endOfBlock = symbol(256);
    // Length symbols 257..285: base lengths and extra bits (RFC 1951, 3.2.5).
    static const int kBase[29] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                  31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
    static const int kExtra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                   2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
    for (int length = 3; length <= 258; ++length) {
      int k = 28;
      while (kBase[k] > length) --k;
      const Code c = symbol(257 + k);
      const std::uint32_t extra = static_cast<std::uint32_t>(length - kBase[k]);
      match[length] = {c.bits | extra << c.length, c.length + kExtra[k] + 5};
    }
  }
};

const FixedCodes& fixedCodes() {
  static const FixedCodes codes;
  return codes;
}

// LSB-first bits into a buffer with room (the caller reserves it).
class BitWriter {
 public:
  explicit BitWriter(std::uint8_t* out) : out_(out) {}
  void put(std::uint32_t bits, int count) {  // count <= 32
    acc_ |= static_cast<std::uint64_t>(bits) << filled_;
    filled_ += count;
    if (filled_ >= 32) {
      for (int i = 0; i < 4; ++i) *out_++ = static_cast<std::uint8_t>(acc_ >> (8 * i));
      acc_ >>= 32;
      filled_ -= 32;
    }
  }
  std::uint8_t* finish() {  // the last partial byte padded with zeros
    while (filled_ > 0) {
      *out_++ = static_cast<std::uint8_t>(acc_);
      acc_ >>= 8;
      filled_ -= 8;
    }
    filled_ = 0;
    return out_;
  }
  const std::uint8_t* position() const { return out_; }

 private:
  std::uint8_t* out_;
  std::uint64_t acc_ = 0;
  int filled_ = 0;
};

// How many bytes from `p` (up to `end`) equal `value`.
std::size_t runLength(const std::uint8_t* p, const std::uint8_t* end, std::uint8_t value) {
  const std::uint8_t* start = p;
  const std::uint64_t pattern = 0x0101010101010101ull * value;
  while (end - p >= 8) {
    std::uint64_t word;
    std::memcpy(&word, p, 8);
    const std::uint64_t diff = word ^ pattern;
    if (diff) {
      // The first differing byte in memory order.
      if constexpr (std::endian::native == std::endian::little)
        return static_cast<std::size_t>(p - start) + (__builtin_ctzll(diff) >> 3);
      else return static_cast<std::size_t>(p - start) + (__builtin_clzll(diff) >> 3);
    }
    p += 8;
  }
  while (p < end && *p == value) ++p;
  return static_cast<std::size_t>(p - start);
}

// Run-length deflate of `data` (one final fixed-Huffman block) into `out`, or false when the
// output would pass `budget` bytes (the data does not compress this way).
bool deflateRuns(const std::uint8_t* data, std::size_t size, std::size_t budget,
                 std::vector<std::uint8_t>& out, std::size_t offset, std::size_t& written) {
  const FixedCodes& codes = fixedCodes();
  // A literal is at most 9 bits; a run at most 18 bits per 3 bytes: within 9/8 of the input
  // per step, so the budget check every 64 KiB needs that much room past the budget.
  constexpr std::size_t kStep = 1 << 16;
  const std::size_t room = budget + kStep * 9 / 8 + 64;
  if (out.size() < offset + room) out.resize(offset + room);
  std::uint8_t* const begin = out.data() + offset;
  BitWriter bits(begin);
  bits.put(1, 1);  // BFINAL
  bits.put(1, 2);  // BTYPE 01: fixed Huffman codes
  const std::uint8_t* p = data;
  const std::uint8_t* const end = data + size;
  const std::uint8_t* check = p + kStep;
  if (p < end) bits.put(codes.literal[*p].bits, codes.literal[*p].length), ++p;
  while (p < end) {
    if (p >= check) {
      if (static_cast<std::size_t>(bits.position() - begin) > budget) return false;
      check = p + kStep;
    }
    const std::uint8_t previous = p[-1];
    if (*p != previous) {
      bits.put(codes.literal[*p].bits, codes.literal[*p].length);
      ++p;
      continue;
    }
    std::size_t run = runLength(p, end, previous);
    p += run;
    for (; run >= 258; run -= 258) bits.put(codes.match[258].bits, codes.match[258].length);
    if (run >= 3) bits.put(codes.match[run].bits, codes.match[run].length);
    else
      for (; run > 0; --run) bits.put(codes.literal[previous].bits, codes.literal[previous].length);
  }
  bits.put(codes.endOfBlock.bits, codes.endOfBlock.length);
  written = static_cast<std::size_t>(bits.finish() - begin);
  return written <= budget;
}

void putBigEndian(std::uint8_t* p, std::uint32_t v) {
  p[0] = static_cast<std::uint8_t>(v >> 24), p[1] = static_cast<std::uint8_t>(v >> 16);
  p[2] = static_cast<std::uint8_t>(v >> 8), p[3] = static_cast<std::uint8_t>(v);
}

// The Up-filtered rows: a filter-type byte, then each pixel's channels minus the pixel's
// above (modulo 256); the top row as it is (the row above counts as zero). Channel offsets
// known at compile time so that the loop vectorises.
template <int r, int g, int b, int a>
[[gnu::always_inline]] inline void filterUpOrder(const std::uint8_t* rows, std::ptrdiff_t stride,
                                                 int width, int height, std::uint8_t* out) {
  constexpr int channels = a < 0 ? 3 : 4;
  const std::size_t rowBytes = static_cast<std::size_t>(width) * channels + 1;
  for (int y = 0; y < height; ++y) {
    std::uint8_t* d = out + rowBytes * y;
    const std::uint8_t* s = rows + stride * y;
    *d++ = y == 0 ? 0 : 2;  // None for the top row (equal to Up), then Up
    if (y == 0) {
      for (int x = 0; x < width; ++x) {
        d[channels * x] = s[4 * x + r], d[channels * x + 1] = s[4 * x + g];
        d[channels * x + 2] = s[4 * x + b];
        if constexpr (a >= 0) d[channels * x + 3] = s[4 * x + a];
      }
      continue;
    }
    const std::uint8_t* u = s - stride;
    for (int x = 0; x < width; ++x) {
      d[channels * x] = static_cast<std::uint8_t>(s[4 * x + r] - u[4 * x + r]);
      d[channels * x + 1] = static_cast<std::uint8_t>(s[4 * x + g] - u[4 * x + g]);
      d[channels * x + 2] = static_cast<std::uint8_t>(s[4 * x + b] - u[4 * x + b]);
      if constexpr (a >= 0)
        d[channels * x + 3] = static_cast<std::uint8_t>(s[4 * x + a] - u[4 * x + a]);
    }
  }
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void filterUp(const std::uint8_t* rows, std::ptrdiff_t stride, int width, int height,
              PixelOrder order, int alpha, std::uint8_t* out) {
  if (order.r == 0 && order.g == 1 && order.b == 2 && alpha == 3)
    filterUpOrder<0, 1, 2, 3>(rows, stride, width, height, out);
  else if (order.r == 0 && order.g == 1 && order.b == 2 && alpha < 0)
    filterUpOrder<0, 1, 2, -1>(rows, stride, width, height, out);
  else if (order.r == 2 && order.g == 1 && order.b == 0 && alpha < 0)
    filterUpOrder<2, 1, 0, -1>(rows, stride, width, height, out);
  else filterUpOrder<1, 2, 3, -1>(rows, stride, width, height, out);  // supported() checked
}

bool supported(PixelOrder order, int alpha) {
  const bool rgb = order.r == 0 && order.g == 1 && order.b == 2;
  return (rgb && (alpha == 3 || alpha < 0)) ||
         (alpha < 0 && ((order.r == 2 && order.g == 1 && order.b == 0) ||
                        (order.r == 1 && order.g == 2 && order.b == 3)));
}

// Per thread (frames are encoded on the render workers): the filtered rows, the file, and a
// libdeflate compressor of the last level used, reused from frame to frame.
struct Encoder {
  // Only grown (resizing a vector up zero-fills it): `fileSize` is the file's length.
  std::vector<std::uint8_t> filtered, file;
  std::size_t fileSize = 0;
  libdeflate_compressor* compressor = nullptr;
  int level = -1;
  ~Encoder() { libdeflate_free_compressor(compressor); }
  libdeflate_compressor* at(int l) {
    if (l != level) {
      libdeflate_free_compressor(compressor);
      compressor = libdeflate_alloc_compressor(l);
      level = compressor ? l : -1;
      if (!compressor) throw std::runtime_error("PNG encoding: out of memory");
    }
    return compressor;
  }
};

Encoder& threadEncoder() {
  thread_local Encoder encoder;
  return encoder;
}

// A chunk: its length and type (kChunkHead bytes), its data, its CRC-32 of type and data.
constexpr std::size_t kChunkHead = 8, kChunkTail = 4;
// Writes the CRC of the chunk at `chunk` with `length` bytes of data.
void chunkEnd(std::uint8_t* chunk, std::uint32_t length) {
  putBigEndian(chunk + kChunkHead + length,
               libdeflate_crc32(0, chunk + 4, static_cast<std::size_t>(length) + 4));
}

constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
constexpr std::size_t kIhdrData = 13;
constexpr std::size_t kHeader = sizeof kSignature + kChunkHead + kIhdrData + kChunkTail;
// One IDAT chunk holds the whole zlib stream; a chunk's length must stay below 2^31 (PNG, 5.3),
// which a picture of up to 16384 x 16384 px (the readers' limit) never reaches, even stored.
constexpr std::size_t kMaxChunk = 0x7fffffff;

// The whole file into e.file.
void encodeInto(Encoder& e, const std::uint8_t* rows, std::ptrdiff_t stride, int width, int height,
                PixelOrder order, int alpha, int compression) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("encodePng: empty image");
  if (compression < 0 || compression > 9)
    throw std::invalid_argument("encodePng: compression must be 0..9");
  // Checked here, not in filterUp: an exception thrown inside a target_clones function ends in
  // std::terminate with GCC 12.2 (tried).
  if (!supported(order, alpha)) throw std::invalid_argument("encodePng: unsupported pixel order");
  const int channels = alpha < 0 ? 3 : 4;
  const std::size_t rowBytes = static_cast<std::size_t>(width) * channels + 1;
  const std::size_t size = rowBytes * static_cast<std::size_t>(height);
  if (e.filtered.size() < size) e.filtered.resize(size);
  filterUp(rows, stride, width, height, order, alpha, e.filtered.data());

  // The zlib stream goes after the header and the first IDAT chunk's length and type.
  const std::size_t zStart = kHeader + kChunkHead;
  std::size_t zSize = 0;
  bool done = false;
  if (compression == 1) {
    std::size_t deflated = 0;
    // 8:1 or better, else libdeflate (a photograph filtered with Up: ~3:1 at level 1).
    if (deflateRuns(e.filtered.data(), size, size / 8 + 1024, e.file, zStart + 2, deflated)) {
      std::uint8_t* z = e.file.data() + zStart;
      z[0] = 0x78, z[1] = 0x01;  // deflate, 32 KiB window; (0x78 * 256 + 0x01) % 31 == 0
      putBigEndian(z + 2 + deflated, libdeflate_adler32(1, e.filtered.data(), size));
      zSize = deflated + 6;
      done = true;
    }
  }
  if (!done) {
    libdeflate_compressor* c = e.at(compression);
    const std::size_t bound = libdeflate_zlib_compress_bound(c, size);
    if (e.file.size() < zStart + bound) e.file.resize(zStart + bound);
    zSize = libdeflate_zlib_compress(c, e.filtered.data(), size, e.file.data() + zStart, bound);
    if (zSize == 0) throw std::runtime_error("PNG encoding: the compressed data does not fit");
  }

  if (zSize > kMaxChunk) throw std::runtime_error("PNG encoding: the picture is too large");
  const std::size_t total = kHeader + kChunkHead + zSize + kChunkTail + kChunkHead + kChunkTail;
  if (e.file.size() < total) e.file.resize(total);
  std::uint8_t* f = e.file.data();
  std::memcpy(f, kSignature, sizeof kSignature);
  std::uint8_t* ihdr = f + sizeof kSignature;
  putBigEndian(ihdr, kIhdrData);
  std::memcpy(ihdr + 4, "IHDR", 4);
  putBigEndian(ihdr + 8, static_cast<std::uint32_t>(width));
  putBigEndian(ihdr + 12, static_cast<std::uint32_t>(height));
  ihdr[16] = 8;                        // bit depth
  ihdr[17] = alpha < 0 ? 2 : 6;        // colour type: truecolour, or with alpha
  ihdr[18] = ihdr[19] = ihdr[20] = 0;  // deflate, adaptive filtering, no interlace
  chunkEnd(ihdr, kIhdrData);
  std::uint8_t* chunk = f + kHeader;
  putBigEndian(chunk, static_cast<std::uint32_t>(zSize));
  std::memcpy(chunk + 4, "IDAT", 4);
  chunkEnd(chunk, static_cast<std::uint32_t>(zSize));
  chunk += kChunkHead + zSize + kChunkTail;
  putBigEndian(chunk, 0);
  std::memcpy(chunk + 4, "IEND", 4);
  chunkEnd(chunk, 0);
  e.fileSize = total;
}

void writeFile(const std::filesystem::path& file, const Encoder& e) {
  const std::filesystem::path temp = file.string() + ".tmp";
  FILE* fp = std::fopen(temp.c_str(), "wb");
  if (!fp)
    throw std::runtime_error(file.string() + ": cannot open for writing: " + std::strerror(errno));
  const bool wrote = std::fwrite(e.file.data(), 1, e.fileSize, fp) == e.fileSize;
  const bool closed = std::fclose(fp) == 0;
  std::error_code ec;
  if (wrote && closed) std::filesystem::rename(temp, file, ec);
  if (!wrote || !closed || ec) {
    std::filesystem::remove(temp, ec);
    throw std::runtime_error(file.string() + ": cannot write the file");
  }
}

}  // namespace

std::vector<std::uint8_t> encodePng(const std::uint8_t* rows, std::ptrdiff_t stride, int width,
                                    int height, PixelOrder order, int alpha, int compression) {
  Encoder& e = threadEncoder();
  encodeInto(e, rows, stride, width, height, order, alpha, compression);
  return {e.file.begin(), e.file.begin() + static_cast<std::ptrdiff_t>(e.fileSize)};
}

void writePng(const std::filesystem::path& file, const Image& image, int compression) {
  Encoder& e = threadEncoder();
  encodeInto(e, image.rgba.data(), 4 * static_cast<std::ptrdiff_t>(image.width), image.width,
             image.height, {0, 1, 2}, 3, compression);
  writeFile(file, e);
}

namespace detail {
void writePngBgrx(const std::filesystem::path& file, const unsigned char* data, int stride,
                  int width, int height, int compression) {
  Encoder& e = threadEncoder();
  encodeInto(e, data, stride, width, height, {2, 1, 0}, -1, compression);
  writeFile(file, e);
}
}  // namespace detail

}  // namespace sc::render
