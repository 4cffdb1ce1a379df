// Neighbourhood operations on plain point arrays (a nanoflann kd-tree inside).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "parallel_for.h"  // ParallelFor, used with these helpers

namespace scan2bim::stages::internal {

// PCA of the neighbourhood `nb`: unit normal (unoriented), surface variation
// lambda_min / sum and the middle eigenvalue's share (near 0 for a line).
void Pca(const std::vector<Eigen::Vector3f>& points, const std::vector<std::size_t>& nb,
         Eigen::Vector3f* normal, float* curvature, double* middle_share);

// PCA normal (unit, unoriented) and surface variation
// lambda_min / (lambda_0 + lambda_1 + lambda_2) of each point's k-neighbourhood.
// Scanners that sample densely along scan lines but sparsely across them give
// line-shaped k-neighbourhoods; those points get up to 4k neighbours instead.
// When `offsets`/`neighbors` are given, they receive the neighbourhoods used
// (CSR: neighbours of i are neighbors[offsets[i] .. offsets[i+1]]).
void PcaNormals(const std::vector<Eigen::Vector3f>& points, int k,
                std::vector<Eigen::Vector3f>* normals, std::vector<float>* curvature,
                std::vector<uint32_t>* offsets = nullptr,
                std::vector<int32_t>* neighbors = nullptr);

struct IndexedTree;

// One kd-tree and one k-nearest query per point for the outlier statistics
// and the normals of the points kept (a kept point's normal neighbours come
// from its row unless the removed points leave fewer than k there): the
// preprocess stage built two trees and queried every point twice. Rows are
// int32, n * k of them; the points must outlive the table.
class NeighbourTable {
 public:
  NeighbourTable(const std::vector<Eigen::Vector3f>& points, int k);
  ~NeighbourTable();
  // Mean distance of each point to its k nearest neighbours (itself
  // excluded); k + 1 must not exceed the table's k.
  std::vector<float> MeanDistance(int k) const;
  // For each point without keep[i]: a kept point it reaches through a chain
  // of table neighbours each within max_dist_m of the next (the nearest
  // linked neighbour's, pass by pass), -1 if none or for kept points. Before
  // PcaNormals (which turns the rows into neighbour lists).
  std::vector<int32_t> KeptReached(const std::vector<uint8_t>& keep, double max_dist_m) const;
  // MedianSpacing (below) on the table's tree, before PcaNormals removes points.
  double MedianSpacing(size_t sample) const;
  // PcaNormals (below) of the points with keep[i] (all when empty), over the
  // kept points only, in their order; neighbours are kept-point indices.
  // Once: the table's rows become the neighbour lists.
  void PcaNormals(const std::vector<uint8_t>& keep, int k, std::vector<Eigen::Vector3f>* normals,
                  std::vector<float>* curvature, std::vector<uint32_t>* offsets,
                  std::vector<int32_t>* neighbors);

 private:
  void Fill(int k);
  void ListsInPlace(const std::vector<int32_t>& kept, const std::vector<int32_t>& remap, int k,
                    const std::vector<uint32_t>& size, const std::vector<uint8_t>& queried,
                    std::vector<uint32_t>* offsets, std::vector<int32_t>* neighbors);
  bool KeptNearest(size_t i, int k, std::vector<std::size_t>* nb) const;
  bool NormalOf(size_t i, int k, std::vector<std::size_t>* nb, std::vector<std::size_t>* wide,
                Eigen::Vector3f* normal, float* curvature) const;
  const std::vector<Eigen::Vector3f>& points_;
  int k_;
  std::unique_ptr<IndexedTree> tree_;
  std::vector<int32_t> table_;  // row i: its k nearest (i first), -1 past the last
  std::vector<uint8_t> keep_;
};

// Orients normals consistently by CGAL's minimum spanning tree propagation.
// Returns false when CGAL could not orient every point.
bool OrientNormalsMst(const std::vector<Eigen::Vector3f>& points, int k,
                      std::vector<Eigen::Vector3f>* normals);

// Median nearest-neighbour distance over (at most) `sample` evenly spaced points.
double MedianSpacing(const std::vector<Eigen::Vector3f>& points, size_t sample);

}  // namespace scan2bim::stages::internal
