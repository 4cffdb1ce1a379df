// Internal: a dense occupancy grid of a point cloud with line-of-sight
// queries (virtual viewpoints). Plain arrays, no CGAL.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace scan2bim::stages::internal {

class VoxelOccupancy {
 public:
  // Cells of `voxel` metres (coarsened when the grid would exceed kMaxCells)
  // over the points' robust extent: stray far points (seen through windows)
  // lie outside it and neither block nor widen the grid.
  // With `normals` (one per point) the line of sight also respects surfaces
  // thinner than a cell (see LineOfSight).
  VoxelOccupancy(const std::vector<Eigen::Vector3f>& points, double voxel,
                 const std::vector<Eigen::Vector3f>* normals = nullptr);

  double voxel = 0;
  std::array<int, 3> n{0, 0, 0};
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();  // corner of cell (0, 0, 0)

  size_t Index(int i, int j, int k) const { return (size_t(k) * n[1] + j) * n[0] + i; }
  bool Occupied(int i, int j, int k) const { return occ_[Index(i, j, k)] != 0; }
  Eigen::Vector3f Center(const std::array<int, 3>& c) const {
    return origin + float(voxel) * Eigen::Vector3f(c[0] + 0.5f, c[1] + 0.5f, c[2] + 0.5f);
  }
  // Cell index of p, clamped to the grid (points outside share border cells).
  size_t CellOf(const Eigen::Vector3f& p) const;
  // 1 where an occupied cell lies within r cells per axis (a cube dilation).
  std::vector<uint8_t> Dilated(int r) const;
  // True when no occupied cell lies on the segment a -> b. Within the last
  // `end_skip` metres a cell blocks only when its points' mean lies off the
  // target's tangent plane (normal `n`): a grazing ray runs through the
  // target's own surface there, but not through a wall face behind it.
  // With `thin_layers` (and normals given), those lenient cells (and the target's own) also block
  // when the ray crosses a layer of points parallel to the target and in front of it, each point a
  // small disc on its tangent plane: the near face of a partition thinner than a cell, or a door
  // leaf. Parts outside the grid never block.
  bool LineOfSight(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float end_skip,
                   const Eigen::Vector3f& n = Eigen::Vector3f::Zero(),
                   bool thin_layers = false) const;

 private:
  static constexpr size_t kMaxCells = size_t(64) << 20;  // 64 MB of cells
  std::vector<uint8_t> occ_;
  std::vector<std::pair<size_t, Eigen::Vector3f>>
      mean_;  // occupied cells, sorted, their points' mean
  // With normals: the points and normals of cell mean_[e] are
  // [first_[e], first_[e + 1]) of pts_ and nrm_.
  std::vector<uint32_t> first_;
  std::vector<Eigen::Vector3f> pts_, nrm_;
  const Eigen::Vector3f* MeanOf(size_t cell) const;
  // Whether the ray a -> b (direction d, length len) crosses a parallel
  // layer of cell c's points in front of target b (normal n).
  bool CrossesLayer(size_t cell, const Eigen::Vector3f& a, const Eigen::Vector3f& d, float len,
                    const Eigen::Vector3f& b, const Eigen::Vector3f& n) const;
};

}  // namespace scan2bim::stages::internal
