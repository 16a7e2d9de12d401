#include "zip.h"

#include <cstdint>
#include <limits>
#include <stdexcept>

#include <zlib.h>

namespace sc::app::studio {
namespace {

void put16(std::string& out, std::uint32_t v) {
  out.push_back(static_cast<char>(v & 0xff));
  out.push_back(static_cast<char>((v >> 8) & 0xff));
}
void put32(std::string& out, std::uint32_t v) {
  put16(out, v & 0xffff);
  put16(out, v >> 16);
}

}  // namespace

std::string zipStored(const std::vector<ZipEntry>& entries) {
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint32_t>::max();
  if (entries.size() > 0xffff) throw std::runtime_error("zip: more than 65535 files");
  std::string out;
  std::string central;
  for (const ZipEntry& e : entries) {
    if (e.data.size() >= kMax || out.size() >= kMax || e.name.size() > 0xffff)
      throw std::runtime_error("zip: archive past 4 GiB");
    const auto crc = static_cast<std::uint32_t>(
        crc32(0L, reinterpret_cast<const Bytef*>(e.data.data()), static_cast<uInt>(e.data.size())));
    const auto size = static_cast<std::uint32_t>(e.data.size());
    const auto offset = static_cast<std::uint32_t>(out.size());
    const auto nameLength = static_cast<std::uint32_t>(e.name.size());
    // Local file header (4.3.7): version 2.0, no flags, method 0 (stored), DOS time 0.
    put32(out, 0x04034b50);
    put16(out, 20);
    put16(out, 0);
    put16(out, 0);
    put16(out, 0);
    put16(out, 0x21);  // 1980-01-01
    put32(out, crc);
    put32(out, size);
    put32(out, size);
    put16(out, nameLength);
    put16(out, 0);
    out += e.name;
    out += e.data;
    // Central directory header (4.3.12).
    put32(central, 0x02014b50);
    put16(central, 20);
    put16(central, 20);
    put16(central, 0);
    put16(central, 0);
    put16(central, 0);
    put16(central, 0x21);
    put32(central, crc);
    put32(central, size);
    put32(central, size);
    put16(central, nameLength);
    put16(central, 0);
    put16(central, 0);
    put16(central, 0);
    put16(central, 0);
    put32(central, 0);
    put32(central, offset);
    central += e.name;
  }
  if (out.size() + central.size() >= kMax) throw std::runtime_error("zip: archive past 4 GiB");
  const auto centralOffset = static_cast<std::uint32_t>(out.size());
  out += central;
  // End of central directory (4.3.16).
  put32(out, 0x06054b50);
  put16(out, 0);
  put16(out, 0);
  put16(out, static_cast<std::uint32_t>(entries.size()));
  put16(out, static_cast<std::uint32_t>(entries.size()));
  put32(out, static_cast<std::uint32_t>(central.size()));
  put32(out, centralOffset);
  put16(out, 0);
  return out;
}

}  // namespace sc::app::studio
