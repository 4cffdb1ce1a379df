// The dominant surface directions of a cloud: the frame stage's candidates
// for the up axis and the Manhattan axes, from PCA normals of a sample.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace scan2bim::stages::internal {

// A dominant normal direction and how many votes lie within 10 degrees of it.
struct Direction {
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  size_t support = 0;
};

// The dominant direction, the dominant one perpendicular to it and their
// cross product, each with its support among the votes.
struct Directions {
  Direction d[3];
  bool manhattan = false;  // the second direction is well supported
};

// The normals that vote for directions: only flat neighbourhoods (all when
// too few are flat), thinned to a fixed number of votes.
std::vector<Eigen::Vector3f> DirectionVotes(const std::vector<Eigen::Vector3f>& normals,
                                            const std::vector<float>& curvature);

Directions DominantDirections(const std::vector<Eigen::Vector3f>& votes);

// The supported direction nearest ref (signed like it) if within acos(min_cos), else ref.
Eigen::Vector3d NearestDominant(const Direction dirs[3], const Eigen::Vector3d& ref,
                                double min_cos);

}  // namespace scan2bim::stages::internal
