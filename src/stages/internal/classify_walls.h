// The classify stage's wall rules (classify_walls.cc), called by
// ClassifyPlanes after the floors and ceilings are known.
#pragma once

#include <utility>
#include <vector>

#include "scan2bim/core/building_model.h"
#include "scan2bim/stages/classify.h"
#include "scan2bim/stages/working_cloud.h"

namespace scan2bim::stages::internal {

// The lowest floor and highest ceiling of the scan (else height quantiles).
struct Levels {
  double floor = 0, ceiling = 0;
};

// Walls: vertical planes near a slab that reach the local ceiling and floor,
// or the ceiling and most of the storey. Sets cls, reason and the planes'
// level_floor_z / level_ceiling_z; returns the wall ids. Planes from the
// floor, large, short of the fallback ceiling level with no ceiling plane
// over them go to *cut_candidates (for PromoteCutTopWalls).
std::vector<int> ClassifyWalls(const ClassifyOptions& o, const Levels& global,
                               std::vector<Plane>* planes, std::vector<int>* cut_candidates);

// Vertical planes in line with a wall face and close to it along it become
// walls too (appended to *wall_ids); chains repeat.
void ExtendWallLines(const WorkingCloud& cloud, const ClassifyOptions& o,
                     std::vector<Plane>* planes, std::vector<int>* wall_ids);

// A Manhattan side with no wall takes its outermost large vertical plane.
void PromoteMissingWalls(const WorkingCloud& cloud, const ClassifyOptions& o, double floor_z,
                         double ceiling_z, std::vector<Plane>* planes, std::vector<int>* walls);

// The extent of a plane's inliers along the horizontal direction t.
std::pair<double, double> Span(const WorkingCloud& cloud, const Plane& p, const Eigen::Vector2d& t);

}  // namespace scan2bim::stages::internal
