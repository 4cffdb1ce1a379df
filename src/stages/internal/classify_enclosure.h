// The classify stage's enclosure rule (classify_enclosure.cc), called by
// ClassifyPlanes once the walls are known.
#pragma once

#include <vector>

#include "scan2bim/core/building_model.h"
#include "scan2bim/stages/working_cloud.h"

namespace scan2bim::stages::internal {

// A floor seen through a doorway or window (the ground outside, a floor
// beyond the scan) is not enclosed by the walls found: from most of its
// cells, rays along the wall directions meet fewer walls than the scan has
// sides. Such floors become clutter, unless a sensor origin stands over
// them; ceilings (down-facing, a room height up: eaves, canopies) stay.
// walls: the wall plane ids.
void DemoteUnenclosedSlabs(const WorkingCloud& cloud, const std::vector<int>& walls,
                           std::vector<Plane>* planes);

}  // namespace scan2bim::stages::internal
