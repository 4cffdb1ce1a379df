// Stage "classify", raised-floor rule: a floor is the lowest surface around
// it. The column test of ClassifyFloors only sees up-facing planes, so where
// the floor itself is missing (a merged cloud cropped in height, a view that
// misses it) a desk top is the lowest of its columns; the points under and
// beside it (its sides, legs, the walls down to the cropped floor) tell.
#include "internal/classify_floors.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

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

// Which floors' surroundings (the plan cells within `reach` cells of their
// inliers' cells) hold each cell: the cell's first link, each link a floor
// and the cell's next link (-1: none), so that one pass over the cloud serves
// every floor.
struct CellFloors {
  std::unordered_map<int64_t, int32_t> first;
  std::vector<std::pair<int32_t, int32_t>> links;
};

CellFloors CellsAroundFloors(const WorkingCloud& cloud, const std::vector<Plane*>& floors,
                             double cell, int reach) {
  CellFloors m;
  // Every point of the cloud is looked up: short bucket chains pay.
  m.first.max_load_factor(0.25);
  for (size_t f = 0; f < floors.size(); ++f) {
    std::unordered_set<int64_t> own;
    for (int32_t k : floors[f]->inliers) own.insert(PlanCellKey(cloud.points[k], cell));
    for (int64_t c : own)
      for (int di = -reach; di <= reach; ++di)
        for (int dj = -reach; dj <= reach; ++dj) {
          const int64_t key = PlanCellKey(PlanCellI(c) + di, PlanCellJ(c) + dj);
          auto [it, added] = m.first.emplace(key, -1);
          // Floors come in turn: a cell that has floor f has it first.
          if (it->second >= 0 && m.links[it->second].first == static_cast<int32_t>(f)) continue;
          m.links.emplace_back(static_cast<int32_t>(f), it->second);
          it->second = static_cast<int32_t>(m.links.size() - 1);
        }
  }
  return m;
}

// A floor's surroundings: how many points they hold and the heights of those
// more than max_floor_step_m below the floor.
struct Around {
  size_t points = 0;
  std::vector<float> below;
};

std::vector<Around> PointsAround(const WorkingCloud& cloud, const std::vector<Plane*>& floors,
                                 const CellFloors& m, const ClassifyOptions& o) {
  std::vector<double> low(floors.size());
  for (size_t f = 0; f < floors.size(); ++f) low[f] = floors[f]->centroid.z() - o.max_floor_step_m;
  std::vector<Around> a(floors.size());
  for (const auto& q : cloud.points) {
    const auto it = m.first.find(PlanCellKey(q, o.column_cell_m));
    if (it == m.first.end()) continue;
    for (int32_t l = it->second; l >= 0; l = m.links[l].second) {
      const int32_t f = m.links[l].first;
      ++a[f].points;
      if (q.z() < low[f]) a[f].below.push_back(q.z());
    }
  }
  return a;
}

}  // namespace

void DemoteRaisedFloors(const WorkingCloud& cloud, const ClassifyOptions& o,
                        std::vector<Plane>* planes) {
  const int reach = std::max(1, static_cast<int>(std::lround(kAroundM / o.column_cell_m)));
  std::vector<Plane*> floors;
  for (Plane& p : *planes)
    if (p.cls == PointClass::kFloor) floors.push_back(&p);
  if (floors.empty()) return;
  std::vector<Around> around =
      PointsAround(cloud, floors, CellsAroundFloors(cloud, floors, o.column_cell_m, reach), o);
  for (size_t f = 0; f < floors.size(); ++f) {
    Plane& p = *floors[f];
    const double z = p.centroid.z();
    std::vector<float>& below = around[f].below;
    const double share = double(below.size()) / double(std::max<size_t>(1, around[f].points));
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
