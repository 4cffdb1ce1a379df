// PLY reader: ASCII and binary (both byte orders), any vertex property order
// and type; other elements (faces, ...) are skipped, lists included.
#include <cmath>
#include <cstring>
#include <sstream>

#include "columns.h"
#include "ply_header.h"
#include "readers.h"
#include "scan2bim/core/error.h"
#include "text_scan.h"

namespace scan2bim::formats_internal {
namespace {

// The vertex data as fixed-size records of the scalar properties only.
struct VertexRecords {
  const uint8_t* base = nullptr;
  size_t stride = 0;
  bool swap = false;
  std::vector<uint8_t> storage;  // when records had to be repacked
};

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

// Size of the binary instance at p, or 0 when it overruns `avail` bytes or a
// list count is negative.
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

// Binary: skips the elements before the vertex element and locates (or
// repacks, when vertices carry lists) the vertex records.
VertexRecords BinaryVertices(const MappedFile& f, const PlyHeader& h, size_t vi) {
  const bool swap = h.encoding == PlyEncoding::kBinaryBigEndian;
  const uint8_t* p = f.data() + h.data_offset;
  size_t avail = f.size() - h.data_offset;
  for (size_t ei = 0; ei <= vi; ++ei) {
    const PlyElement& e = h.elements[ei];
    const size_t min_bytes = MinInstanceBytes(e);
    const bool is_vertex = ei == vi;
    if (min_bytes > 0 && e.count > avail / min_bytes) {
      throw Error("read", f.path(),
                  "truncated PLY data: header says " + std::to_string(e.count) + " " + e.name +
                      " elements of at least " + std::to_string(min_bytes) + " bytes, but only " +
                      std::to_string(avail / min_bytes) + " fit in the file");
    }
    if (!e.HasLists()) {
      if (is_vertex) return {p, min_bytes, swap, {}};
      p += e.count * min_bytes;
      avail -= e.count * min_bytes;
      continue;
    }
    VertexRecords out;
    const size_t stride = e.ScalarBytes();
    if (is_vertex) out.storage.resize(e.count * stride);
    for (uint64_t i = 0; i < e.count; ++i) {
      size_t n = BinaryInstanceSize(e, p, avail, swap);
      if (n == 0) {
        throw Error("read", f.path(),
                    "truncated or corrupt PLY data in " + e.name + " element " + std::to_string(i) +
                        " of " + std::to_string(e.count));
      }
      if (is_vertex) {
        // Copy the scalar properties, stepping over each list.
        uint8_t* dst = out.storage.data() + i * stride;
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
      p += n;
      avail -= n;
    }
    if (is_vertex) {
      out.base = out.storage.data();
      out.stride = stride;
      out.swap = swap;
      return out;
    }
  }
  return {};  // unreachable: vi < elements.size()
}

// ASCII: reads the whole token stream up to the vertex element, storing the
// vertex scalars as native records.
VertexRecords AsciiVertices(const MappedFile& f, const PlyHeader& h, size_t vi) {
  const char* begin = f.chars();
  const char* end = begin + f.size();
  const char* p = begin + h.data_offset;
  // `kind` and `name` only build the message of an error.
  auto next = [&](double* v, const char* kind, const std::string& name) {
    p = SkipSpace(p, end);
    if (p >= end) return false;
    const char* q = ParseNumber(p, end, v);
    if (!q) {
      throw Error("read", f.path(),
                  "line " + std::to_string(LineNumberAt(begin, p)) + ": non-numeric value " +
                      QuoteToken(p, end) + " for " + kind + " '" + name + "'");
    }
    p = q;
    return true;
  };
  for (size_t ei = 0; ei <= vi; ++ei) {
    const PlyElement& e = h.elements[ei];
    const bool is_vertex = ei == vi;
    // Every value takes at least two bytes (a digit and a separator).
    const size_t min_chars = 2 * std::max<size_t>(1, e.props.size());
    const size_t avail = static_cast<size_t>(end - p) + 1;
    if (e.count > avail / min_chars) {
      throw Error("read", f.path(),
                  "PLY header says " + std::to_string(e.count) + " " + e.name +
                      " elements but the file can hold at most " +
                      std::to_string(avail / min_chars));
    }
    VertexRecords out;
    const size_t stride = e.ScalarBytes();
    if (is_vertex) out.storage.resize(e.count * stride);
    for (uint64_t i = 0; i < e.count; ++i) {
      uint8_t* dst = is_vertex ? out.storage.data() + i * stride : nullptr;
      for (const auto& prop : e.props) {
        double v;
        auto truncated = [&]() {
          return Error("read", f.path(),
                       "truncated PLY data: header says " + std::to_string(e.count) + " " + e.name +
                           " elements, found " + std::to_string(i));
        };
        if (!next(&v, "property", prop.name)) throw truncated();
        if (!prop.is_list) {
          if (dst) {
            StoreScalar(dst, prop.type, v);
            dst += ScalarSize(prop.type);
          }
          continue;
        }
        if (!(v >= 0) || v > 1e9 || v != std::floor(v)) {
          throw Error("read", f.path(),
                      "line " + std::to_string(LineNumberAt(begin, p)) + ": invalid list count " +
                          std::to_string(v) + " for property '" + prop.name + "'");
        }
        for (size_t k = 0, n = static_cast<size_t>(v); k < n; ++k) {
          if (!next(&v, "list", prop.name)) throw truncated();
        }
      }
    }
    if (is_vertex) {
      out.base = out.storage.data();
      out.stride = stride;
      return out;
    }
  }
  return {};
}

bool IsAny(const std::string& s, std::initializer_list<const char*> names) {
  for (const char* n : names) {
    if (s == n) return true;
  }
  return false;
}

// Parses "scan2bim <key> X Y Z" comments; false when the comment is not one.
bool ParseVectorComment(const std::string& c, const char* key, Eigen::Vector3d* v) {
  std::istringstream in(c);  // header comments only: a handful of lines
  std::string tag, k;
  if (!(in >> tag >> k) || tag != "scan2bim" || k != key) return false;
  return static_cast<bool>(in >> (*v)[0] >> (*v)[1] >> (*v)[2]);
}

// CloudCompare's convention: an int property `scalar_<name>` (labels.ply's
// scalar_class, scalar_room, scalar_element) is the field `<name>`, unless the
// file also has a property `<name>`.
std::string IntFieldName(const PlyElement& e, const std::string& n) {
  const std::string prefix = "scalar_";
  if (n.size() <= prefix.size() || n.compare(0, prefix.size(), prefix) != 0) return n;
  const std::string bare = n.substr(prefix.size());
  for (const auto& p : e.props)
    if (p.name == bare) return n;
  return bare;
}

}  // namespace

PointCloud ReadPly(const MappedFile& f) {
  PlyHeader h = ParsePlyHeader(f);
  size_t vi = h.elements.size();
  for (size_t i = 0; i < h.elements.size(); ++i) {
    if (h.elements[i].name == "vertex") {
      vi = i;
      break;
    }
  }
  if (vi == h.elements.size()) throw Error("read", f.path(), "PLY file has no vertex element");
  const PlyElement& ve = h.elements[vi];

  PointCloud cloud;
  cloud.format = "ply";
  for (const auto& p : ve.props) cloud.fields.push_back(p.name);

  int axes = 0;  // bit mask, checked before touching the data
  for (const auto& p : ve.props) {
    if (!p.is_list) axes |= (p.name == "x") | (p.name == "y") << 1 | (p.name == "z") << 2;
  }
  if (axes != 7) throw Error("read", f.path(), "PLY vertex element lacks an x, y or z property");

  VertexRecords rec =
      h.encoding == PlyEncoding::kAscii ? AsciiVertices(f, h, vi) : BinaryVertices(f, h, vi);
  ColumnMap map;
  bool double_xyz = false;
  size_t offset = 0;
  for (const auto& p : ve.props) {
    if (p.is_list) continue;
    // No vertices: no records either (a null base must not be offset).
    Column c{rec.base ? rec.base + offset : nullptr, rec.stride, p.type, rec.swap};
    offset += ScalarSize(p.type);
    const std::string& n = p.name;
    int axis = n == "x" ? 0 : n == "y" ? 1 : n == "z" ? 2 : -1;
    if (axis >= 0) {
      map.xyz[axis] = c;
      double_xyz |= p.type == ScalarType::kFloat64;
    } else if (IsAny(n, {"nx", "normal_x"})) {
      map.normal[0] = c;
    } else if (IsAny(n, {"ny", "normal_y"})) {
      map.normal[1] = c;
    } else if (IsAny(n, {"nz", "normal_z"})) {
      map.normal[2] = c;
    } else if (IsAny(n, {"red", "r", "diffuse_red"})) {
      map.color[0] = c;
    } else if (IsAny(n, {"green", "g", "diffuse_green"})) {
      map.color[1] = c;
    } else if (IsAny(n, {"blue", "b", "diffuse_blue"})) {
      map.color[2] = c;
    } else if (IsAny(n, {"intensity", "scalar_intensity", "scalar_Intensity"})) {
      map.intensity = c;
    } else if (IsIntegerType(p.type) && !IsAny(n, {"alpha", "a", "diffuse_alpha"})) {
      map.ints.emplace_back(IntFieldName(ve, n), c);
    }
  }

  std::vector<Eigen::Vector3d> origins;
  bool have_offset = false;
  for (const auto& c : h.comments) {
    Eigen::Vector3d v;
    if (ParseVectorComment(c, "sensor_origin", &v)) origins.push_back(v);
    if (ParseVectorComment(c, "offset", &v)) {
      cloud.offset = v;
      have_offset = true;
    }
  }
  if (!have_offset && double_xyz) {
    Eigen::Vector3d lo, hi;
    if (ColumnBounds(map, ve.count, &lo, &hi)) cloud.offset = ChooseOffset(lo, hi);
  }
  DecodeColumns(map, ve.count, cloud.offset, &cloud);
  for (const auto& o : origins) cloud.sensor_origins.push_back((o - cloud.offset).cast<float>());

  // Our writer's convention: with origins in the comments, `station` indexes them.
  auto st = cloud.int_fields.find("station");
  if (!origins.empty() && st != cloud.int_fields.end()) {
    bool in_range = true;
    for (int32_t s : st->second) in_range &= s >= 0 && static_cast<size_t>(s) < origins.size();
    if (in_range) {
      cloud.origin_index = std::move(st->second);
      cloud.int_fields.erase(st);
    } else {
      cloud.warnings.push_back("'station' values do not index the " +
                               std::to_string(origins.size()) +
                               " sensor_origin comments; kept as an int field");
    }
  }
  FinishCloud(f.path(), &cloud);
  return cloud;
}

}  // namespace scan2bim::formats_internal
