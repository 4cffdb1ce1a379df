// The up axis from a laser scanner's levelled scan pattern (needs sensor
// origins): points fall on discrete elevation rings or azimuth columns about
// the true up axis only.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "frame_directions.h"
#include "scan2bim/core/point_cloud.h"

namespace scan2bim::stages::internal {

// The up axis from the scan pattern, when one dominant direction shows it
// clearly; the sign is left to the caller.
// `sample` is every stride-th point in metres, the cloud's origins are in
// file units times `scale`; *why says what was seen.
bool ScanPatternUp(const PointCloud& cloud, size_t stride, double scale,
                   const std::vector<Eigen::Vector3f>& sample, const Direction dirs[3],
                   Eigen::Vector3d* up, std::string* why);

}  // namespace scan2bim::stages::internal
