// The plan area a storey's rooms may occupy: under its ceilings (or anything
// else high in the storey) or over its floors. Rays leaving through open sides, glazing and
// doorways reach surfaces outside the building; without this bound the free space they cross
// becomes room (a one-room scan with two glazed sides came out at 2.2x its floor area).
#pragma once

#include <vector>

#include "internal/rooms_footprint.h"
#include "scan2bim/core/building_model.h"
#include "scan2bim/stages/working_cloud.h"

namespace scan2bim::stages::internal::rooms {

struct SlabZoneParams {
  double floor_z = 0, ceiling_z = 0;  // the storey's levels
  double level_tol_m = 0.1;   // a floor within this of floor_z bounds (ground outside is lower)
  double point_tol_m = 0.05;  // horizontal points this close to a floor level mark it
  double cell_m = 0.1;        // plan cell side
  double close_m = 1.5;       // coverage gaps up to 2x this (furniture shadows) are closed
  double margin_m = 0.1;      // then grown by this (a cell: coverage ends at cell edges)
};

// A floor plane within tol_m of the storey's floor level, or a ceiling plane
// above that floor reaching down to at most tol_m above the storey's ceiling.
bool SlabOfStorey(const Plane& plane, double floor_z, double ceiling_z, double tol_m);

// Keeps the cells of `cells` (sorted) inside the slab zone; returns them
// unchanged when the storey has no floor or ceiling plane to bound it.
std::vector<Cell2> KeepInSlabZone(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                                  const SlabZoneParams& p, std::vector<Cell2> cells);

// The cells over the storey's floor level and under its top (ceiling
// planes, anything high that is not a wall), each coverage closed over gaps
// up to 2x close_m: the inside of the storey where the building contour leaks
// (glazing seen through, a partial scan's open sides) and the slab planes end
// short of the sparse far samples. Outside there is no floor at the storey's
// level under something high.
std::vector<Cell2> UnderTopOverFloor(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                                     const SlabZoneParams& p);

}  // namespace scan2bim::stages::internal::rooms
