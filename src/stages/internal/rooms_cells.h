// Plan cells of the rooms stage's footprints, completed and trimmed before
// their outlines are traced (room_cells.cc).
#pragma once

#include <set>
#include <vector>

#include "internal/rooms_footprint.h"
#include "internal/rooms_space.h"

namespace scan2bim::stages::internal::rooms {

// The plan cells of storey st among the voxel keys (occupied false: any voxel
// in its band; true: between its floor and ceiling layers, as the contour's).
std::vector<Cell2> StoreyPlanCells(const std::vector<Key>& keys, const Storey& st, bool occupied,
                                   double cell_m);

// The cells of each doorway: its width along the host face, depth_m either
// side of its centre across (the wall's thickness).
std::vector<Cell2> DoorwayCells(const std::vector<Plane>& planes, const std::vector<Opening>& doors,
                                double depth_m, double cell_m);

// Adds to each room the unobserved cells it encloses: the 4-connected parts
// of `inside` that hold no room's observed cell and no barrier cell (occupied
// columns, doorways) and border the observed cells of one room only (the
// shadow of a door leaf or a cupboard): at least kEnclosingShare of its cell
// sides shared with rooms, not counting the sides on the line of a wall face
// facing the other room (normals within acos(cos_angle)); the cells behind
// such a face, less than its wall's thickness deep, are left out. *rooms[l] are the observed cells
// of group l of the storey; kept[l] false for the groups that are no room (a part bordering one of
// them is left alone). Returns the cells added.
size_t FillShadows(const std::vector<Cell2>& inside, const std::vector<Cell2>& barrier,
                   const std::vector<WallLine>& faces, const std::vector<double>& thickness,
                   double cos_angle, double cell_m, const std::vector<char>& kept,
                   std::vector<std::set<Cell2>*> rooms);

// The cells each wall face crosses within its extent (a face seen at a
// grazing angle is sampled too sparsely to occupy every cell it crosses).
std::vector<Cell2> FaceCells(const std::vector<WallLine>& walls, double cell_m);

// Thickness of the wall behind each face: the distance to the nearest face
// facing the other way behind it, within max_m, whose extent overlaps (normals
// within acos(cos_parallel) of opposite); faces without one get the median of
// the others (max_m when no face has one).
std::vector<double> FaceThickness(const std::vector<WallLine>& walls, double max_m,
                                  double cos_parallel);

// Removes the cells whose centre lies inside a wall: behind a face, less than
// its thickness deep, within its extent grown by margin_m. A footprint ends at
// the wall face, not in the window embrasures, doorways and the unobserved
// wall cores that the cells of empty space reach. Returns the cells removed.
size_t DropWallCells(const std::vector<WallLine>& walls, const std::vector<double>& thickness,
                     double cell_m, double margin_m, std::set<Cell2>* cells);

}  // namespace scan2bim::stages::internal::rooms
