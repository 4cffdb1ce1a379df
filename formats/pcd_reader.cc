// PCD reader (v0.5-0.7): DATA ascii, binary and binary_compressed (LZF,
// field-major), organized clouds, VIEWPOINT as the sensor origin.
#include <lzf.h>

#include <charconv>
#include <cmath>
#include <string_view>

#include "internal/columns.h"
#include "internal/readers.h"
#include "internal/text_scan.h"
#include "scan2bim/core/error.h"

namespace scan2bim::formats::internal {
namespace {

struct PcdField {
  std::string name;
  size_t size = 4;
  char type = 'F';
  size_t count = 1;
  size_t offset = 0;  // within a record
  ScalarType scalar = ScalarType::kFloat32;
};

struct PcdHeader {
  std::vector<PcdField> fields;
  uint64_t width = 0, height = 1, points = 0;
  bool have_points = false;
  double viewpoint[7] = {0, 0, 0, 1, 0, 0, 0};
  std::string data;         // ascii, binary, binary_compressed
  size_t record_bytes = 0;  // sum of size * count
  size_t data_offset = 0;
};

std::vector<std::string_view> Words(std::string_view line) {
  std::vector<std::string_view> w;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && IsSeparator(line[i])) ++i;
    size_t j = i;
    while (j < line.size() && !IsSeparator(line[j])) ++j;
    if (j > i) w.push_back(line.substr(i, j - i));
    i = j;
  }
  return w;
}

