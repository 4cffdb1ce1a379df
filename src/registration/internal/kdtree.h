// A small static 3D kd-tree (plain Eigen, no CGAL) for ICP correspondences and
// normal estimation. Keeps a pointer to the points: they must outlive it.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace scan2bim::registration::internal {

class KdTree {
 public:
  explicit KdTree(const std::vector<Eigen::Vector3f>& points);

  // Index of the nearest point within max_dist (squared distance in *dist2),
  // or -1 when there is none.
  int Nearest(const Eigen::Vector3f& q, float max_dist, float* dist2) const;
  // Up to k nearest points, nearest first.
  void KNearest(const Eigen::Vector3f& q, int k, std::vector<int>* out) const;

 private:
  struct Node {
    int begin, end;  // range in index_ (leaves)
    int left = -1, right = -1;
    int axis = -1;  // -1 for a leaf
    float split = 0;
  };
  int Build(int begin, int end, int depth);

  const std::vector<Eigen::Vector3f>& pts_;
  std::vector<int> index_;
  std::vector<Node> nodes_;
};

// Centroid of the points in each occupied voxel, in order of first appearance
// (deterministic). voxel_m <= 0 returns a copy.
std::vector<Eigen::Vector3f> VoxelDownsample(const std::vector<Eigen::Vector3f>& points,
                                             double voxel_m);

// Unit PCA normals from k neighbours (orientation arbitrary).
std::vector<Eigen::Vector3f> EstimateNormals(const std::vector<Eigen::Vector3f>& points,
                                             const KdTree& tree, int k);

}  // namespace scan2bim::registration::internal
