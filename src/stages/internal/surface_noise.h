// The scan's surface noise, measured on the preprocessed cloud: it decides
// whether virtual lines of sight may stop at thin layers (preprocess.cc).
#pragma once

#include "scan2bim/stages/working_cloud.h"

namespace scan2bim::stages::internal {

// The median, over a sample of points, of the RMS distance of a point's
// neighbours to their own best plane (its PCA normal through their mean);
// 0 without neighbour lists. Deterministic.
double SurfaceNoiseM(const WorkingCloud& cloud);

}  // namespace scan2bim::stages::internal
