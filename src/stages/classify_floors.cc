// Stage "classify", raised-floor rule: a floor is the lowest surface around
// it. The column test of ClassifyFloors only sees up-facing planes, so where
// the floor itself is missing (a merged cloud cropped in height, a view that
// misses it) a desk top is the lowest of its columns; the points under and
// beside it (its sides, legs, the walls down to the cropped floor) tell.
#include "internal/classify_floors.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unordered_set>

#include "internal/plan_cell.h"
#include "scan2bim/core/log.h"
#include "scan2bim/core/math.h"

namespace scan2bim::stages::internal {
namespace {

// Around a plane: the plan cells (column_cell_m) within this of its inliers'
// cells (as the beside test of ClassifyFloors, 0.5 m), so that a top against
// a wall takes in the wall, and an L-shaped floor not the space in its bend.
constexpr double kAroundM = 0.5;
// A floor has next to nothing below it: stray returns and what a window or
// a stairwell shows stay well under this share of the points around it; a
// desk top's sides, legs and the walls below it are more (about 17% around
// the TUM room1 desk, none around the floors of the PCL room and Kinect scans).
constexpr double kMinBelowShare = 0.05;
// How deep the scan goes below: this quantile of the points below (a few
// deep stray returns do not make a storey).
constexpr double kDepthQuantile = 0.1;

// The plan cells within `reach` cells of the plane's inliers.
std::unordered_set<int64_t> CellsAround(const WorkingCloud& cloud, const Plane& p, double cell,
                                        int reach) {
  std::unordered_set<int64_t> own, around;
  for (int32_t k : p.inliers) own.insert(PlanCellKey(cloud.points[k], cell));
  for (int64_t c : own)
    for (int di = -reach; di <= reach; ++di)
      for (int dj = -reach; dj <= reach; ++dj)
        around.insert(PlanCellKey(PlanCellI(c) + di, PlanCellJ(c) + dj));
  return around;
}

}  // namespace

void DemoteRaisedFloors(const WorkingCloud& cloud, const ClassifyOptions& o,
                        std::vector<Plane>* planes) {
  const int reach = std::max(1, static_cast<int>(std::lround(kAroundM / o.column_cell_m)));
  for (Plane& p : *planes) {
    if (p.cls != PointClass::kFloor) continue;
    const std::unordered_set<int64_t> cells = CellsAround(cloud, p, o.column_cell_m, reach);
    const double z = p.centroid.z();
    size_t around = 0;
    std::vector<float> below;
    for (const auto& q : cloud.points) {
      if (!cells.count(PlanCellKey(q, o.column_cell_m))) continue;
      ++around;
      if (q.z() < z - o.max_floor_step_m) below.push_back(q.z());
    }
    const double share = double(below.size()) / double(std::max<size_t>(1, around));
    if (below.empty() || share < kMinBelowShare) continue;
    const double depth = z - NthSmallest(&below, size_t(kDepthQuantile * double(below.size())));
    char buf[128];
    std::snprintf(buf, sizeof buf,
                  "classify: floor plane %d: %.0f%% of the points around it below, to %.2f m", p.id,
                  100 * share, depth);
    LogVerbose(buf);
    if (depth >= o.min_room_height_m) continue;  // a storey over another
    p.cls = PointClass::kOther;
    p.reason = "horizontal, the scan goes on below it by less than a storey (furniture)";
  }
}

}  // namespace scan2bim::stages::internal
