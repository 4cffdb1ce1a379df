// The storeys of the rooms stage and the empty space of its voxel grid: the
// voxels inside the building in each storey's band, seen empty when the
// cloud has sensor origins (paper 002 §3.1-3.2).
#pragma once

#include <cmath>
#include <vector>

#include "internal/rooms_grid.h"
#include "scan2bim/core/building_model.h"
#include "scan2bim/stages/segment_rooms.h"
#include "scan2bim/stages/working_cloud.h"

namespace scan2bim::stages::internal::rooms {

struct Storey {
  double floor_z = 0, ceiling_z = 0;
  int band_lo = 0, band_hi = -1;  // voxel layers (k) of the storey's empty space
};

// Index of the grid cell (side v) holding coordinate x.
inline int CellOf(double x, double v) { return int(std::floor(x / v)); }

// Storeys from the floor planes (a new storey starts a storey height above
// the last), each up to its highest ceiling below the next floor; the cloud's
// z extent stands in for missing floors and ceilings (cropped scans).
std::vector<Storey> FindStoreys(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                                const RoomOptions& o);

// Marks the voxels holding points occupied; their keys, sorted.
std::vector<Key> MarkOccupied(const WorkingCloud& cloud, double v, VoxelGrid* g);

// Marks the empty voxels of each storey's band over its inside plan cells
// (building contour, slab cover, slab zone); their keys.
std::vector<Key> MarkInside(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                            const std::vector<Storey>& storeys, const std::vector<Key>& occupied,
                            const RoomOptions& o, VoxelGrid* g);

// Whether any point has a sensor origin.
bool HasOrigins(const WorkingCloud& cloud);

// Moves the inside voxels no sensor ray crossed from *inside to the returned
// list, marked unseen.
std::vector<Key> SplitUnseen(const WorkingCloud& cloud, double v, VoxelGrid* g,
                             std::vector<Key>* inside);

// Moves back to *inside, as observed, the connected parts of *unseen that
// touch no observed inside voxel: a room no viewpoint saw into (virtual
// viewpoints placed in its neighbours, a sweep behind a closed door). The
// rooms' support and area tests keep such a part only when scanned points
// face it. Returns the voxels moved.
size_t RestoreEnclosedUnseen(VoxelGrid* g, int connectivity, std::vector<Key>* inside,
                             std::vector<Key>* unseen);

}  // namespace scan2bim::stages::internal::rooms
