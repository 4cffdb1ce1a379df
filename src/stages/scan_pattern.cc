// The levelled scan pattern of laser scanners, the first evidence of the up
// axis (detect_frame.cc).
#include "internal/scan_pattern.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "scan2bim/core/log.h"
#include "scan2bim/core/math.h"

namespace scan2bim::stages::internal {
namespace {

// Scan-pattern histograms: bins finer than any scanner's angular step; points
// nearer than kMinPatternRangeM to their station are skipped (the angle of a
// short ray is all noise); below kMinPatternPoints there is no pattern to see.
constexpr double kPatternBinDeg = 0.02;
constexpr double kMinPatternRangeM = 0.3;
constexpr size_t kMinPatternPoints = 2000;
// The scan pattern shows up when one direction's bin occupancy is at most
// kMaxPatternOccupancy and the next best is kPatternContrast times higher.
constexpr double kMaxPatternOccupancy = 0.35;
constexpr double kPatternContrast = 2.0;

// Laser scanners are levelled and sweep fixed angular steps about their
// vertical axis: seen from its station, a scan's points fall on discrete
// elevation rings or azimuth columns about the true up axis only. Measures,
// per candidate axis, the share of occupied bins in fine histograms of the
// points' elevation and azimuth (low = quantised). Needs sensor origins.
// `sample` is in metres, the cloud's origins in file units times `scale`.
double ScanPatternOccupancy(const PointCloud& cloud, size_t stride, double scale,
                            const std::vector<Eigen::Vector3f>& sample, const Eigen::Vector3d& d) {
  const double bin = Radians(kPatternBinDeg);
  Eigen::Vector3d b1 = d.unitOrthogonal(), b2 = d.cross(b1);
  std::vector<int64_t> elev, azim;
  for (size_t i = 0; i < sample.size(); ++i) {
    const Eigen::Vector3f* o = cloud.OriginOf(i * stride);
    if (!o) continue;
    Eigen::Vector3d v = (sample[i] - static_cast<float>(scale) * *o).cast<double>();
    double n = v.norm();
    if (n < kMinPatternRangeM) continue;
    v /= n;
    elev.push_back(
        static_cast<int64_t>(std::floor(std::asin(std::clamp(d.dot(v), -1.0, 1.0)) / bin)));
    azim.push_back(static_cast<int64_t>(std::floor(std::atan2(b2.dot(v), b1.dot(v)) / bin)));
  }
  if (elev.size() < kMinPatternPoints) return 1.0;
  auto occupancy = [](std::vector<int64_t>* v) {
    std::sort(v->begin(), v->end());
    // Occupied bins over the central 90% of the range.
    size_t a = v->size() / 20, b = v->size() - 1 - v->size() / 20;
    int64_t span = (*v)[b] - (*v)[a] + 1;
    size_t used = std::unique(v->begin() + a, v->begin() + b + 1) - (v->begin() + a);
    return std::min(1.0,
                    static_cast<double>(used) / static_cast<double>(std::max<int64_t>(1, span)));
  };
  return std::min(occupancy(&elev), occupancy(&azim));
}

}  // namespace

bool ScanPatternUp(const PointCloud& cloud, size_t stride, double scale,
                   const std::vector<Eigen::Vector3f>& sample, const Direction dirs[3],
                   Eigen::Vector3d* up, std::string* why) {
  if (cloud.sensor_origins.empty()) return false;
  double q[3];
  for (int k = 0; k < 3; ++k)
    q[k] = dirs[k].support ? ScanPatternOccupancy(cloud, stride, scale, sample, dirs[k].d) : 1.0;
  int best = 0;
  for (int k = 1; k < 3; ++k)
    if (q[k] < q[best]) best = k;
  double second = 1.0;
  for (int k = 0; k < 3; ++k)
    if (k != best) second = std::min(second, q[k]);
  LogVerbose("frame: scan-pattern occupancy " + std::to_string(q[0]) + " " + std::to_string(q[1]) +
             " " + std::to_string(q[2]));
  if (q[best] > kMaxPatternOccupancy || second < kPatternContrast * q[best]) return false;
  Eigen::Vector3d d = dirs[best].d;
  int i;
  d.cwiseAbs().maxCoeff(&i);
  *up = d(i) < 0 ? -d : d;
  char buf[96];
  std::snprintf(buf, sizeof buf, "levelled scan pattern (occupancy %.2f vs %.2f)", q[best], second);
  *why = buf;
  return true;
}

}  // namespace scan2bim::stages::internal
