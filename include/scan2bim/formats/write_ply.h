// Writing point clouds as binary little-endian PLY.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "scan2bim/core/point_cloud.h"
#include "scan2bim/formats/positions.h"

namespace scan2bim {

// Writes all attributes of `cloud` (positions + offset as double when the
// offset is non-zero, else float; normals, colours, intensity, every int
// field). Atomic; throws Error("write", path, ...).
void WritePointCloudPly(const std::string& path, const PointCloud& cloud);

// WritePointCloudPly's file, byte for byte, from chunks of points: the
// records go to `<path>.records.<pid>`, Finish() writes the header with the
// final count and then the records to `path` atomically. The destructor
// removes the records file (an unfinished writer leaves no output).
class PlyChunkWriter {
 public:
  // `layout`: a cloud with the attributes, offset, sensor origins and int
  // fields every appended chunk has (its points are not written).
  PlyChunkWriter(const std::string& path, const PointCloud& layout);
  ~PlyChunkWriter();
  PlyChunkWriter(const PlyChunkWriter&) = delete;
  PlyChunkWriter& operator=(const PlyChunkWriter&) = delete;
  // Appends the points rows[...] of chunk. Throws Error("write", path, ...).
  void Append(const PointCloud& chunk, const std::vector<uint32_t>& rows);
  size_t size() const;  // points appended
  // Writes the file to `path`, or to final_path when given.
  void Finish(const std::string& final_path = "");

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The labels.ply contract: float x, y, z (double when a coordinate exceeds
// 10 km: georeferenced input) then the named int fields as `int scalar_<name>`
// (CloudCompare's scalar-field convention; ReadPly reads them back as <name>),
// in the given order, one vertex per point. Atomic.
void WriteLabelsPly(const std::string& path, const Positions& points,
                    const std::vector<std::pair<std::string, const std::vector<int32_t>*>>& fields);

}  // namespace scan2bim
