// Plain-type interface of the openings CGAL unit (opening_shapes.cc).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace scan2bim::stages::internal {

using Ring2 = std::vector<Eigen::Vector2d>;

// The gaps of a wall: the rectangle [lo, hi] minus the region covered by the
// points' 2D alpha shape (squared radius alpha_radius^2, regularized), as the
// boundary rings of the exact Boolean difference. Holes of the wall and
// notches of its border both come out as gap components; rings nest, so fill
// them with the even-odd rule. Rings smaller than min_ring_area_m2 are dropped
// from the alpha shape (speckle of sparse sampling).
std::vector<Ring2> WallGapRings(const std::vector<Eigen::Vector2d>& points, double alpha_radius,
                                double min_ring_area_m2, const Eigen::Vector2d& lo,
                                const Eigen::Vector2d& hi);

}  // namespace scan2bim::stages::internal
