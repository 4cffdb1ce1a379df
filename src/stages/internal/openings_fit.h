// Fitting one candidate rectangle of a wall raster (opening_fit.cc): growing
// it over shadowed cells to the wall that encloses it, its edges from the
// samples next to them, and the hole test of a rectangle's cells, which the
// candidate search (opening_candidates.cc) and the rules (opening_rules.cc)
// both apply.
#pragma once

#include <array>

#include "openings_raster.h"

namespace scan2bim::stages::internal {

// Cells [iu0, iu1] x [iv0, iv1] hold few wall points: in fewer than
// opening_max_fill_ratio of the cells (paper 000) and, where wall points lie
// around, at most a tenth of the density around.
bool FewWallPoints(const WallRaster& r, int iu0, int iu1, int iv0, int iv1,
                   const OpeningOptions& o);

// A candidate grown over gap cells without wall points (shadowed or unseen),
// and which of its sides (left, right, bottom, top) wall closes.
struct GrownRect {
  CellRect rect;
  std::array<bool, 4> closed{};
};

// Grows c side by side, twice (a side grown first may let another grow
// further); only shadows cast for the stations that saw through c count.
GrownRect GrowRect(const WallRaster& r, const CellRect& c, const OpeningOptions& o);

// A grown rectangle's edges fitted to the samples next to them, in metres
// (u along the face, v = z), with its storey's levels.
struct FittedRect {
  double ul, ur, vb, vt;
  double floor_z, ceiling_z;
  std::array<double, 4> sigma;  // how well each edge (left, right, bottom, top) was seen
  double Width() const { return ur - ul; }
  double Height() const { return vt - vb; }
  double Bottom() const { return vb - floor_z; }  // above its storey's floor
};

// Fits c's edges; a bottom reaching the floor strip (or within
// door_floor_contact_m of its storey's floor) stands on the floor.
FittedRect FitEdges(const WallRaster& r, const CellRect& c, const OpeningOptions& o);

}  // namespace scan2bim::stages::internal
