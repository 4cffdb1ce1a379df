// CGAL region growing of planes on a plain point array.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace scan2bim::stages::internal {

struct RegionGrowingParams {
  double max_distance = 0.03;
  double max_angle_deg = 15.0;
  int min_points = 60;
};

// Regions (point indices) found by growing over the given neighbourhood graph
// (CSR, as WorkingCloud) from the flattest points first (lowest `curvature`).
// `tolerance` (optional, per point) overrides params.max_distance when larger.
std::vector<std::vector<int32_t>> GrowPlaneRegions(const std::vector<Eigen::Vector3f>& points,
                                                   const std::vector<Eigen::Vector3f>& normals,
                                                   const std::vector<float>& curvature,
                                                   const std::vector<uint32_t>& offsets,
                                                   const std::vector<int32_t>& neighbors,
                                                   const std::vector<float>& tolerance,
                                                   const RegionGrowingParams& params);

}  // namespace scan2bim::stages::internal
