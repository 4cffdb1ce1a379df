// Binary PLY element instances (see internal/ply_binary.h).
#include "internal/ply_binary.h"

#include <cstring>
#include <string>

#include "internal/bytes.h"
#include "internal/columns.h"
#include "scan2bim/core/error.h"

namespace scan2bim::formats::internal {

int64_t LoadInteger(const uint8_t* p, ScalarType t, bool swap) {
  auto get = [&](auto v) -> int64_t { return static_cast<int64_t>(swap ? ByteSwap(v) : v); };
  switch (t) {
    case ScalarType::kInt8:
      return get(LoadNative<int8_t>(p));
    case ScalarType::kUInt8:
      return get(LoadNative<uint8_t>(p));
    case ScalarType::kInt16:
      return get(LoadNative<int16_t>(p));
    case ScalarType::kUInt16:
      return get(LoadNative<uint16_t>(p));
    case ScalarType::kInt32:
      return get(LoadNative<int32_t>(p));
    case ScalarType::kUInt32:
      return get(LoadNative<uint32_t>(p));
    default:
      return -1;  // the header parser only allows 8..32-bit integer counts
  }
}

size_t BinaryInstanceSize(const PlyElement& e, const uint8_t* p, size_t avail, bool swap) {
  size_t off = 0;
  for (const auto& prop : e.props) {
    if (!prop.is_list) {
      off += ScalarSize(prop.type);
      continue;
    }
    size_t cs = ScalarSize(prop.count_type);
    if (off + cs > avail) return 0;
    int64_t n = LoadInteger(p + off, prop.count_type, swap);
    if (n < 0) return 0;
    off += cs + static_cast<size_t>(n) * ScalarSize(prop.type);
    if (off > avail) return 0;
  }
  return off <= avail ? off : 0;
}

size_t MinInstanceBytes(const PlyElement& e) {
  size_t n = 0;
  for (const auto& p : e.props) n += ScalarSize(p.is_list ? p.count_type : p.type);
  return n;
}

size_t WalkListInstance(const MappedFile& f, const PlyElement& e, const uint8_t* p, size_t avail,
                        bool swap, uint64_t i) {
  size_t n = BinaryInstanceSize(e, p, avail, swap);
  if (n == 0) {
    throw Error("read", f.path(),
                "truncated or corrupt PLY data in " + e.name + " element " + std::to_string(i) +
                    " of " + std::to_string(e.count));
  }
  return n;
}

void CopyScalars(const PlyElement& e, const uint8_t* p, bool swap, uint8_t* dst) {
  size_t off = 0;
  for (const auto& prop : e.props) {
    if (prop.is_list) {
      int64_t c = LoadInteger(p + off, prop.count_type, swap);
      off += ScalarSize(prop.count_type) + static_cast<size_t>(c) * ScalarSize(prop.type);
    } else {
      size_t s = ScalarSize(prop.type);
      std::memcpy(dst, p + off, s);
      dst += s;
      off += s;
    }
  }
}

}  // namespace scan2bim::formats::internal
