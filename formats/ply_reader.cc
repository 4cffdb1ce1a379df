// PLY reader: ASCII and binary (both byte orders), any vertex property order
// and type; other elements (faces, ...) are skipped, lists included.
#include <cmath>
#include <cstring>
#include <memory>
#include <sstream>

#include "internal/chunk_reader.h"
#include "internal/columns.h"
#include "internal/ply_binary.h"
#include "internal/ply_header.h"
#include "internal/readers.h"
#include "internal/text_scan.h"
#include "scan2bim/core/error.h"

namespace scan2bim::formats::internal {
namespace {

// The vertex data as fixed-size records of the scalar properties only.
struct VertexRecords {
  const uint8_t* base = nullptr;
  size_t stride = 0;
  bool swap = false;
  std::vector<uint8_t> storage;  // when records had to be repacked
};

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

// Where each vertex property goes, over records at `base`.
ColumnMap MapColumns(const PlyElement& ve, const uint8_t* base, size_t stride, bool swap) {
  ColumnMap map;
  size_t offset = 0;
  for (const auto& p : ve.props) {
    if (p.is_list) continue;
    // No vertices: no records either (a null base must not be offset).
    Column c{base ? base + offset : nullptr, stride, p.type, swap};
    offset += ScalarSize(p.type);
    const std::string& n = p.name;
    int axis = n == "x" ? 0 : n == "y" ? 1 : n == "z" ? 2 : -1;
    if (axis >= 0) {
      map.xyz[axis] = c;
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
  return map;
}

class PlyChunks : public ChunkReader {
 public:
  explicit PlyChunks(const MappedFile& f);
  bool Next(size_t max_records, PointCloud* chunk) override;

 private:
  void SkipBinary();
  void SkipAscii();
  bool NextAsciiValue(double* v, const char* kind, const std::string& name);
  Error Truncated(const PlyElement& e, uint64_t found) const;
  void SkipAsciiList(double count, const PlyElement& e, const PlyProperty& prop, uint64_t i);
  VertexRecords BinaryChunk(size_t m);
  VertexRecords AsciiChunk(size_t m);
  void FirstChunk(const ColumnMap& map, size_t m);
  void Stations(PointCloud* chunk);

  const MappedFile& f_;
  PlyHeader h_;
  const PlyElement* ve_ = nullptr;
  size_t vi_ = 0;
  bool swap_ = false;
  const uint8_t* p_ = nullptr;  // the next vertex's first byte
  size_t avail_ = 0;            // binary: bytes from p_ to the end
  uint64_t done_ = 0;           // vertices read
  bool first_ = true;
  bool have_offset_ = false;
  bool double_xyz_ = false;
  std::vector<Eigen::Vector3d> origins_;  // file coordinates
  double color_scale_ = 0;                // fixed by the first chunk
  bool stations_ = false;                 // `station` indexes origins_ (first chunk)
};

PlyChunks::PlyChunks(const MappedFile& f) : f_(f), h_(ParsePlyHeader(f)) {
  vi_ = h_.elements.size();
  for (size_t i = 0; i < h_.elements.size(); ++i) {
    if (h_.elements[i].name == "vertex") {
      vi_ = i;
      break;
    }
  }
  if (vi_ == h_.elements.size()) throw Error("read", f.path(), "PLY file has no vertex element");
  ve_ = &h_.elements[vi_];
  meta_.format = "ply";
  for (const auto& p : ve_->props) meta_.fields.push_back(p.name);
  int axes = 0;  // bit mask, checked before touching the data
  for (const auto& p : ve_->props) {
    if (p.is_list) continue;
    axes |= (p.name == "x") | (p.name == "y") << 1 | (p.name == "z") << 2;
    double_xyz_ |=
        (p.name == "x" || p.name == "y" || p.name == "z") && p.type == ScalarType::kFloat64;
  }
  if (axes != 7) throw Error("read", f.path(), "PLY vertex element lacks an x, y or z property");
  for (const auto& c : h_.comments) {
    Eigen::Vector3d v;
    if (ParseVectorComment(c, "sensor_origin", &v)) origins_.push_back(v);
    if (ParseVectorComment(c, "offset", &v)) meta_.offset = v, have_offset_ = true;
  }
  declared_ = ve_->count;
  swap_ = h_.encoding == PlyEncoding::kBinaryBigEndian;
  p_ = f.data() + h_.data_offset;
  avail_ = f.size() - h_.data_offset;
  if (h_.encoding == PlyEncoding::kAscii) {
    SkipAscii();
  } else {
    SkipBinary();
  }
}

// Binary: steps over the elements before the vertex element and checks the
// vertex element fits in what is left.
void PlyChunks::SkipBinary() {
  for (size_t ei = 0; ei <= vi_; ++ei) {
    const PlyElement& e = h_.elements[ei];
    const size_t min_bytes = MinInstanceBytes(e);
    if (min_bytes > 0 && e.count > avail_ / min_bytes) {
      throw Error("read", f_.path(),
                  "truncated PLY data: header says " + std::to_string(e.count) + " " + e.name +
                      " elements of at least " + std::to_string(min_bytes) + " bytes, but only " +
                      std::to_string(avail_ / min_bytes) + " fit in the file");
    }
    if (ei == vi_) return;
    for (uint64_t i = 0; i < e.count; ++i) {
      const size_t n = e.HasLists() ? WalkListInstance(f_, e, p_, avail_, swap_, i) : min_bytes;
      p_ += n;
      avail_ -= n;
    }
  }
}

// The vertex records of the next m vertices: in place, or repacked when
// vertices carry lists.
VertexRecords PlyChunks::BinaryChunk(size_t m) {
  if (!ve_->HasLists()) {
    VertexRecords out{p_, MinInstanceBytes(*ve_), swap_, {}};
    p_ += m * out.stride;
    avail_ -= m * out.stride;
    return out;
  }
  VertexRecords out;
  out.stride = ve_->ScalarBytes();
  out.swap = swap_;
  out.storage.resize(m * out.stride);
  for (size_t j = 0; j < m; ++j) {
    const size_t n = WalkListInstance(f_, *ve_, p_, avail_, swap_, done_ + j);
    CopyScalars(*ve_, p_, swap_, out.storage.data() + j * out.stride);
    p_ += n;
    avail_ -= n;
  }
  out.base = out.storage.data();
  return out;
}

// ASCII: `kind` and `name` only build the message of an error.
Error PlyChunks::Truncated(const PlyElement& e, uint64_t found) const {
  return Error("read", f_.path(),
               "truncated PLY data: header says " + std::to_string(e.count) + " " + e.name +
                   " elements, found " + std::to_string(found));
}

// An ASCII list of element i: its count (read as `count`) checked, its values skipped.
void PlyChunks::SkipAsciiList(double count, const PlyElement& e, const PlyProperty& prop,
                              uint64_t i) {
  if (!(count >= 0) || count > 1e9 || count != std::floor(count)) {
    throw Error("read", f_.path(),
                "line " + std::to_string(LineNumberAt(f_.chars(), (const char*)p_)) +
                    ": invalid list count " + std::to_string(count) + " for property '" +
                    prop.name + "'");
  }
  double v;
  for (size_t k = 0, n = static_cast<size_t>(count); k < n; ++k)
    if (!NextAsciiValue(&v, "list", prop.name)) throw Truncated(e, i);
}

bool PlyChunks::NextAsciiValue(double* v, const char* kind, const std::string& name) {
  const char* begin = f_.chars();
  const char* end = begin + f_.size();
  const char* p = SkipSpace(reinterpret_cast<const char*>(p_), end);
  p_ = reinterpret_cast<const uint8_t*>(p);
  if (p >= end) return false;
  const char* q = ParseNumber(p, end, v);
  if (!q) {
    throw Error("read", f_.path(),
                "line " + std::to_string(LineNumberAt(begin, p)) + ": non-numeric value " +
                    QuoteToken(p, end) + " for " + kind + " '" + name + "'");
  }
  p_ = reinterpret_cast<const uint8_t*>(q);
  return true;
}

// ASCII: reads the token stream up to the vertex element and checks the
// vertex element can fit in what is left.
void PlyChunks::SkipAscii() {
  const char* end = f_.chars() + f_.size();
  for (size_t ei = 0; ei <= vi_; ++ei) {
    const PlyElement& e = h_.elements[ei];
    // Every value takes at least two bytes (a digit and a separator).
    const size_t min_chars = 2 * std::max<size_t>(1, e.props.size());
    const size_t avail = static_cast<size_t>(end - reinterpret_cast<const char*>(p_)) + 1;
    if (e.count > avail / min_chars) {
      throw Error("read", f_.path(),
                  "PLY header says " + std::to_string(e.count) + " " + e.name +
                      " elements but the file can hold at most " +
                      std::to_string(avail / min_chars));
    }
    if (ei == vi_) return;
    for (uint64_t i = 0; i < e.count; ++i) {
      for (const auto& prop : e.props) {
        double v;
        if (!NextAsciiValue(&v, "property", prop.name)) throw Truncated(e, i);
        if (prop.is_list) SkipAsciiList(v, e, prop, i);
      }
    }
  }
}

// ASCII: the next m vertices' scalars stored as native records.
VertexRecords PlyChunks::AsciiChunk(size_t m) {
  const PlyElement& e = *ve_;
  VertexRecords out;
  out.stride = e.ScalarBytes();
  out.storage.resize(m * out.stride);
  for (size_t j = 0; j < m; ++j) {
    const uint64_t i = done_ + j;
    uint8_t* dst = out.storage.data() + j * out.stride;
    for (const auto& prop : e.props) {
      double v;
      if (!NextAsciiValue(&v, "property", prop.name)) throw Truncated(e, i);
      if (!prop.is_list) {
        StoreScalar(dst, prop.type, v);
        dst += ScalarSize(prop.type);
        continue;
      }
      SkipAsciiList(v, e, prop, i);
    }
  }
  out.base = out.storage.data();
  return out;
}

// The decisions a whole read takes on all records: the offset of double
// coordinates without an offset comment, and the sensor origins relative to it.
void PlyChunks::FirstChunk(const ColumnMap& map, size_t m) {
  if (!have_offset_ && double_xyz_) {
    Eigen::Vector3d lo, hi;
    if (ColumnBounds(map, m, &lo, &hi)) meta_.offset = ChooseOffset(lo, hi);
  }
  for (const auto& o : origins_) meta_.sensor_origins.push_back((o - meta_.offset).cast<float>());
}

// Our writer's convention: with origins in the comments, `station` indexes them.
void PlyChunks::Stations(PointCloud* chunk) {
  auto st = chunk->int_fields.find("station");
  if (origins_.empty() || st == chunk->int_fields.end()) return;
  if (first_) {
    bool in_range = true;
    for (int32_t s : st->second) in_range &= s >= 0 && static_cast<size_t>(s) < origins_.size();
    stations_ = in_range;
    if (!in_range) {
      chunk->warnings.push_back("'station' values do not index the " +
                                std::to_string(origins_.size()) +
                                " sensor_origin comments; kept as an int field");
    }
  }
  if (!stations_) return;
  chunk->origin_index = std::move(st->second);
  chunk->int_fields.erase(st);
}

bool PlyChunks::Next(size_t max_records, PointCloud* chunk) {
  ResetChunk(chunk);
  const size_t m = static_cast<size_t>(std::min<uint64_t>(max_records, ve_->count - done_));
  if (m == 0 && !first_) return false;
  VertexRecords rec = h_.encoding == PlyEncoding::kAscii ? AsciiChunk(m) : BinaryChunk(m);
  const ColumnMap map = MapColumns(*ve_, m ? rec.base : nullptr, rec.stride, rec.swap);
  if (first_) FirstChunk(map, m);
  DecodeColumns(map, m, meta_.offset, chunk, &color_scale_);
  Stations(chunk);
  first_ = false;
  done_ += m;
  f_.Release(static_cast<size_t>(p_ - f_.data()));
  AfterChunk(chunk);
  return m > 0;
}

}  // namespace

PointCloud ReadPly(const MappedFile& f) {
  PlyChunks reader(f);
  return ReadWhole(reader, f.path());
}

std::unique_ptr<ChunkReader> OpenPlyChunks(const MappedFile& f) {
  return std::make_unique<PlyChunks>(f);
}

}  // namespace scan2bim::formats::internal
