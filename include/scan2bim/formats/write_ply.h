// Writing point clouds as binary little-endian PLY.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "scan2bim/core/point_cloud.h"

namespace scan2bim {

// Writes all attributes of `cloud` (positions + offset as double when the
// offset is non-zero, else float; normals, colours, intensity, every int
// field). Atomic; throws Error("write", path, ...).
void WritePointCloudPly(const std::string& path, const PointCloud& cloud);

// The labels.ply contract: float x, y, z (double when a coordinate exceeds
// 10 km: georeferenced input) then the named int fields as `int scalar_<name>`
// (CloudCompare's scalar-field convention; ReadPly reads them back as <name>),
// in the given order, one vertex per point. Atomic.
void WriteLabelsPly(const std::string& path, const std::vector<Eigen::Vector3d>& points,
                    const std::vector<std::pair<std::string, const std::vector<int32_t>*>>& fields);

}  // namespace scan2bim
