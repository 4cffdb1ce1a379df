// The scan's surface noise (internal/surface_noise.h).
#include "internal/surface_noise.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "scan2bim/core/math.h"

namespace scan2bim::stages::internal {
namespace {

// Points sampled, and the fewest neighbours for a point's spread.
constexpr size_t kNoiseSamples = 20000;
constexpr size_t kMinNeighbours = 6;

}  // namespace

// Laser scans' voxel centroids lie within about 2 mm of their surface, a
// depth camera's sweep's within 4-9 mm (range noise and disparity steps),
// even where no frame organisation tells the sensor.
Eigen::Vector3d NeighbourMean(const WorkingCloud& c, size_t i, size_t* count) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  *count = 0;
  for (uint32_t k = c.neighbor_offsets[i]; k < c.neighbor_offsets[i + 1]; ++k)
    if (c.neighbors[k] >= 0) mean += c.points[size_t(c.neighbors[k])].cast<double>(), ++*count;
  return *count ? Eigen::Vector3d(mean / double(*count)) : mean;
}

double SurfaceNoiseM(const WorkingCloud& c) {
  const size_t n = c.size();
  if (n == 0 || c.neighbor_offsets.size() != n + 1) return 0;
  const size_t stride = std::max<size_t>(1, n / kNoiseSamples);
  std::vector<double> rms;
  for (size_t i = 0; i < n; i += stride) {
    const uint32_t e0 = c.neighbor_offsets[i], e1 = c.neighbor_offsets[i + 1];
    size_t count = 0;
    const Eigen::Vector3d mean = NeighbourMean(c, i, &count);
    if (count < kMinNeighbours) continue;
    const Eigen::Vector3d nrm = c.normals[i].cast<double>();
    double ss = 0;
    for (uint32_t k = e0; k < e1; ++k)
      if (c.neighbors[k] >= 0) {
        const double d = nrm.dot(c.points[size_t(c.neighbors[k])].cast<double>() - mean);
        ss += d * d;
      }
    rms.push_back(std::sqrt(ss / double(count)));
  }
  return rms.empty() ? 0.0 : NthSmallest(&rms, rms.size() / 2);
}

}  // namespace scan2bim::stages::internal