bool ParseU64(std::string_view s, uint64_t* out) {
  auto r = std::from_chars(s.data(), s.data() + s.size(), *out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool ScalarOf(char type, size_t size, ScalarType* out) {
  switch (type) {
    case 'I':
      if (size == 1) *out = ScalarType::kInt8;
      if (size == 2) *out = ScalarType::kInt16;
      if (size == 4) *out = ScalarType::kInt32;
      if (size == 8) *out = ScalarType::kInt64;
      return size == 1 || size == 2 || size == 4 || size == 8;
    case 'U':
      if (size == 1) *out = ScalarType::kUInt8;
      if (size == 2) *out = ScalarType::kUInt16;
      if (size == 4) *out = ScalarType::kUInt32;
      if (size == 8) *out = ScalarType::kUInt64;
      return size == 1 || size == 2 || size == 4 || size == 8;
    case 'F':
      if (size == 4) *out = ScalarType::kFloat32;
      if (size == 8) *out = ScalarType::kFloat64;
      return size == 4 || size == 8;
  }
  return false;
}

// The header's SIZE, TYPE and COUNT lines, held until FIELDS is known.
struct FieldLines {
  std::vector<std::string_view> sizes, types, counts;
};

// One header line's keyword and arguments into *h; `bad` makes the error
// naming the line.
template <class Bad>
void HeaderLine(std::string_view key, const std::vector<std::string_view>& args, Bad bad,
                PcdHeader* h, FieldLines* fl) {
  if (key == "VERSION") {
  } else if (key == "FIELDS" || key == "COLUMNS") {
    for (auto a : args) h->fields.push_back({std::string(a)});
  } else if (key == "SIZE") {
    fl->sizes = args;
  } else if (key == "TYPE") {
    fl->types = args;
  } else if (key == "COUNT") {
    fl->counts = args;
  } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
    uint64_t v;
    if (args.size() != 1 || !ParseU64(args[0], &v)) throw bad("invalid " + std::string(key));
    (key == "WIDTH" ? h->width : key == "HEIGHT" ? h->height : h->points) = v;
    if (key == "POINTS") h->have_points = true;
  } else if (key == "VIEWPOINT") {
    if (args.size() != 7) throw bad("VIEWPOINT needs 7 numbers");
    for (int i = 0; i < 7; ++i) {
      const char* e = args[i].data() + args[i].size();
      if (ParseNumber(args[i].data(), e, &h->viewpoint[i]) != e) throw bad("invalid VIEWPOINT");
    }
  } else if (key == "DATA") {
    if (args.size() != 1) throw bad("DATA needs one encoding");
    h->data = std::string(args[0]);
    if (h->data != "ascii" && h->data != "binary" && h->data != "binary_compressed") {
      throw bad("unknown DATA encoding '" + h->data + "'");
    }
  } else {
    throw bad("unknown keyword '" + std::string(key) + "' (not a PCD file?)");
  }
}

// Each field's scalar type, size, count and offset in the record.
void LayOutFields(const std::string& path, const FieldLines& fl, PcdHeader* h) {
  if (h->fields.empty()) throw Error("read", path, "PCD header has no FIELDS");
  const size_t nf = h->fields.size();
  if (fl.sizes.size() != nf || fl.types.size() != nf ||
      (!fl.counts.empty() && fl.counts.size() != nf)) {
    throw Error("read", path, "PCD header: FIELDS, SIZE, TYPE and COUNT lengths differ");
  }
  for (size_t i = 0; i < nf; ++i) {
    PcdField& fd = h->fields[i];
    uint64_t size = 0, count = 1;
    if (!ParseU64(fl.sizes[i], &size) || (!fl.counts.empty() && !ParseU64(fl.counts[i], &count)) ||
        count == 0 || count > (1u << 20) || fl.types[i].size() != 1 ||
        !ScalarOf(fl.types[i][0], size, &fd.scalar)) {
      throw Error("read", path,
                  "PCD field '" + fd.name + "' has an unsupported SIZE/TYPE/COUNT (" +
                      std::string(fl.sizes[i]) + " " + std::string(fl.types[i]) + ")");
    }
    fd.size = size;
    fd.type = fl.types[i][0];
    fd.count = count;
    fd.offset = h->record_bytes;
    h->record_bytes += size * count;
  }
}

// POINTS from WIDTH x HEIGHT when absent, and the three consistent.
void CheckDimensions(const std::string& path, PcdHeader* h) {
  if (!h->have_points && h->width > 0 && h->height <= UINT64_MAX / h->width) {
    h->points = h->width * h->height;
  }
  const bool empty = h->points == 0 && (h->width == 0 || h->height == 0);
  if (!empty && (h->width == 0 || h->points % h->width != 0 || h->points / h->width != h->height)) {
    throw Error("read", path,
                "PCD header: WIDTH " + std::to_string(h->width) + " x HEIGHT " +
                    std::to_string(h->height) + " does not match POINTS " +
                    std::to_string(h->points));
  }
}

PcdHeader ParseHeader(const MappedFile& f) {
  const std::string& path = f.path();
  std::string_view text = f.view();
  PcdHeader h;
  FieldLines fl;
  size_t pos = 0, line_no = 0;
  while (h.data.empty()) {
    if (pos >= text.size()) throw Error("read", path, "PCD header has no DATA line");
    size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    std::string_view line = text.substr(pos, nl - pos);
    pos = std::min(nl + 1, text.size());
    ++line_no;
    auto w = Words(line);
    if (w.empty() || w[0][0] == '#') continue;
    auto bad = [&](const std::string& why) {
      return Error("read", path, "PCD header line " + std::to_string(line_no) + ": " + why);
    };
    HeaderLine(w[0], std::vector<std::string_view>(w.begin() + 1, w.end()), bad, &h, &fl);
  }
  h.data_offset = pos;
  LayOutFields(path, fl, &h);
  CheckDimensions(path, &h);
  return h;
}

std::string TruncatedCause(uint64_t expected, uint64_t found) {
  return "truncated PCD data: header says " + std::to_string(expected) +
         " points, the file holds " + std::to_string(found);
}

// Parses the ASCII body into native records of the binary layout.
std::vector<uint8_t> AsciiRecords(const MappedFile& f, const PcdHeader& h) {
  const char* begin = f.chars();
  const char* end = begin + f.size();
  const char* p = begin + h.data_offset;
  size_t values = 0;
  for (const auto& fd : h.fields) values += fd.count;
  const size_t avail = static_cast<size_t>(end - p) + 1;
  if (h.points > avail / (2 * values)) {
    throw Error("read", f.path(),
                "PCD header says " + std::to_string(h.points) +
                    " points but the file can hold at most " +
                    std::to_string(avail / (2 * values)));
  }
  std::vector<uint8_t> out(h.points * h.record_bytes);
  uint8_t* dst = out.data();
  for (uint64_t i = 0; i < h.points; ++i) {
    for (const auto& fd : h.fields) {
      const bool packed = fd.name == "rgb" || fd.name == "rgba";
      for (size_t c = 0; c < fd.count; ++c, dst += fd.size) {
        p = SkipSpace(p, end);
        if (p >= end) throw Error("read", f.path(), TruncatedCause(h.points, i));
        const char* e = TokenEnd(p, end);
        double v;
        if (packed && fd.size == 4 && IsUnsignedInteger(p, e)) {
          // PCL writes packed colours as the integer of their bits.
          uint64_t bits = 0;
          std::from_chars(p, e, bits);
          StoreLE(dst, static_cast<uint32_t>(bits));
          p = e;
          continue;
        }
        const char* q = ParseNumber(p, end, &v);
        if (!q) {
          throw Error("read", f.path(),
                      "line " + std::to_string(LineNumberAt(begin, p)) + ": non-numeric value " +
                          QuoteToken(p, end) + " for field '" + fd.name + "'");
        }
        StoreScalar(dst, fd.scalar, v);
        p = q;
      }
    }
  }
  return out;
}

// The records in memory: the file's own bytes (binary), parsed ascii, or the
// decompressed block of binary_compressed (field-major: each field's column
// contiguous).
struct PcdRecords {
  PcdRecords() = default;
  PcdRecords(PcdRecords&&) = default;  // moves keep `storage`'s buffer, copies would not
  PcdRecords(const PcdRecords&) = delete;
  std::vector<uint8_t> storage;
  const uint8_t* base = nullptr;
  bool field_major = false;
};

// binary_compressed: one LZF block, its sizes checked against the header
// before anything is allocated.
void DecompressRecords(const MappedFile& f, const PcdHeader& h, PcdRecords* r) {
  const uint8_t* data = f.data() + h.data_offset;
  const size_t avail = f.size() - h.data_offset;
  if (avail < 8) throw Error("read", f.path(), "truncated PCD data: no compressed block header");
  uint32_t packed = LoadLE<uint32_t>(data), unpacked = LoadLE<uint32_t>(data + 4);
  if (packed > avail - 8) {
    throw Error("read", f.path(),
                "truncated PCD data: compressed block of " + std::to_string(packed) +
                    " bytes, the file holds " + std::to_string(avail - 8));
  }
  if (h.points > unpacked / h.record_bytes || unpacked != h.points * h.record_bytes) {
    throw Error("read", f.path(),
                "PCD compressed block holds " + std::to_string(unpacked) + " bytes but " +
                    std::to_string(h.points) + " points need " +
                    std::to_string(h.points * h.record_bytes));
  }
  // LZF expands at most ~90x, so a bigger claim is a lie: refuse before allocating.
  if (unpacked / 100 > packed + 64) {
    throw Error("read", f.path(), "corrupt PCD compressed block (implausible size)");
  }
  r->storage.resize(unpacked);
  if (unpacked > 0 && lzf_decompress(data + 8, packed, r->storage.data(), unpacked) != unpacked) {
    throw Error("read", f.path(), "corrupt PCD compressed block (LZF decompression failed)");
  }
  r->base = r->storage.data();
  r->field_major = true;
}

PcdRecords LoadRecords(const MappedFile& f, const PcdHeader& h) {
  PcdRecords r;
  r.base = f.data() + h.data_offset;
  if (h.data == "ascii") {
    r.storage = AsciiRecords(f, h);
    r.base = r.storage.data();
  } else if (h.data == "binary") {
    const size_t avail = f.size() - h.data_offset;
    if (h.points > avail / h.record_bytes) {
      throw Error("read", f.path(), TruncatedCause(h.points, avail / h.record_bytes));
    }
  } else {
    DecompressRecords(f, h, &r);
  }
  return r;
}

// The columns of the fields scan2bim reads; *double_xyz when a coordinate is
// stored as double (then the cloud gets an offset).
ColumnMap MapFields(const MappedFile& f, const PcdHeader& h, const PcdRecords& r,
                    bool* double_xyz) {
  ColumnMap map;
  bool has[3] = {false, false, false};
  *double_xyz = false;
  for (const auto& fd : h.fields) {
    // No points: no data either (a null base must not be offset).
    const uint8_t* start = !r.base         ? nullptr
                           : r.field_major ? r.base + h.points * fd.offset
                                           : r.base + fd.offset;
    Column c = r.field_major ? Column{start, fd.size * fd.count, fd.scalar, false}
                             : Column{start, h.record_bytes, fd.scalar, false};
    const std::string& n = fd.name;
    if (fd.count != 1 || n == "_") continue;  // padding and arrays (e.g. FPFH histograms)
    int axis = n == "x" ? 0 : n == "y" ? 1 : n == "z" ? 2 : -1;
    if (axis >= 0) {
      map.xyz[axis] = c;
      has[axis] = true;
      *double_xyz |= fd.scalar == ScalarType::kFloat64;
    } else if (n == "normal_x") {
      map.normal[0] = c;
    } else if (n == "normal_y") {
      map.normal[1] = c;
    } else if (n == "normal_z") {
      map.normal[2] = c;
    } else if ((n == "rgb" || n == "rgba") && fd.size == 4) {
      map.packed_rgb = c;
    } else if (n == "intensity") {
      map.intensity = c;
    } else if (IsIntegerType(fd.scalar)) {
      map.ints.emplace_back(n, c);
    }
  }
  if (!has[0] || !has[1] || !has[2]) {
    throw Error("read", f.path(), "PCD file lacks an x, y or z field (of COUNT 1)");
  }
  return map;
}

}  // namespace

PointCloud ReadPcd(const MappedFile& f) {
  PcdHeader h = ParseHeader(f);
  PointCloud cloud;
  cloud.format = "pcd";
  for (const auto& fd : h.fields) cloud.fields.push_back(fd.name);
  if (h.height > 1) {
    cloud.organized_width = static_cast<int>(h.width);
    cloud.organized_height = static_cast<int>(h.height);
  }
  const PcdRecords records = LoadRecords(f, h);
  bool double_xyz = false;
  const ColumnMap map = MapFields(f, h, records, &double_xyz);
  if (double_xyz) {
    Eigen::Vector3d lo, hi;
    if (ColumnBounds(map, h.points, &lo, &hi)) cloud.offset = ChooseOffset(lo, hi);
  }
  DecodeColumns(map, h.points, cloud.offset, &cloud);
  // PCL convention: the VIEWPOINT is the acquisition pose, identity by default.
  Eigen::Vector3d t(h.viewpoint[0], h.viewpoint[1], h.viewpoint[2]);
  cloud.sensor_origins.push_back((t - cloud.offset).cast<float>());
  FinishCloud(f.path(), &cloud);
  return cloud;
}

}  // namespace scan2bim::formats::internal
