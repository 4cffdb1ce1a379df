#include "internal/e57_pages.h"

#include <array>
#include <cstring>

#include "internal/bytes.h"
#include "scan2bim/core/error.h"

namespace scan2bim::formats::internal {
namespace {

// Pages read per pread: 256 KiB, a bounded buffer whatever the file size.
constexpr uint64_t kChunkPages = 256;

std::array<uint32_t, 256> CrcTable() {
  std::array<uint32_t, 256> t{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ ((c & 1) ? 0x82F63B78u : 0u);
    t[i] = c;
  }
  return t;
}

uint32_t Crc32cTable(const uint8_t* p, size_t n) {
  static const std::array<uint32_t, 256> table = CrcTable();
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) c = table[(c ^ p[i]) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

#if defined(__x86_64__)
__attribute__((target("sse4.2"))) uint32_t Crc32cSse(const uint8_t* p, size_t n) {
  uint64_t c = 0xFFFFFFFFu;
  size_t i = 0;
  for (; i + 8 <= n; i += 8) c = __builtin_ia32_crc32di(c, LoadLE<uint64_t>(p + i));
  uint32_t c32 = static_cast<uint32_t>(c);
  for (; i < n; ++i) c32 = __builtin_ia32_crc32qi(c32, p[i]);
  return c32 ^ 0xFFFFFFFFu;
}
#endif

std::string PageError(uint64_t page) {
  return "E57 page checksum mismatch in the page at byte offset " +
         std::to_string(page * kE57PageSize) + " (page " + std::to_string(page) +
         "): the file is corrupt";
}

}  // namespace

uint32_t Crc32c(const uint8_t* data, size_t n) {
#if defined(__x86_64__)
  static const bool sse = __builtin_cpu_supports("sse4.2");
  if (sse) return Crc32cSse(data, n);
#endif
  return Crc32cTable(data, n);
}

E57Pages::E57Pages(const std::string& path) : file_(path) {
  uint8_t h[48];
  if (file_.ReadAt(0, 48, h) != 48 || std::memcmp(h, "ASTM-E57", 8) != 0) {
    throw Error("read", path, "not an E57 file (no ASTM-E57 signature)");
  }
  header_.major = LoadLE<uint32_t>(h + 8);
  header_.minor = LoadLE<uint32_t>(h + 12);
  header_.physical_length = LoadLE<uint64_t>(h + 16);
  header_.xml_physical_offset = LoadLE<uint64_t>(h + 24);
  header_.xml_logical_length = LoadLE<uint64_t>(h + 32);
  header_.page_size = LoadLE<uint64_t>(h + 40);
  if (header_.major != 1) {
    throw Error("read", path,
                "unsupported E57 version " + std::to_string(header_.major) + "." +
                    std::to_string(header_.minor));
  }
  if (header_.page_size != kE57PageSize) {
    throw Error("read", path,
                "unsupported E57 page size " + std::to_string(header_.page_size) + " (not 1024)");
  }
  if (header_.physical_length > file_.size()) {
    throw Error("read", path,
                "truncated E57 file: the header says " + std::to_string(header_.physical_length) +
                    " bytes, the file has " + std::to_string(file_.size()));
  }
  if (header_.physical_length % kE57PageSize != 0 || header_.physical_length == 0) {
    throw Error("read", path,
                "invalid E57 file length " + std::to_string(header_.physical_length) +
                    " (not a whole number of 1024-byte pages)");
  }
  pages_ = header_.physical_length / kE57PageSize;
}

uint64_t E57Pages::ToLogical(uint64_t physical, const std::string& what) const {
  const uint64_t in_page = physical % kE57PageSize;
  if (in_page >= kE57PagePayload || physical >= header_.physical_length) {
    throw Error("read", path(),
                "invalid E57 " + what + " offset " + std::to_string(physical) +
                    " (inside a page checksum or beyond the end of the file)");
  }
  return physical / kE57PageSize * kE57PagePayload + in_page;
}

void E57Pages::Load(uint64_t page) {
  const uint64_t count = std::min(kChunkPages, pages_ - page);
  chunk_.resize(count * kE57PageSize);
  const size_t got = file_.ReadAt(page * kE57PageSize, chunk_.size(), chunk_.data());
  if (got != chunk_.size()) {
    throw Error("read", path(),
                "truncated E57 file: short read at byte offset " +
                    std::to_string(page * kE57PageSize + got));
  }
  for (uint64_t k = 0; k < count; ++k) {
    const uint8_t* p = chunk_.data() + k * kE57PageSize;
    if (Crc32c(p, kE57PagePayload) != LoadBE<uint32_t>(p + kE57PagePayload)) {
      chunk_count_ = 0;
      throw Error("read", path(), PageError(page + k));
    }
  }
  chunk_first_ = page;
  chunk_count_ = count;
}

void E57Pages::Read(uint64_t logical, size_t n, uint8_t* out) {
  if (logical > logical_size() || n > logical_size() - logical) {
    throw Error("read", path(),
                "truncated E57 file: " + std::to_string(n) + " bytes at logical offset " +
                    std::to_string(logical) + " run past the end of the file");
  }
  while (n > 0) {
    const uint64_t page = logical / kE57PagePayload;
    const uint64_t in_page = logical % kE57PagePayload;
    if (page < chunk_first_ || page >= chunk_first_ + chunk_count_) Load(page);
    const size_t take = static_cast<size_t>(std::min<uint64_t>(n, kE57PagePayload - in_page));
    std::memcpy(out, chunk_.data() + (page - chunk_first_) * kE57PageSize + in_page, take);
    out += take;
    logical += take;
    n -= take;
  }
}

}  // namespace scan2bim::formats::internal
