// The classify stage's raised-floor rule (classify_floors.cc), called by
// ClassifyPlanes after the floor rules and before the ceilings.
#pragma once

#include <vector>

#include "scan2bim/core/building_model.h"
#include "scan2bim/stages/classify.h"
#include "scan2bim/stages/working_cloud.h"

namespace scan2bim::stages::internal {

// A "floor" the scan goes on below, by more than a step but less than a
// storey, is a furniture top whose floor was cropped or not seen: it becomes
// clutter. Floors a storey or more above the points below (a mezzanine) stay.
void DemoteRaisedFloors(const WorkingCloud& cloud, const ClassifyOptions& o,
                        std::vector<Plane>* planes);

}  // namespace scan2bim::stages::internal
