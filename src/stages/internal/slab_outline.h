// Floor and ceiling slab outlines bounded by the walls: a slab covers what
// its own points cover (gaps closed, holes filled) and what a closed ring of
// walls encloses, up to the wall faces, never through a wall.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "scan2bim/core/building_model.h"
#include "scan2bim/stages/build_model.h"

namespace scan2bim::stages::internal {

// Counter-clockwise outlines of the slab through the points `xy` (its own
// floor or ceiling points), cut by `walls` (and the lines of their free
// ends), snapped to their faces, within `limit` (a room footprint) grown by
// slab_room_margin_m when it is not empty. Where the own points cover too
// little of `limit`, the footprint stands in for them (floors and ceilings
// cropped from the scan). Usually one outline; more when walls cut the room
// into parts each seen from inside; none when nothing is left.
std::vector<std::vector<Eigen::Vector2d>> SlabOutlines(const std::vector<Eigen::Vector2d>& xy,
                                                       const std::vector<const Wall*>& walls,
                                                       const std::vector<Eigen::Vector2d>& limit,
                                                       const ModelOptions& options);

}  // namespace scan2bim::stages::internal
