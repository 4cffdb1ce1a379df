// LAS 1.4 writer for labels.las (ASPRS LAS R15: header 375 bytes, PDRF 6,
// Extra Bytes VLR). Classification codes, see write_las.h:
//   1 other / clutter (ASPRS unclassified), 64 floor, 65 ceiling, 66 wall,
//   67 door, 68 window (user-definable range 64-255).
#include <cmath>
#include <cstring>
#include <ostream>

#include "internal/bytes.h"
#include "scan2bim/core/atomic_file.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/point_cloud.h"
#include "scan2bim/formats/write_las.h"
#include "scan2bim/version.h"

namespace scan2bim {
namespace {

using formats::internal::StoreLE;

constexpr size_t kHeaderSize = 375;
constexpr size_t kVlrHeaderSize = 54;
constexpr size_t kExtraBytesDescriptor = 192;
constexpr size_t kPdrf6Size = 30;
constexpr uint8_t kExtraTypeInt32 = 6;   // "long" in the Extra Bytes data types
constexpr uint8_t kExtraNoDataBit = 1;   // options bit 0: no_data is valid
constexpr uint16_t kWktBit = 1 << 4;     // global encoding: required for PDRF 6-10
constexpr double kMaxRecordInt = 2.0e9;  // int32 coordinates stay below this
constexpr uint8_t kUserClassBase = 64;   // first user-definable class code

// A little-endian byte builder for the header and VLR.
struct Buf {
  std::string s;
  template <class T>
  Buf& le(T v) {
    uint8_t b[sizeof(T)];
    StoreLE(b, v);
    s.append(reinterpret_cast<const char*>(b), sizeof(T));
    return *this;
  }
  Buf& text(const std::string& t, size_t width) {
    std::string f = t.substr(0, width);
    f.resize(width, '\0');
    s += f;
    return *this;
  }
  Buf& zeros(size_t n) {
    s.append(n, '\0');
    return *this;
  }
};

struct Quantizer {
  Eigen::Vector3d lo, hi, offset, scale;
};

Quantizer ChooseQuantizer(const Positions& points) {
  Quantizer q;
  q.lo.setConstant(points.size() == 0 ? 0.0 : INFINITY);
  q.hi.setConstant(points.size() == 0 ? 0.0 : -INFINITY);
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d p = points[i];
    q.lo = q.lo.cwiseMin(p);
    q.hi = q.hi.cwiseMax(p);
  }
  for (int a = 0; a < 3; ++a) {
    q.offset[a] = std::floor(q.lo[a]);
    double s = 1e-4;
    while ((q.hi[a] - q.offset[a]) / s > kMaxRecordInt) s *= 10;
    q.scale[a] = s;
  }
  return q;
}

std::string Header(const Quantizer& q, size_t n, size_t record_len, size_t vlr_bytes) {
  Buf b;
  b.text("LASF", 4).le(uint16_t{0}).le(kWktBit).zeros(16).le(uint8_t{1}).le(uint8_t{4});
  b.text("scan2bim", 32).text(std::string("scan2bim ") + SCAN2BIM_VERSION, 32);
  b.le(uint16_t{1}).le(uint16_t{2025});  // fixed date: the same input gives the same bytes
  b.le(uint16_t{kHeaderSize}).le(static_cast<uint32_t>(kHeaderSize + vlr_bytes));
  b.le(uint32_t{1}).le(uint8_t{6}).le(static_cast<uint16_t>(record_len));
  b.le(uint32_t{0}).zeros(20);  // legacy counts are 0 for PDRF 6
  for (int a = 0; a < 3; ++a) b.le(q.scale[a]);
  for (int a = 0; a < 3; ++a) b.le(q.offset[a]);
  for (int a = 0; a < 3; ++a) b.le(q.hi[a]).le(q.lo[a]);
  b.le(uint64_t{0}).le(uint64_t{0}).le(uint32_t{0});  // waveform, EVLR start, EVLR count
  b.le(static_cast<uint64_t>(n)).le(static_cast<uint64_t>(n)).zeros(14 * 8);  // all 1st returns
  return b.s;
}

std::string ExtraBytesVlr(
    const std::vector<std::pair<std::string, const std::vector<int32_t>*>>& extra) {
  Buf b;
  b.le(uint16_t{0}).text("LASF_Spec", 16).le(uint16_t{4});
  b.le(static_cast<uint16_t>(extra.size() * kExtraBytesDescriptor)).text("labels", 32);
  for (const auto& f : extra) {
    b.zeros(2).le(kExtraTypeInt32).le(kExtraNoDataBit).text(f.first, 32).zeros(4);
    b.le(int64_t{-1}).zeros(16 * 5 + 8 * 4);  // no_data; min, max, scale, offset unused
    b.text(f.first + " label (-1 none)", 32);
  }
  return b.s;
}

}  // namespace

uint8_t LasClassCode(int32_t point_class) {
  if (point_class <= 0 || point_class >= kNumPointClasses) return 1;
  return static_cast<uint8_t>(kUserClassBase + point_class - 1);
}

void WriteLabelsLas(const std::string& path, const Positions& points,
                    const std::vector<int32_t>& point_class,
                    const std::vector<std::pair<std::string, const std::vector<int32_t>*>>& extra) {
  const size_t n = points.size();
  if (point_class.size() != n)
    throw Error("write", path,
                "class has " + std::to_string(point_class.size()) + " values for " +
                    std::to_string(n) + " points");
  for (const auto& f : extra)
    if (!f.second || f.second->size() != n)
      throw Error("write", path, "label field '" + f.first + "' does not match the points");
  const Quantizer q = ChooseQuantizer(points);
  const std::string vlr = ExtraBytesVlr(extra);
  const size_t stride = kPdrf6Size + 4 * extra.size();
  const std::string header = Header(q, n, stride, vlr.size());
  WriteFileAtomically(path, "write", [&](std::ostream& out) {
    out << header << vlr;
    std::vector<uint8_t> rec(stride * 4096);
    for (size_t start = 0; start < n; start += 4096) {
      const size_t m = std::min<size_t>(4096, n - start);
      std::memset(rec.data(), 0, m * stride);
      for (size_t j = 0; j < m; ++j) {
        uint8_t* r = rec.data() + j * stride;
        const size_t i = start + j;
        const Eigen::Vector3d p = points[i];
        for (int a = 0; a < 3; ++a)
          StoreLE(r + 4 * a, static_cast<int32_t>(std::llround((p[a] - q.offset[a]) / q.scale[a])));
        r[14] = 0x11;  // return 1 of 1
        r[16] = LasClassCode(point_class[i]);
        for (size_t f = 0; f < extra.size(); ++f)
          StoreLE(r + kPdrf6Size + 4 * f, (*extra[f].second)[i]);
      }
      out.write(reinterpret_cast<const char*>(rec.data()),
                static_cast<std::streamsize>(m * stride));
    }
  });
}

}  // namespace scan2bim
