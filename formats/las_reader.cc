// LAS 1.0-1.4 reader, uncompressed point data formats 0-10 (the waveform
// formats read as their base formats). LAZ is refused with a clear message.
#include <cmath>
#include <cstring>
#include <memory>

#include "internal/bytes.h"
#include "internal/chunk_reader.h"
#include "internal/columns.h"
#include "internal/readers.h"
#include "scan2bim/core/error.h"

namespace scan2bim::formats::internal {
namespace {

constexpr const char* kLazCause = "LAZ compression is not supported; decompress with laszip";

// Byte layout of one point data record format.
struct RecordLayout {
  size_t min_bytes;
  int classification;  // byte offset
  bool class_5bit;     // formats 0-5 keep flags in the top three bits
  int gps;             // -1 when absent
  int rgb;             // -1 when absent
  int nir;             // -1 when absent
};

bool LayoutOf(int format, RecordLayout* out) {
  switch (format) {
    case 0:
      *out = {20, 15, true, -1, -1, -1};
      return true;
    case 1:
      *out = {28, 15, true, 20, -1, -1};
      return true;
    case 2:
      *out = {26, 15, true, -1, 20, -1};
      return true;
    case 3:
      *out = {34, 15, true, 20, 28, -1};
      return true;
    case 4:
      *out = {57, 15, true, 20, -1, -1};
      return true;
    case 5:
      *out = {63, 15, true, 20, 28, -1};
      return true;
    case 6:
      *out = {30, 16, false, 22, -1, -1};
      return true;
    case 7:
      *out = {36, 16, false, 22, 30, -1};
      return true;
    case 8:
      *out = {38, 16, false, 22, 30, 36};
      return true;
    case 9:
      *out = {59, 16, false, 22, -1, -1};
      return true;
    case 10:
      *out = {67, 16, false, 22, 30, 36};
      return true;
  }
  return false;
}

// An integer Extra Bytes field (LASF_Spec record 4): read as an int field.
struct ExtraField {
  std::string name;
  size_t offset = 0;  // in the record
  int type = 0;       // Extra Bytes data type 1-6 (u8, i8, u16, i16, u32, i32)
  size_t bytes = 0;
};

// The integer fields an Extra Bytes VLR describes after the format's bytes;
// scaled fields and other types are stepped over.
std::vector<ExtraField> ParseExtraBytes(const uint8_t* p, size_t len, size_t first) {
  static const size_t kSize[] = {0, 1, 1, 2, 2, 4, 4, 8, 8, 4, 8};
  std::vector<ExtraField> out;
  size_t at = first;
  for (size_t k = 0; k + 192 <= len; k += 192) {
    const uint8_t* e = p + k;
    const int type = e[2], options = e[3];
    const size_t bytes = type == 0 ? options : type <= 10 ? kSize[type] : 0;
    if (bytes == 0) break;  // arrays of the deprecated types: layout unknown
    const bool scaled = (options & (1 << 3)) != 0;
    if (type >= 1 && type <= 6 && !scaled)
      out.push_back({std::string(reinterpret_cast<const char*>(e + 4),
                                 strnlen(reinterpret_cast<const char*>(e + 4), 32)),
                     at, type, bytes});
    at += bytes;
  }
  return out;
}

int32_t LoadExtra(const uint8_t* r, int type) {
  switch (type) {
    case 1:
      return r[0];
    case 2:
      return static_cast<int8_t>(r[0]);
    case 3:
      return LoadLE<uint16_t>(r);
    case 4:
      return LoadLE<int16_t>(r);
    case 5:
      return static_cast<int32_t>(LoadLE<uint32_t>(r));
    default:
      return LoadLE<int32_t>(r);
  }
}

struct LasLayout {
  RecordLayout layout;
  std::vector<ExtraField> extra;
  size_t record_len = 0;
  uint64_t count = 0;
  uint64_t point_offset = 0;
  double scale[3], off[3], bmin[3], bmax[3];
};

class LasChunks : public ChunkReader {
 public:
  explicit LasChunks(const MappedFile& f);
  bool Next(size_t max_records, PointCloud* chunk) override;

 private:
  void FirstChunk(const uint8_t* rec, size_t m);

