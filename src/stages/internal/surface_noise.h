// The scan's surface noise, measured on the preprocessed cloud: it decides
// whether virtual lines of sight may stop at thin layers (preprocess.cc).
#pragma once

#include <Eigen/Core>
#include <cstddef>

#include "scan2bim/stages/working_cloud.h"

namespace scan2bim::stages::internal {

// The median, over a sample of points, of the RMS distance of a point's
// neighbours to their own best plane (its PCA normal through their mean);
// 0 without neighbour lists. Deterministic.
double SurfaceNoiseM(const WorkingCloud& cloud);

// The mean of point i's neighbour list (cloud.neighbors, -1 entries left
// out) and their count; the mean is zero when there are none. Shared by the
// noise measure and the two-faced refit's split by sheets.
Eigen::Vector3d NeighbourMean(const WorkingCloud& cloud, size_t i, size_t* count);

}  // namespace scan2bim::stages::internal
