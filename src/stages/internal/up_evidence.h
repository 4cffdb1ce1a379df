// Which way is up along a vertical axis, from a cloud without sensor origins.
// The geometry of a room is symmetric under the flip (a table seen from above
// and a lamp seen from below hide the slab behind them alike); gravity shows
// only in what stands on floors: furniture tops, wide and 0.3-1.2 m above a
// floor level; doorways, wall gaps rising from the floor to a door height
// (furniture against a wall shadows it the same way).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace scan2bim::stages::internal {

struct UpEvidence {
  std::vector<double> levels;  // heights of the large horizontal slabs, ascending
  double furniture_up = 0;     // m2 of wide tops 0.3-1.2 m above a slab level
  double furniture_down = 0;   // m2 of wide undersides 0.3-1.2 m below one
  double doors_up = 0;         // m of wall gaps rising 1.7-2.5 m from the wall's foot
  double doors_down = 0;       // m of wall gaps hanging 1.7-2.5 m from its top
  // > 0: `up` is up, < 0: it is down, 0: no evidence either way.
  double Score() const;
  std::string Describe() const;
};

// Evidence along `up` from sample points and their unoriented normals;
// `wall_normals` are the horizontal directions walls face (dominant normals).
UpEvidence UpSignEvidence(const std::vector<Eigen::Vector3f>& points,
                          const std::vector<Eigen::Vector3f>& normals, const Eigen::Vector3d& up,
                          const std::vector<Eigen::Vector3d>& wall_normals);

// Share of the xy cells (normal to `axis`) where surfaces facing along it
// stand a storey height (2.1-3.8 m) apart: high for the true up axis, low for
// a horizontal one unless rooms happen to be a storey wide.
double StoreyShare(const std::vector<Eigen::Vector3f>& points,
                   const std::vector<Eigen::Vector3f>& normals, const Eigen::Vector3d& axis);

// Manhattan angle (degrees, about z after `rotation`) from every near-vertical
// surface normal: circular mean of four times the azimuth, then refined
// within 10 degrees of it (noisy depth-camera walls vote too). Returns
// `fallback_deg` when no wall normal is seen.
double RefineManhattanDeg(const std::vector<Eigen::Vector3f>& normals,
                          const Eigen::Matrix3d& rotation, double fallback_deg);

}  // namespace scan2bim::stages::internal
