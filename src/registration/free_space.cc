#include "internal/free_space.h"

#include <cmath>

namespace scan2bim::registration::internal {

uint64_t FreeSpace::Key(const Eigen::Vector3f& p) const {
  const uint64_t ix = static_cast<uint64_t>(std::floor(p.x() / voxel_) + (1 << 20));
  const uint64_t iy = static_cast<uint64_t>(std::floor(p.y() / voxel_) + (1 << 20));
  const uint64_t iz = static_cast<uint64_t>(std::floor(p.z() / voxel_) + (1 << 20));
  return (ix << 42) | (iy << 21) | iz;
}

void FreeSpace::AddRays(const Eigen::Vector3f& origin, const std::vector<Eigen::Vector3f>& hits,
                        double stop_m) {
  const float step = static_cast<float>(voxel_ / 2);
  for (const auto& h : hits) {
    const Eigen::Vector3f d = h - origin;
    const float len = d.norm() - static_cast<float>(stop_m);
    if (len <= 0) continue;
    const Eigen::Vector3f u = d.normalized();
    for (float s = 0; s < len; s += step) free_.insert(Key(origin + s * u));
  }
}

}  // namespace scan2bim::registration::internal
