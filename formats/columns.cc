#include "internal/columns.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "scan2bim/core/error.h"

namespace scan2bim::formats::internal {
namespace {

template <class T, bool kSwap, class F>
void LoopTyped(const Column& c, size_t count, const size_t* rows, F& f) {
  const uint8_t* base = c.base;
  const size_t stride = c.stride;
  for (size_t j = 0; j < count; ++j) {
    size_t i = rows ? rows[j] : j;
    T v = LoadNative<T>(base + i * stride);
    if (kSwap) v = ByteSwap(v);
    f(j, v);
  }
}

template <class T, class F>
void Loop(const Column& c, size_t count, const size_t* rows, F& f) {
  if (c.swap) {
    LoopTyped<T, true>(c, count, rows, f);
  } else {
    LoopTyped<T, false>(c, count, rows, f);
  }
}

// Calls f(j, value) for value j of the column (row rows[j], or j without rows),
// with the switch on the type hoisted out of the loop.
template <class F>
void ForEachValue(const Column& c, size_t count, const size_t* rows, F&& f) {
  switch (c.type) {
    case ScalarType::kInt8:
      return Loop<int8_t>(c, count, rows, f);
    case ScalarType::kUInt8:
      return Loop<uint8_t>(c, count, rows, f);
    case ScalarType::kInt16:
      return Loop<int16_t>(c, count, rows, f);
    case ScalarType::kUInt16:
      return Loop<uint16_t>(c, count, rows, f);
    case ScalarType::kInt32:
      return Loop<int32_t>(c, count, rows, f);
    case ScalarType::kUInt32:
      return Loop<uint32_t>(c, count, rows, f);
    case ScalarType::kInt64:
      return Loop<int64_t>(c, count, rows, f);
    case ScalarType::kUInt64:
      return Loop<uint64_t>(c, count, rows, f);
    case ScalarType::kFloat32:
      return Loop<float>(c, count, rows, f);
    case ScalarType::kFloat64:
      return Loop<double>(c, count, rows, f);
  }
}

template <class T>
void StoreClamped(uint8_t* p, double v) {
  T out = 0;
  if (v >= static_cast<double>(std::numeric_limits<T>::max())) {
    out = std::numeric_limits<T>::max();
  } else if (v <= static_cast<double>(std::numeric_limits<T>::lowest())) {
    out = std::numeric_limits<T>::lowest();
  } else if (v == v) {  // NaN stays 0
    out = static_cast<T>(std::llround(v));
  }
  StoreLE(p, out);
}

uint8_t ClampColor(double v) {
  if (!(v > 0)) return 0;
  if (v >= 255) return 255;
  return static_cast<uint8_t>(v + 0.5);
}

// Colour scale: 8-bit integers as is, floats as 0..1, wider integers as
// 8-bit when every value fits, else as 16-bit.
double ColorScale(const ColumnMap& map, size_t count, const size_t* rows) {
  ScalarType t = map.color[0]->type;
  if (t == ScalarType::kUInt8 || t == ScalarType::kInt8) return 1.0;
  if (!IsIntegerType(t)) return 255.0;
  double max = 0;
  for (const auto& c : map.color) {
    ForEachValue(*c, count, rows, [&](size_t, auto v) { max = std::max(max, double(v)); });
  }
  return max <= 255 ? 1.0 : 255.0 / std::max(65535.0, max);
}

}  // namespace

size_t ScalarSize(ScalarType t) {
  switch (t) {
    case ScalarType::kInt8:
    case ScalarType::kUInt8:
      return 1;
    case ScalarType::kInt16:
    case ScalarType::kUInt16:
      return 2;
    case ScalarType::kInt32:
    case ScalarType::kUInt32:
    case ScalarType::kFloat32:
      return 4;
    case ScalarType::kInt64:
    case ScalarType::kUInt64:
    case ScalarType::kFloat64:
      return 8;
  }
  return 0;
}

void StoreScalar(uint8_t* p, ScalarType t, double v) {
  switch (t) {
    case ScalarType::kInt8:
      return StoreClamped<int8_t>(p, v);
    case ScalarType::kUInt8:
      return StoreClamped<uint8_t>(p, v);
    case ScalarType::kInt16:
      return StoreClamped<int16_t>(p, v);
    case ScalarType::kUInt16:
      return StoreClamped<uint16_t>(p, v);
    case ScalarType::kInt32:
      return StoreClamped<int32_t>(p, v);
    case ScalarType::kUInt32:
      return StoreClamped<uint32_t>(p, v);
    case ScalarType::kInt64:
      return StoreClamped<int64_t>(p, v);
    case ScalarType::kUInt64:
      return StoreClamped<uint64_t>(p, v);
    case ScalarType::kFloat32:
      return StoreLE(p, ToFloat(v));
    case ScalarType::kFloat64:
      return StoreLE(p, v);
  }
}

namespace {

// What a ColumnMap fills besides positions.
struct Fields {
  bool normals = false, colors = false, packed = false;
  double color_scale = 1.0;
  std::vector<int32_t*> ints;  // one output array per integer field
};

// The fields to decode, with every output array sized for n points.
Fields PrepareFields(const ColumnMap& map, size_t n, PointCloud* cloud, double* scale_io) {
  Fields f;
  f.normals = map.normal[0] && map.normal[1] && map.normal[2];
  f.colors = map.color[0] && map.color[1] && map.color[2];
  f.packed = !f.colors && map.packed_rgb;
  if (f.colors && scale_io && *scale_io > 0) {
    f.color_scale = *scale_io;
  } else if (f.colors) {
    f.color_scale = ColorScale(map, n, nullptr);
    if (scale_io) *scale_io = f.color_scale;
  }
  cloud->points.resize(n);
  if (f.normals) cloud->normals.resize(n);
  if (f.colors || f.packed) cloud->colors.resize(n);
  if (map.intensity) cloud->intensity.resize(n);
  for (const auto& [name, col] : map.ints) {
    auto& out = cloud->int_fields[name];
    out.resize(n);
    f.ints.push_back(out.data());
  }
  return f;
}

Column At(Column c, size_t record) {
  c.base += record * c.stride;
  return c;
}

// Decodes m records' positions into pts and moves the finite ones to the
// front; returns how many are kept. Once one is dropped, *rows maps kept
// points to their records (empty while none is).
size_t DecodePositions(const ColumnMap& map, size_t b0, size_t m, const Eigen::Vector3d& offset,
                       Eigen::Vector3f* pts, std::vector<size_t>* rows) {
  for (int a = 0; a < 3; ++a) {
    const double off = offset[a];
    ForEachValue(At(map.xyz[a], b0), m, nullptr,
                 [pts, a, off](size_t i, auto v) { pts[i][a] = ToFloat(double(v) - off); });
  }
  rows->clear();
  bool dropped = false;
  size_t kept = 0;
  for (size_t i = 0; i < m; ++i) {
    if (!pts[i].allFinite()) {
      if (!dropped) {
        dropped = true;
        for (size_t j = 0; j < kept; ++j) rows->push_back(j);
      }
      continue;
    }
    if (dropped) {
      rows->push_back(i);
      pts[kept] = pts[i];
    }
    ++kept;
  }
  return kept;
}

// Decodes the other fields of the kept records of a block (rows: their
// records, null when all are kept) to output index k on; returns the
// number of non-finite normals it zeroed.
size_t DecodeFields(const ColumnMap& map, const Fields& f, size_t b0, size_t kept, const size_t* r,
                    size_t k, PointCloud* cloud) {
  size_t bad_normals = 0;
  if (f.normals) {
    Eigen::Vector3f* out = cloud->normals.data() + k;
    for (int a = 0; a < 3; ++a) {
      ForEachValue(At(*map.normal[a], b0), kept, r,
                   [out, a](size_t j, auto v) { out[j][a] = ToFloat(double(v)); });
    }
    for (size_t j = 0; j < kept; ++j) {
      if (!out[j].allFinite()) {
        out[j].setZero();
        ++bad_normals;
      }
    }
  }
  if (f.colors) {
    std::array<uint8_t, 3>* out = cloud->colors.data() + k;
    const double scale = f.color_scale;
    for (int a = 0; a < 3; ++a) {
      ForEachValue(At(*map.color[a], b0), kept, r, [out, a, scale](size_t j, auto v) {
        out[j][a] = ClampColor(double(v) * scale);
      });
    }
  } else if (f.packed) {
    std::array<uint8_t, 3>* out = cloud->colors.data() + k;
    Column c = At(*map.packed_rgb, b0);
    c.type = ScalarType::kUInt32;  // the bits, whatever the declared type
    ForEachValue(c, kept, r, [out](size_t j, auto v) {
      uint32_t u = static_cast<uint32_t>(v);
      out[j] = {static_cast<uint8_t>(u >> 16), static_cast<uint8_t>(u >> 8),
                static_cast<uint8_t>(u)};
    });
  }
  if (map.intensity) {
    float* out = cloud->intensity.data() + k;
    ForEachValue(At(*map.intensity, b0), kept, r,
                 [out](size_t j, auto v) { out[j] = ToFloat(double(v)); });
  }
  for (size_t i = 0; i < f.ints.size(); ++i) {
    int32_t* out = f.ints[i] + k;
    ForEachValue(At(map.ints[i].second, b0), kept, r, [out](size_t j, auto v) {
      out[j] = static_cast<int32_t>(static_cast<int64_t>(v));
    });
  }
  return bad_normals;
}

// Trims every output array to the k points kept.
void ShrinkFields(const ColumnMap& map, const Fields& f, size_t k, PointCloud* cloud) {
  cloud->points.resize(k);
  if (f.normals) cloud->normals.resize(k);
  if (f.colors || f.packed) cloud->colors.resize(k);
  if (map.intensity) cloud->intensity.resize(k);
  for (const auto& [name, col] : map.ints) cloud->int_fields[name].resize(k);
}

}  // namespace

void DecodeColumns(const ColumnMap& map, size_t n, const Eigen::Vector3d& offset, PointCloud* cloud,
                   double* scale_io) {
  const Fields f = PrepareFields(map, n, cloud, scale_io);
  // Blocks of records small enough to stay in cache while every column is
  // gathered from them (the file itself is streamed once).
  constexpr size_t kBlock = 2048;
  std::vector<size_t> rows;
  size_t k = 0;  // points kept so far
  size_t bad_normals = 0;
  for (size_t b0 = 0; b0 < n; b0 += kBlock) {
    const size_t m = std::min(kBlock, n - b0);
    const size_t kept = DecodePositions(map, b0, m, offset, cloud->points.data() + k, &rows);
    const size_t* r = rows.empty() ? nullptr : rows.data();
    bad_normals += DecodeFields(map, f, b0, kept, r, k, cloud);
    k += kept;
  }
  cloud->dropped_nonfinite += n - k;
  ShrinkFields(map, f, k, cloud);
  if (bad_normals > 0) {
    cloud->warnings.push_back(std::to_string(bad_normals) + " non-finite normals set to zero");
  }
}

bool ColumnBounds(const ColumnMap& map, size_t n, Eigen::Vector3d* min, Eigen::Vector3d* max) {
  *min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  *max = -*min;
  for (int a = 0; a < 3; ++a) {
    double lo = (*min)[a], hi = (*max)[a];
    ForEachValue(map.xyz[a], n, nullptr, [&](size_t, auto v) {
      double d = double(v);
      if (std::isfinite(d)) {
        lo = std::min(lo, d);
        hi = std::max(hi, d);
      }
    });
    (*min)[a] = lo;
    (*max)[a] = hi;
  }
  return min->allFinite() && max->allFinite();
}

Eigen::Vector3d ChooseOffset(const Eigen::Vector3d& min, const Eigen::Vector3d& max) {
  if (!min.allFinite() || !max.allFinite()) return Eigen::Vector3d::Zero();
  double m = std::max(min.cwiseAbs().maxCoeff(), max.cwiseAbs().maxCoeff());
  if (m <= 1e4) return Eigen::Vector3d::Zero();
  return Eigen::Vector3d(std::floor(min.x()), std::floor(min.y()), std::floor(min.z()));
}

void FinishCloud(const std::string& path, PointCloud* cloud) {
  cloud->source_path = path;
  if (cloud->dropped_nonfinite > 0) {
    cloud->warnings.push_back("dropped " + std::to_string(cloud->dropped_nonfinite) +
                              " points with NaN/Inf coordinates");
  }
  if (cloud->points.empty()) {
    throw Error("read", path,
                "no finite points (" + std::to_string(cloud->dropped_nonfinite) +
                    " points with NaN/Inf coordinates dropped)");
  }
}

}  // namespace scan2bim::formats::internal
