// The plain point cloud passed between readers, stages and writers.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace scan2bim {

// Point classes of labels.ply (a stable output contract: never renumber).
enum class PointClass : int32_t {
  kOther = 0,
  kFloor = 1,
  kCeiling = 2,
  kWall = 3,
  kDoor = 4,
  kWindow = 5,
};
constexpr int kNumPointClasses = 6;
const char* PointClassName(PointClass c);  // "other", "floor", ...
// Parses a class name; returns false when unknown.
bool ParsePointClass(const std::string& name, PointClass* out);

// One scan of a multi-scan file (E57 data3D entry, PTX cloud), for `info`.
struct ScanInfo {
  std::string name;
  size_t points = 0;   // points kept (valid, finite)
  size_t records = 0;  // records in the file, kept or not
  // Scan -> file coordinates; its translation is the scanner position.
  Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();
  std::vector<std::string> fields;  // field names as in the file
};

// Finite points only, in file order. Optional attributes are either empty or
// have one entry per point. Positions are float relative to `offset` (as
// CloudCompare's global shift) so that georeferenced LAS keeps its precision.
struct PointCloud {
  std::vector<Eigen::Vector3f> points;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // add to points for file coordinates
  std::vector<Eigen::Vector3f> normals;
  std::vector<std::array<uint8_t, 3>> colors;
  std::vector<float> intensity;
  // Integer scalar fields (e.g. "label", "class", "room"), kept through the pipeline.
  std::map<std::string, std::vector<int32_t>> int_fields;

  // Known sensor positions, in the same coordinates as `points` (without offset).
  std::vector<Eigen::Vector3f> sensor_origins;
  // Per-point index into sensor_origins; empty means "all from sensor_origins[0]" if any.
  std::vector<int32_t> origin_index;

  // Provenance, for `info` and the report.
  std::string source_path;
  std::string format;               // "ply", "pcd", "xyz", "las", ...
  std::vector<std::string> fields;  // field names as in the file
  int organized_width = 0;          // >0 for organized (image-like) clouds
  int organized_height = 0;
  size_t dropped_nonfinite = 0;  // points skipped for NaN/Inf coordinates
  std::vector<std::string> warnings;
  // Scans of a multi-scan file in file order, scan k = sensor_origins[k]; else empty.
  std::vector<ScanInfo> scans;

  size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
  bool has_normals() const { return !normals.empty(); }
  bool has_colors() const { return !colors.empty(); }
  bool organized() const { return organized_width > 0 && organized_height > 1; }
  // Sensor origin of point i, or nullptr when none is known.
  const Eigen::Vector3f* OriginOf(size_t i) const {
    if (sensor_origins.empty()) return nullptr;
    if (origin_index.empty()) return &sensor_origins[0];
    int32_t k = origin_index[i];
    return (k >= 0 && static_cast<size_t>(k) < sensor_origins.size()) ? &sensor_origins[k]
                                                                        : nullptr;
  }
};

}  // namespace scan2bim
