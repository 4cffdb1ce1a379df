// The per-format readers behind ReadPointCloud. Each throws
// Error("read", path, cause) and returns a cloud finished by FinishCloud.
#pragma once

#include "mapped_file.h"
#include "scan2bim/core/point_cloud.h"

namespace scan2bim::formats_internal {

PointCloud ReadPly(const MappedFile& file);
PointCloud ReadPcd(const MappedFile& file);
// Text: XYZ, PTS, TXT, CSV, ASC. `format` is recorded in PointCloud::format.
PointCloud ReadText(const MappedFile& file, const std::string& format);
PointCloud ReadLas(const MappedFile& file);
// The streaming readers open the file themselves (no whole-file mapping).
// E57: every data3D scan posed into the file frame, one sensor origin per scan.
PointCloud ReadE57(const std::string& path);
// PTX: every scan transformed by its 4x4, one sensor origin per scan.
PointCloud ReadPtx(const std::string& path);

}  // namespace scan2bim::formats_internal
