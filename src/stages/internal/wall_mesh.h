// Exact wall solids: the wall's face polygon minus its openings (CGAL exact
// Boolean operations), triangulated and extruded through the thickness.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "scan2bim/core/mesh.h"

namespace scan2bim::stages::internal {

struct WallFrame {
  Eigen::Vector3d origin;  // axis start at z = 0
  Eigen::Vector3d u;       // along the axis (horizontal, unit)
  Eigen::Vector3d n;       // horizontal normal (unit), u x n = -z or +z
  double length = 0, bottom = 0, top = 0, thickness = 0;
};

// Rectangles (u0, z0, u1, z1) in wall coordinates to cut out.
struct Cut {
  double u0, z0, u1, z1;
};

// A closed mesh of the wall solid with true holes. Also returns the area of
// the face removed by the cuts (for checks against the openings).
TriMesh WallSolidMesh(const WallFrame& frame, const std::vector<Cut>& cuts, double* cut_area);

}  // namespace scan2bim::stages::internal

namespace scan2bim::stages::internal {

// Convex hull (counter-clockwise) of 2D points, by CGAL.
std::vector<Eigen::Vector2d> ConvexHull2(const std::vector<Eigen::Vector2d>& points);

}  // namespace scan2bim::stages::internal
