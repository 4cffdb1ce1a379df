// The physical layer of E57 (ASTM E2807): the 48-byte file header and the
// 1024-byte pages, each 1020 bytes of payload plus a big-endian CRC-32C of
// them. Readers address the payload by logical offset (checksums skipped).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "input_file.h"

namespace scan2bim::formats::internal {

constexpr uint64_t kE57PageSize = 1024;
constexpr uint64_t kE57PagePayload = 1020;

// CRC-32C (Castagnoli), as E57 page checksums use.
uint32_t Crc32c(const uint8_t* data, size_t n);

struct E57Header {
  uint32_t major = 0, minor = 0;
  uint64_t physical_length = 0;
  uint64_t xml_physical_offset = 0;
  uint64_t xml_logical_length = 0;
  uint64_t page_size = 0;
};

class E57Pages {
 public:
  // Opens the file and checks its header; throws Error("read", path, ...).
  explicit E57Pages(const std::string& path);

  const E57Header& header() const { return header_; }
  const std::string& path() const { return file_.path(); }
  // Logical bytes in the file (payload of every page).
  uint64_t logical_size() const { return pages_ * kE57PagePayload; }
  // The logical offset of a physical one; throws when it points into a checksum.
  uint64_t ToLogical(uint64_t physical, const std::string& what) const;
  // Copies n logical bytes from `logical`, verifying the checksum of every page
  // touched the first time it is loaded; throws naming the byte offset.
  void Read(uint64_t logical, size_t n, uint8_t* out);

 private:
  void Load(uint64_t page);

  InputFile file_;
  E57Header header_;
  uint64_t pages_ = 0;
  std::vector<uint8_t> chunk_;  // kChunkPages verified physical pages
  uint64_t chunk_first_ = 0, chunk_count_ = 0;
};

}  // namespace scan2bim::formats::internal
