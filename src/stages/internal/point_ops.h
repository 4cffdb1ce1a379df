// Neighbourhood operations on plain point arrays (CGAL kd-tree inside).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "parallel_for.h"  // ParallelFor, used with these helpers

namespace scan2bim::internal {

// k-nearest-neighbour queries over one point array, built once and shared by
// the passes that need neighbourhoods (the kd-tree stays in point_ops.cc).
class NeighborIndex {
 public:
  explicit NeighborIndex(const std::vector<Eigen::Vector3f>& points);
  ~NeighborIndex();
  size_t size() const;
  // The k nearest points to point i (i itself first), nearest first;
  // coincident points in input order. Thread-safe.
  void Knn(size_t i, int k, std::vector<size_t>* out) const;

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
};

// The k nearest neighbours of every point as rows of k indices (Knn order,
// the point itself first; -1 pads a row when the cloud has fewer points).
std::vector<int32_t> KnnTable(const NeighborIndex& index, int k);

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
// The same with an index over `points`.
void PcaNormals(const NeighborIndex& index, const std::vector<Eigen::Vector3f>& points, int k,
                std::vector<Eigen::Vector3f>* normals, std::vector<float>* curvature,
                std::vector<uint32_t>* offsets = nullptr,
                std::vector<int32_t>* neighbors = nullptr);

// Neighbourhoods of a subset of the index's points: points[m] is index point
// kept[m] (kept ascending), and neighbourhoods hold kept points only, as if
// the index had been built on `points`. `table` (KnnTable rows of table_k,
// may be empty) answers the queries it holds enough kept points for.
struct KeptSubset {
  const NeighborIndex* index = nullptr;
  const std::vector<int32_t>* kept = nullptr;
  const std::vector<int32_t>* table = nullptr;
  int table_k = 0;
};
void PcaNormals(const KeptSubset& subset, const std::vector<Eigen::Vector3f>& points, int k,
                std::vector<Eigen::Vector3f>* normals, std::vector<float>* curvature,
                std::vector<uint32_t>* offsets, std::vector<int32_t>* neighbors);

// Orients normals consistently by CGAL's minimum spanning tree propagation.
// Returns false when CGAL could not orient every point.
bool OrientNormalsMst(const std::vector<Eigen::Vector3f>& points, int k,
                      std::vector<Eigen::Vector3f>* normals);

// Median nearest-neighbour distance over (at most) `sample` evenly spaced
// points of the index's `points`.
double MedianSpacing(const NeighborIndex& index, const std::vector<Eigen::Vector3f>& points,
                     size_t sample);

}  // namespace scan2bim::internal
