// Window rules of the openings stage beyond the hole and size tests of
// FitRect (opening_rules.cc): panes, and what looks like a window but is
// none (an object mounted on the wall, the free top edge of a low wall).
#pragma once

#include <array>
#include <vector>

#include "openings_raster.h"

namespace scan2bim::stages::internal {

// A window's fitted rectangle: cells [iu0, iu1] x [iv0, iv1], edges ul, ur
// (along the face) and vt (top, z), and its storey's ceiling.
struct WindowCells {
  int iu0, iu1, iv0, iv1;
  double ul, ur, vt, ceiling_z;
};

// Panes: vertical frame bars (frame points in window_bar_min_ratio of the
// rows) between the outer frames, one more than the bars.
int WindowPanes(const WallRaster& r, const WindowCells& w, const OpeningOptions& o);

// Whether a window is none: its cells covered by something standing on the
// face within the wall's depth (a dispenser, a panel: a slot or recess in it
// lets a few rays through), or no wall above it up to the ceiling while a
// jamb is open too (the free top of a wall piece lower than the storey, e.g.
// a toilet partition: the wall below and one jamb close it). `closed`: the
// sides (left, right, bottom, top) the wall closed when growing.
bool NoWindow(const WallRaster& r, const WindowCells& w, const std::array<bool, 4>& closed,
              const OpeningOptions& o);

// Marks in cand the dark cells of the wall's gaps (ids in gap_comp) between
// the face and a seen-through cell of cand, along a row or a column: gap
// cells where no ray ended, crossed or stopped and nothing stands within 1 m
// of the face. A window onto the sky returns no points: rays through it come
// back only from its far reveal, its sill or head and the ground, so only
// strips of it are seen through, and between them and the near jamb (or the
// near one of lintel and sill) the rays went out. The seen-through cell must
// lie beyond the dark run from its station (between the face and the
// station the run would be a sparse wall's gap past the far reveal: the pier
// to the next window, the lintel); a run ending at a shadow or the raster's
// end stays unknown. Seen-through cells count in gaps with min_seen of them.
// added: the cells marked.
void AddDarkCells(const WallRaster& r, const std::vector<int>& gap_comp, int min_seen,
                  std::vector<char>* cand, std::vector<char>* added);

// The parts of candidate c between the columns of wall face inside it (a
// column of cells mostly covered by the alpha shape or holding wall points):
// a pier between two windows, which seen-through and dark cells bridge where
// the pier's sparse samples leave a gap cell. None when c is all face.
std::vector<CellRect> SplitAtFace(const WallRaster& r, const CellRect& c, const OpeningOptions& o);

}  // namespace scan2bim::stages::internal
