#pragma once
// A zip archive of stored (uncompressed) files: PNG frames and MP4s are compressed already.
// PKWARE APPNOTE 6.3.x, sections 4.3.7 (local header), 4.3.12 (central directory) and 4.3.16
// (end of central directory); no zip64, so at most 65535 entries and 4 GiB.
#include <string>
#include <vector>

namespace sc::app::studio {

struct ZipEntry {
  std::string name;  // path inside the archive, '/' separated
  std::string data;
};

// Throws std::runtime_error past the limits above.
std::string zipStored(const std::vector<ZipEntry>& entries);

}  // namespace sc::app::studio
