// The XML section of an E57 file, reduced to what the point reader needs:
// one E57Scan per data3D child with its pose, limits and the record
// prototype of its compressed vector.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace scan2bim::formats::internal {

// One terminal field of a prototype, i.e. one bytestream of the binary section.
struct E57Field {
  enum class Kind { kInteger, kScaledInteger, kFloat };
  std::string name;  // element name, with its namespace prefix if any
  Kind kind = Kind::kFloat;
  int bits = 0;                         // bits per value in the bytestream (0: constant)
  int64_t minimum = 0, maximum = 0;     // Integer / ScaledInteger raw range
  double scale = 1, offset = 0;         // ScaledInteger: value = raw * scale + offset
  double float_min = 0, float_max = 0;  // Float bounds, when given
  bool has_limits = false;              // minimum/maximum attributes present
};

struct E57Scan {
  std::string name, guid;
  bool has_pose = false;
  Eigen::Vector4d rotation{1, 0, 0, 0};  // unit quaternion w x y z, scan -> file
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  uint64_t file_offset = 0;  // physical offset of the compressed-vector section
  uint64_t record_count = 0;
  std::vector<E57Field> fields;  // bytestream order
  // intensityLimits / colorLimits (colour per channel: min, max), when given.
  bool has_intensity_limits = false;
  double intensity_min = 0, intensity_max = 0;
  bool has_color_limits = false;
  double color_min[3] = {0, 0, 0}, color_max[3] = {0, 0, 0};
};

// Parses the XML text with expat; throws Error("read", path, ...) on malformed
// XML, a missing e57Root, unknown prototype types or unsupported codecs.
std::vector<E57Scan> ParseE57Xml(const std::string& path, const std::string& xml);

}  // namespace scan2bim::formats::internal
