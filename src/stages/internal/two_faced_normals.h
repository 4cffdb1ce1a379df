// Normals of thin walls seen from both sides, refit over one face
// (two_faced_normals.cc; run by the preprocess stage before orientation).
#pragma once

#include "scan2bim/stages/preprocess.h"
#include "scan2bim/stages/working_cloud.h"

namespace scan2bim::stages::internal {

// A thin wall scanned from both sides at coarse spacing (far range, fast
// scans): the k nearest neighbours reach its other face, 7-12 cm away, the
// PCA normal tilts into the wall and region growing loses both faces. Such a
// curved estimate is refit over the neighbours seen from the point's own
// sensor, one face only, and kept when clearly flatter. The neighbourhood
// graph is kept: region growing's distance test separates the faces.
// Virtual viewpoints see through such a wall more often, so with by_sheets
// (no origins, low noise) a point whose split by sensor fails is split by
// sheets (SplitBySheets).
void RefitTwoFacedNormals(const PreprocessOptions& o, bool by_sheets, WorkingCloud* cloud);

}  // namespace scan2bim::stages::internal