  const MappedFile& f_;
  LasLayout l_;
  uint64_t done_ = 0;
  bool first_ = true;
  int shift_bits_ = 0;  // 8 for 16-bit colours (first chunk)
};

// The public header block's fields the reader needs (LAS 1.0-1.4), checked.
struct LasHeader {
  size_t header_size = 0, record_len = 0;
  uint64_t point_offset = 0, count = 0;
  uint32_t num_vlrs = 0;
  uint8_t format = 0;
};

LasHeader ReadLasHeader(const MappedFile& f) {
  const std::string& path = f.path();
  const uint8_t* d = f.data();
  const size_t size = f.size();
  if (size < 227 || std::memcmp(d, "LASF", 4) != 0) {
    throw Error("read", path,
                "not a LAS file (no LASF signature or header shorter than 227 bytes)");
  }
  const int major = d[24], minor = d[25];
  LasHeader h;
  h.header_size = LoadLE<uint16_t>(d + 94);
  h.point_offset = LoadLE<uint32_t>(d + 96);
  h.num_vlrs = LoadLE<uint32_t>(d + 100);
  h.format = d[104];
  h.record_len = LoadLE<uint16_t>(d + 105);
  h.count = LoadLE<uint32_t>(d + 107);
  if (major != 1 || minor > 4) {
    throw Error("read", path,
                "unsupported LAS version " + std::to_string(major) + "." + std::to_string(minor));
  }
  if (h.header_size < 227 || h.header_size > size) {
    throw Error("read", path, "invalid LAS header size " + std::to_string(h.header_size));
  }
  if (minor >= 4 && h.header_size >= 375) {
    uint64_t count64 = LoadLE<uint64_t>(d + 247);
    if (count64 != 0 || h.count == 0) h.count = count64;
  }
  // LASzip marks compressed files with the top bits of the format and a VLR.
  if (h.format & 0xC0) throw Error("read", path, kLazCause);
  return h;
}

// The Extra Bytes description among the VLRs (LASzip's VLR: an error).
std::vector<ExtraField> ReadExtraBytesVlr(const MappedFile& f, const LasHeader& h,
                                          size_t min_bytes) {
  const uint8_t* d = f.data();
  const size_t size = f.size();
  std::vector<ExtraField> extra;
  size_t vlr = h.header_size;
  for (uint32_t i = 0; i < h.num_vlrs && vlr + 54 <= size && vlr + 54 <= h.point_offset; ++i) {
    if (std::memcmp(d + vlr + 2, "laszip encoded", 14) == 0)
      throw Error("read", f.path(), kLazCause);
    const size_t len = LoadLE<uint16_t>(d + vlr + 20);  // record length after the header
    if (std::memcmp(d + vlr + 2, "LASF_Spec\0", 10) == 0 && LoadLE<uint16_t>(d + vlr + 18) == 4 &&
        vlr + 54 + len <= h.point_offset)
      extra = ParseExtraBytes(d + vlr + 54, len, min_bytes);
    vlr += 54 + len;
  }
  return extra;
}

// The point records: long enough for their format, inside the file, all there.
void CheckRecords(const MappedFile& f, const LasHeader& h, const RecordLayout& layout) {
  const std::string& path = f.path();
  if (h.record_len < layout.min_bytes) {
    throw Error("read", path,
                "LAS point record length " + std::to_string(h.record_len) +
                    " is shorter than format " + std::to_string(h.format) + " needs (" +
                    std::to_string(layout.min_bytes) + ")");
  }
  if (h.point_offset < h.header_size || h.point_offset > f.size()) {
    throw Error("read", path, "invalid LAS offset to point data " + std::to_string(h.point_offset));
  }
  const uint64_t fits = (f.size() - h.point_offset) / h.record_len;
  if (h.count > fits) {
    throw Error("read", path,
                "truncated LAS data: header says " + std::to_string(h.count) +
                    " points, the file holds " + std::to_string(fits));
  }
}

// Scale, offset and bounds per axis; scale and offset must be usable.
void ReadScales(const MappedFile& f, LasLayout* l) {
  const uint8_t* d = f.data();
  for (int a = 0; a < 3; ++a) {
    l->scale[a] = LoadLE<double>(d + 131 + 8 * a);
    l->off[a] = LoadLE<double>(d + 155 + 8 * a);
    l->bmax[a] = LoadLE<double>(d + 179 + 16 * a);
    l->bmin[a] = LoadLE<double>(d + 187 + 16 * a);
    if (!std::isfinite(l->scale[a]) || l->scale[a] == 0 || !std::isfinite(l->off[a])) {
      throw Error("read", f.path(), "invalid LAS scale or offset");
    }
  }
}

LasChunks::LasChunks(const MappedFile& f) : f_(f) {
  const LasHeader h = ReadLasHeader(f);
  if (!LayoutOf(h.format, &l_.layout)) {
    throw Error("read", f.path(), "unsupported LAS point data format " + std::to_string(h.format));
  }
  std::vector<ExtraField> extra = ReadExtraBytesVlr(f, h, l_.layout.min_bytes);
  CheckRecords(f, h, l_.layout);
  ReadScales(f, &l_);
  const RecordLayout& layout = l_.layout;
  meta_.format = "las";
  meta_.fields = {"x",          "y",           "z",
                  "intensity",  "return_byte", "classification",
                  "scan_angle", "user_data",   "point_source_id"};
  if (layout.gps >= 0) meta_.fields.push_back("gps_time");
  if (layout.rgb >= 0) meta_.fields.insert(meta_.fields.end(), {"red", "green", "blue"});
  if (layout.nir >= 0) meta_.fields.push_back("nir");
  // Extra Bytes that do not fit in the record are ignored.
  while (!extra.empty() && extra.back().offset + extra.back().bytes > h.record_len)
    extra.pop_back();
  for (const ExtraField& e : extra) meta_.fields.push_back(e.name);
  l_.extra = std::move(extra);
  l_.record_len = h.record_len;
  l_.count = h.count;
  l_.point_offset = h.point_offset;
  declared_ = h.count;
}

// The offset (header bounds if sane, else the data's) and the colour depth.
void LasChunks::FirstChunk(const uint8_t* rec, size_t m) {
  const size_t record_len = l_.record_len;
  // The offset keeps float positions precise; header bounds if sane, else the data's.
  Eigen::Vector3d lo(l_.bmin[0], l_.bmin[1], l_.bmin[2]), hi(l_.bmax[0], l_.bmax[1], l_.bmax[2]);
  if (!lo.allFinite() || !hi.allFinite() || (lo.array() > hi.array()).any() ||
      (lo.isZero() && hi.isZero())) {
    lo.setConstant(INFINITY);
    hi.setConstant(-INFINITY);
    for (uint64_t i = 0; i < m; ++i) {
      for (int a = 0; a < 3; ++a) {
        double v = LoadLE<int32_t>(rec + i * record_len + 4 * a) * l_.scale[a] + l_.off[a];
        lo[a] = std::min(lo[a], v);
        hi[a] = std::max(hi[a], v);
      }
    }
  }
  meta_.offset = ChooseOffset(lo, hi);
  uint16_t max_rgb = 0;
  if (l_.layout.rgb >= 0) {
    for (uint64_t i = 0; i < m; ++i)
      for (int c = 0; c < 3; ++c)
        max_rgb = std::max(max_rgb, LoadLE<uint16_t>(rec + i * record_len + l_.layout.rgb + 2 * c));
  }
  // The spec asks for 16-bit colours, but many writers store 8-bit values.
  shift_bits_ = max_rgb > 255 ? 8 : 0;
}

bool LasChunks::Next(size_t max_records, PointCloud* chunk) {
  ResetChunk(chunk);
  const size_t m = static_cast<size_t>(std::min<uint64_t>(max_records, l_.count - done_));
  if (m == 0 && !first_) return false;
  const size_t record_len = l_.record_len;
  const RecordLayout& layout = l_.layout;
  const uint8_t* rec = f_.data() + l_.point_offset + done_ * record_len;
  if (first_) FirstChunk(rec, m);
  first_ = false;
  chunk->points.resize(m);
  chunk->intensity.resize(m);
  auto& cls = chunk->int_fields["classification"];
  cls.resize(m);
  double shift[3];
  for (int a = 0; a < 3; ++a) shift[a] = l_.off[a] - meta_.offset[a];
  const uint8_t class_mask = layout.class_5bit ? 0x1F : 0xFF;
  for (size_t i = 0; i < m; ++i) {
    const uint8_t* r = rec + i * record_len;
    for (int a = 0; a < 3; ++a) {
      chunk->points[i][a] = ToFloat(LoadLE<int32_t>(r + 4 * a) * l_.scale[a] + shift[a]);
    }
    chunk->intensity[i] = LoadLE<uint16_t>(r + 12);
    cls[i] = r[layout.classification] & class_mask;
  }
  for (const ExtraField& e : l_.extra) {
    std::vector<int32_t>& v = chunk->int_fields[e.name];
    v.resize(m);
    for (size_t i = 0; i < m; ++i) v[i] = LoadExtra(rec + i * record_len + e.offset, e.type);
  }
  if (layout.rgb >= 0) {
    chunk->colors.resize(m);
    for (size_t i = 0; i < m; ++i) {
      const uint8_t* r = rec + i * record_len + layout.rgb;
      for (int c = 0; c < 3; ++c) {
        chunk->colors[i][c] = static_cast<uint8_t>(LoadLE<uint16_t>(r + 2 * c) >> shift_bits_);
      }
    }
  }
  done_ += m;
  f_.Release(static_cast<size_t>(l_.point_offset + done_ * record_len));
  AfterChunk(chunk);
  return m > 0;
}

}  // namespace

PointCloud ReadLas(const MappedFile& f) {
  LasChunks reader(f);
  return ReadWhole(reader, f.path());
}

std::unique_ptr<ChunkReader> OpenLasChunks(const MappedFile& f) {
  return std::make_unique<LasChunks>(f);
}

}  // namespace scan2bim::formats::internal
