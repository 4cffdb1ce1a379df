// Internal: space a scanner saw through, as voxels. A source point inside the
// target's free space, far from any target surface, contradicts the pose:
// this separates a wrong match of similar walls from true overlap.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <unordered_set>
#include <vector>

namespace scan2bim::registration::internal {

class FreeSpace {
 public:
  explicit FreeSpace(double voxel_m) : voxel_(voxel_m) {}
  // Marks the voxels along origin -> hit, stopping stop_m before each hit.
  void AddRays(const Eigen::Vector3f& origin, const std::vector<Eigen::Vector3f>& hits,
               double stop_m);
  bool Free(const Eigen::Vector3f& p) const { return free_.count(Key(p)) > 0; }
  bool empty() const { return free_.empty(); }

 private:
  uint64_t Key(const Eigen::Vector3f& p) const;
  double voxel_;
  std::unordered_set<uint64_t> free_;
};

}  // namespace scan2bim::registration::internal
