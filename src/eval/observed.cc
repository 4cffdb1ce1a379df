#include "scan2bim/eval/observed.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "scan2bim/core/point_cloud.h"

namespace scan2bim::eval {

namespace {

// Truth classes whose points make up an opening's surround.
bool FrameClass(int32_t c) {
  return c == static_cast<int32_t>(PointClass::kWall) ||
         c == static_cast<int32_t>(PointClass::kDoor) ||
         c == static_cast<int32_t>(PointClass::kWindow);
}

constexpr double kBucketM = 1.0;     // xy buckets of the point index
constexpr double kFloorGapM = 0.05;  // strips start this far above the sill / threshold

int64_t Key(int64_t i, int64_t j) { return (i << 32) ^ (j & 0xffffffff); }

}  // namespace

std::vector<double> OpeningRingDensity(const std::vector<Opening>& openings,
                                       const std::vector<Eigen::Vector3d>& points,
                                       const std::vector<int32_t>& truth_class, double ring_m,
                                       double depth_m) {
  std::unordered_map<int64_t, std::vector<int32_t>> buckets;
  for (size_t i = 0; i < points.size(); ++i) {
    if (i < truth_class.size() && !FrameClass(truth_class[i])) continue;
    buckets[Key(static_cast<int64_t>(std::floor(points[i].x() / kBucketM)),
                static_cast<int64_t>(std::floor(points[i].y() / kBucketM)))]
        .push_back(static_cast<int32_t>(i));
  }
  std::vector<double> density(openings.size(), -1.0);
  for (size_t k = 0; k < openings.size(); ++k) {
    const Opening& o = openings[k];
    if (o.axis.norm() == 0 || o.width <= 0 || o.height <= 0) continue;
    const Eigen::Vector2d u = o.axis.normalized(), n(-u.y(), u.x());
    const double half_w = o.width / 2, z0 = o.center.z() - o.height / 2 + kFloorGapM;
    const double z1 = o.center.z() + o.height / 2;
    const double reach = half_w + ring_m + depth_m;
    const Eigen::Vector2d c = o.center.head<2>();
    size_t count = 0;
    for (int64_t i = static_cast<int64_t>(std::floor((c.x() - reach) / kBucketM));
         i <= static_cast<int64_t>(std::floor((c.x() + reach) / kBucketM)); ++i)
      for (int64_t j = static_cast<int64_t>(std::floor((c.y() - reach) / kBucketM));
           j <= static_cast<int64_t>(std::floor((c.y() + reach) / kBucketM)); ++j) {
        auto it = buckets.find(Key(i, j));
        if (it == buckets.end()) continue;
        for (int32_t idx : it->second) {
          const Eigen::Vector3d& p = points[idx];
          const Eigen::Vector2d d = p.head<2>() - c;
          const double du = std::abs(d.dot(u)), dn = std::abs(d.dot(n));
          if (dn > depth_m || du > half_w + ring_m || p.z() < z0 || p.z() > z1 + ring_m) continue;
          if (du < half_w && p.z() < z1) continue;  // inside the opening itself
          ++count;
        }
      }
    const double area = 2 * ring_m * (z1 - z0) + (o.width + 2 * ring_m) * ring_m;
    density[k] = count / area;
  }
  return density;
}

void ScoreObserved(const std::vector<double>& density, double min_density_per_m2,
                   OpeningScores* s) {
  std::vector<bool> matched(density.size(), false);
  for (const OpeningMatch& m : s->matches)
    if (m.truth >= 0 && static_cast<size_t>(m.truth) < matched.size()) matched[m.truth] = true;
  s->observed_count = 0;
  s->tp_observed = 0;
  s->unobserved.clear();
  for (size_t i = 0; i < density.size(); ++i) {
    if (density[i] >= 0 && density[i] < min_density_per_m2) {
      s->unobserved.push_back(static_cast<int>(i));
      continue;
    }
    ++s->observed_count;
    s->tp_observed += matched[i];
  }
  if (s->observed_count > 0)
    s->recall_observed = static_cast<double>(s->tp_observed) / s->observed_count;
  else
    s->recall_observed.reset();
}

}  // namespace scan2bim::eval
