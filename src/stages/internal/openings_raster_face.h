#pragma once
// The raster of one wall before the rays (opening_raster_face.cc): used by
// BuildRaster (opening_raster.cc).
#include <vector>

#include "openings_raster.h"
#include "openings_shapes.h"

namespace scan2bim::stages::internal {

// The wall's frame (u along the face, v = z), its storey levels, its extent
// to the corners, and the raster's layers sized and zeroed.
WallRaster EmptyRaster(const WorkingCloud& cloud, const Plane& w, const std::vector<Plane>& planes,
                       const OpeningOptions& o);

// Per inlier of w: whether it lies on a closed leaf merged into the wall
// plane (a leaf recessed by a few cm is within the coplanar-merge distance).
std::vector<char> MergedLeafPoints(const WorkingCloud& cloud, const Plane& w, const WallRaster& r,
                                   const OpeningOptions& o);

// The wall's own points into r (wall_uv, wall counts), less merged leaves
// and frames off the face.
void AddWallPoints(const WorkingCloud& cloud, const Plane& w, const std::vector<char>& merged_leaf,
                   const OpeningOptions& o, WallRaster* r);

// Marks the raster cells inside the gap rings between v_lo and v_hi.
void RasterizeGaps(const std::vector<Ring2>& rings, double v_lo, double v_hi, WallRaster* r);

}  // namespace scan2bim::stages::internal
