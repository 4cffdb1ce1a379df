// Reading point clouds from files: PLY, PCD, XYZ/PTS/TXT, LAS, E57, PTX.
#pragma once

#include <string>
#include <vector>

#include "scan2bim/core/point_cloud.h"

namespace scan2bim {

struct ReadOptions {
  std::string format = "auto";
  template <class V>
  void Visit(V& v) {
    v("input_format", format,
      "input format: auto, ply, pcd, xyz, pts, txt, las, e57, ptx (auto: by extension, then "
      "content)");
  }
  void Check() const;
};

// Reads every finite point in file order. Throws Error("read", path, cause)
// on unreadable, truncated or inconsistent files; NaN/Inf points are dropped
// and counted in PointCloud::dropped_nonfinite.
PointCloud ReadPointCloud(const std::string& path, const ReadOptions& options = {});

// Extensions ReadPointCloud understands (without dot, lower case).
std::vector<std::string> SupportedInputExtensions();

}  // namespace scan2bim
