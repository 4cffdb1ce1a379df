// 2D side of the rooms stage: building contour (CGAL alpha shape, kept in
// room_footprint.cc) and room footprint polygons from cell sets.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <utility>
#include <vector>

namespace scan2bim::stages::internal::rooms {

using Cell2 = std::pair<int, int>;  // (i, j) of a cell of side cell_m at the origin

// Cells inside the building: the occupied cells and the space they enclose,
// after closing gaps narrower than 2 * alpha_m (concave hull by a regularized
// alpha shape). Parts enclosing less free area than min_free_area_m2 (outside
// surfaces seen through windows) are dropped. Sorted.
std::vector<Cell2> BuildingCells(const std::vector<Cell2>& occupied, double cell_m, double alpha_m,
                                 double min_free_area_m2);

// Counter-clockwise outer boundary of the largest 4-connected part of `cells`
// (holes ignored), in metres, without collinear vertices.
std::vector<Eigen::Vector2d> OutlineOfCells(std::vector<Cell2> cells, double cell_m);

// Douglas-Peucker on a closed polygon.
std::vector<Eigen::Vector2d> SimplifyClosed(const std::vector<Eigen::Vector2d>& poly,
                                            double tolerance_m);

// A wall face as a line n . p = d (n unit, towards the room it was seen from)
// with its xy extent.
struct WallLine {
  Eigen::Vector2d n = Eigen::Vector2d::UnitX();
  double d = 0.0;
  Eigen::Vector2d lo = Eigen::Vector2d::Zero(), hi = Eigen::Vector2d::Zero();
  double z_lo = 0.0, z_hi = 0.0;  // height extent of the face
};

// Moves every edge of a CCW polygon onto the wall face facing it within
// snap_m (normals within acos(cos_angle)), else outwards by grow_m (the empty
// cells stop short of the faces), and re-intersects consecutive edges
// (edges within acos(cos_angle) of parallel are joined by a step).
std::vector<Eigen::Vector2d> SnapEdges(const std::vector<Eigen::Vector2d>& poly,
                                       const std::vector<WallLine>& walls, double snap_m,
                                       double cos_angle, double margin_m, double grow_m);

// Drops repeated and collinear vertices.
std::vector<Eigen::Vector2d> CleanPolygon(const std::vector<Eigen::Vector2d>& poly);

double SignedArea(const std::vector<Eigen::Vector2d>& poly);

}  // namespace scan2bim::stages::internal::rooms
