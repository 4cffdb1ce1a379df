// Neighbourhood operations on plain point arrays (CGAL kd-tree inside).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "parallel_for.h"  // ParallelFor, used with these helpers

namespace scan2bim::internal {

// Mean distance of each point to its k nearest neighbours (itself excluded).
std::vector<float> MeanNeighborDistance(const std::vector<Eigen::Vector3f>& points, int k);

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

// Orients normals consistently by CGAL's minimum spanning tree propagation.
// Returns false when CGAL could not orient every point.
bool OrientNormalsMst(const std::vector<Eigen::Vector3f>& points, int k,
                      std::vector<Eigen::Vector3f>* normals);

// Median nearest-neighbour distance over (at most) `sample` evenly spaced points.
double MedianSpacing(const std::vector<Eigen::Vector3f>& points, size_t sample);

}  // namespace scan2bim::internal
