// Stage "classify", raised-floor rule: a floor is the lowest surface around
// it. The column test of ClassifyFloors only sees up-facing planes, so where
// the floor itself is missing (a merged cloud cropped in height, a view that
// misses it) a desk top is the lowest of its columns; the points under and
// beside it (its sides, legs, the walls down to the cropped floor) tell.
#include "internal/classify_floors.h"

#include "scan2bim/core/math.h"

namespace scan2bim::stages::internal {
namespace {

// Around a plane: its bounding box grown by this in plan (as the beside
// test of ClassifyFloors, 0.5 m), so a top against a wall takes in the wall.
constexpr double kAroundMarginM = 0.5;
// A floor has next to nothing below it: stray returns and what a window or
// a stairwell shows stay well under this share of the points around it; a
// desk top's sides, legs and the walls below it are more (17% around the
// TUM room1 desk, 0% around the floors of the PCL room and Kinect scans).
constexpr double kMinBelowShare = 0.05;
// How deep the scan goes below: this quantile of the points below (a few
// deep stray returns do not make a storey).
constexpr double kDepthQuantile = 0.1;

}  // namespace

void DemoteRaisedFloors(const WorkingCloud& cloud, const ClassifyOptions& o,
                        std::vector<Plane>* planes) {
  for (Plane& p : *planes) {
    if (p.cls != PointClass::kFloor) continue;
    const double z = p.centroid.z(), m = kAroundMarginM;
    size_t around = 0;
    std::vector<float> below;
    for (const auto& q : cloud.points) {
      if (q.x() < p.min.x() - m || q.x() > p.max.x() + m || q.y() < p.min.y() - m ||
          q.y() > p.max.y() + m)
        continue;
      ++around;
      if (q.z() < z - o.max_floor_step_m) below.push_back(q.z());
    }
    if (below.empty() || double(below.size()) < kMinBelowShare * double(around)) continue;
    const double deepest = NthSmallest(&below, size_t(kDepthQuantile * double(below.size())));
    if (z - deepest >= o.min_room_height_m) continue;  // a storey over another
    p.cls = PointClass::kOther;
    p.reason = "horizontal, the scan goes on below it by less than a storey (furniture)";
  }
}

}  // namespace scan2bim::stages::internal
