// Typed columns over raw record bytes, shared by the PLY and PCD readers.
// A column is (base, stride, type, byte order), so one decoder serves
// interleaved records (PLY, PCD binary) and field-major blocks (PCD
// binary_compressed).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bytes.h"
#include "scan2bim/core/point_cloud.h"

namespace scan2bim::formats::internal {

enum class ScalarType : uint8_t {
  kInt8,
  kUInt8,
  kInt16,
  kUInt16,
  kInt32,
  kUInt32,
  kInt64,
  kUInt64,
  kFloat32,
  kFloat64
};
size_t ScalarSize(ScalarType t);
inline bool IsIntegerType(ScalarType t) {
  return t != ScalarType::kFloat32 && t != ScalarType::kFloat64;
}

// double to float without undefined behaviour: out-of-range values become +-inf.
inline float ToFloat(double v) {
  constexpr double kMax = 3.4028234663852886e38;
  if (v > kMax) return std::numeric_limits<float>::infinity();
  if (v < -kMax) return -std::numeric_limits<float>::infinity();
  return static_cast<float>(v);  // NaN stays NaN
}

// Writes v into p as type t (native byte order), clamping integers to range.
// Used by the ASCII parsers to build records the binary decoder then reads.
void StoreScalar(uint8_t* p, ScalarType t, double v);

struct Column {
  const uint8_t* base = nullptr;
  size_t stride = 0;
  ScalarType type = ScalarType::kFloat32;
  bool swap = false;  // stored in the other byte order
};

// Where each attribute comes from. Normals and colours need all three channels.
struct ColumnMap {
  Column xyz[3];
  std::optional<Column> normal[3];
  std::optional<Column> color[3];
  std::optional<Column> packed_rgb;  // PCD rgb/rgba: 0x??RRGGBB in 4 bytes
  std::optional<Column> intensity;
  std::vector<std::pair<std::string, Column>> ints;
};

// Decodes n records into cloud's attribute vectors (replacing them), subtracting
// `offset` from positions. Records with non-finite positions are dropped and
// counted in cloud->dropped_nonfinite. With `color_scale`, a scale > 0 is
// used as given and one <= 0 is replaced by the scale these records imply
// (so that the first chunk of a chunked read fixes it for the rest).
void DecodeColumns(const ColumnMap& map, size_t n, const Eigen::Vector3d& offset, PointCloud* cloud,
                   double* color_scale = nullptr);

// Adds the warnings every reader reports and throws when no point survived.
void FinishCloud(const std::string& path, PointCloud* cloud);

// Per-axis minimum and maximum of the finite positions of n records.
bool ColumnBounds(const ColumnMap& map, size_t n, Eigen::Vector3d* min, Eigen::Vector3d* max);

// The offset convention for georeferenced data: the minimum rounded down to
// whole metres when any coordinate exceeds 1e4 in magnitude, else zero.
Eigen::Vector3d ChooseOffset(const Eigen::Vector3d& min, const Eigen::Vector3d& max);

}  // namespace scan2bim::formats::internal
