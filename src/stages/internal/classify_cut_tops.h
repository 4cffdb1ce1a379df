// The classify stage's cut-top rule (classify_cut_tops.cc), called by
// ClassifyPlanes after ClassifyWalls.
#pragma once

#include <vector>

#include "scan2bim/core/building_model.h"
#include "scan2bim/stages/classify.h"
#include "scan2bim/stages/working_cloud.h"

namespace scan2bim::stages::internal {

// Candidates (from ClassifyWalls: vertical, from the floor, a large share of
// the storey, short of the fallback ceiling level, no ceiling plane over
// them) whose top is where the sensors saw nothing more above (the edge of a
// camera's view, a cloud cropped in height) become walls (appended to
// *wall_ids). A free top, with something seen over it, stays clutter.
void PromoteCutTopWalls(const WorkingCloud& cloud, const ClassifyOptions& o,
                        const std::vector<int>& candidates, std::vector<Plane>* planes,
                        std::vector<int>* wall_ids);

}  // namespace scan2bim::stages::internal
