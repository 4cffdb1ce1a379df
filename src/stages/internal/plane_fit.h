// Least-squares plane statistics of a set of working points.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "scan2bim/core/building_model.h"

namespace scan2bim::stages::internal {

// Fills normal (oriented with the majority of the point normals), offset,
// centroid, extent, rms and area of `plane` from its inliers.
void FitPlane(const std::vector<Eigen::Vector3f>& points,
              const std::vector<Eigen::Vector3f>& normals, double voxel_size, Plane* plane);

// Two unit vectors spanning the plane: for walls u horizontal and v = z.
void PlaneAxes(const Eigen::Vector3d& normal, Eigen::Vector3d* u, Eigen::Vector3d* v);

}  // namespace scan2bim::stages::internal
