// Wall solids from wall planes: opposite faces paired, ends joined.
#pragma once

#include <vector>

#include "scan2bim/core/building_model.h"
#include "scan2bim/stages/build_model.h"
#include "scan2bim/stages/working_cloud.h"
#include "wall_side.h"

namespace scan2bim::stages::internal {

// What the wall steps look up in the cloud: points by position, which are
// wall points, and the building's centre.
struct WallContext {
  WallContext(const WorkingCloud& cloud, const std::vector<Plane>& planes);
  const WorkingCloud& cloud;
  PointGrid2 grid;
  std::vector<char> wall_point;  // inlier of a wall plane
  Eigen::Vector2d centre;        // mean of the points, xy
  bool has_origins = false;      // some points know their sensor origin
};

std::vector<Wall> BuildWalls(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                             const ModelOptions& options);

// Moves wall ends onto the axis of the wall they meet: within join_distance_m
// of it (corners, T-junctions), or over a corner gap up to corner_gap_m that
// no point is seen through (clutter hid the corner).
void JoinWalls(const WallContext& ctx, const ModelOptions& options, std::vector<Wall>* walls);

}  // namespace scan2bim::stages::internal
