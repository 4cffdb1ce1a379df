// Which side of a wall face the free space it was seen from lies on, decided
// without trusting the sign of the plane normal: the sensor origins of the
// face's points when known, else the points of the room in strips on either
// side of the face, else the side of the building's centre.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "plan_cell.h"
#include "scan2bim/stages/build_model.h"
#include "scan2bim/stages/working_cloud.h"

namespace scan2bim::stages::internal {

// Points of the working cloud bucketed on a horizontal grid, for strip queries.
class PointGrid2 {
 public:
  PointGrid2(const WorkingCloud& cloud, double cell_m);
  // Calls f(i) for every point whose xy lies in [lo, hi].
  template <class F>
  void ForEachIn(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, F&& f) const;

 private:
  double cell_;
  std::vector<std::pair<int64_t, int32_t>> sorted_;  // (cell key, point), by key
};

// A vertical face seen on the floor plan: n . p = d (n unit, horizontal),
// extent [s0, s1] along t = n rotated by +90 degrees, between bottom and top.
struct FaceLine {
  Eigen::Vector2d n, t;
  double d, s0, s1, bottom, top;
};

// How reliable a decided side is.
enum class SideSource { kNone = 0, kCentre = 1, kPoints = 2, kOrigins = 3 };

struct SeenSide {
  int sign = 0;  // +1: seen from the side n points to, -1: from the other, 0: unknown
  SideSource source = SideSource::kNone;
  double share = 0.0;  // of the votes / strip points on the decided side
};

// The evidence for one face. `own` marks the face plane's inliers, `wall`
// every wall plane's inliers (neither is room content).
SeenSide DecideSeenSide(const WorkingCloud& cloud, const PointGrid2& grid,
                        const std::vector<int32_t>& own, const std::vector<char>& wall,
                        const FaceLine& f, const Eigen::Vector2d& centre,
                        const ModelOptions& options);

template <class F>
void PointGrid2::ForEachIn(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, F&& f) const {
  const int i0 = int(std::floor(lo.x() / cell_)), i1 = int(std::floor(hi.x() / cell_));
  const int j0 = int(std::floor(lo.y() / cell_)), j1 = int(std::floor(hi.y() / cell_));
  for (int i = i0; i <= i1; ++i)
    for (int j = j0; j <= j1; ++j) {
      const int64_t k = PlanCellKey(i, j);
      auto it = std::lower_bound(sorted_.begin(), sorted_.end(), std::make_pair(k, int32_t(-1)));
      for (; it != sorted_.end() && it->first == k; ++it) f(it->second);
    }
}

}  // namespace scan2bim::stages::internal
