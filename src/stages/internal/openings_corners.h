// The walls meeting a wall's face, for its raster (openings stage): at its
// ends they are corners the raster extends to, within it T junctions no
// opening crosses.
#pragma once

#include <vector>

#include "openings_raster.h"

namespace scan2bim::stages::internal {

// Walls (other than w, not parallel to it) ending at the face line of r from
// the room side, within opening_corner_contact_m: where their planes meet
// the line (u) and their height. Needs r's frame (n, t, offset_h).
std::vector<MeetingWall> MeetingWalls(const WorkingCloud& cloud, const Plane& w,
                                      const std::vector<Plane>& planes, const OpeningOptions& o,
                                      const WallRaster& r);

// Extends [r->u0, *u1] to the corners with the meeting walls within
// opening_corner_reach_m of its ends (paper 000 §4.1: doors on the border of
// a wall segment).
void ExtendToCorners(const std::vector<MeetingWall>& meeting, const OpeningOptions& o,
                     WallRaster* r, double* u1);

// A wall meeting the face inside the raster stands where it meets: its
// column is no gap over its height, so the gaps on either side (two doors
// beside a T junction, its end hidden between them) stay apart.
void CloseJunctions(WallRaster* r);

}  // namespace scan2bim::stages::internal
