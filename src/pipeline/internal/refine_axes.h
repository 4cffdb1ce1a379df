// refine-openings' coarse search, first part: the wall frame of a dense
// cloud (its wall normal, up and face offset) from its own normals.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "scan2bim/core/point_cloud.h"
#include "scan2bim/pipeline/refine_openings.h"

namespace scan2bim::pipeline::internal {

// Depth within this of the wall face is the face (|q| < kFaceTolM); relief
// is beyond it (reveals, frames).
constexpr double kFaceTolM = 0.015;

// The dense cloud's own wall frame: w the wall normal (into the room), up
// in the wall plane, d the face's offset along w.
struct WallAxes {
  Eigen::Vector3d w, up, u;  // u = up x w, so that u x up = w as in LocalFrame
  double d = 0;
  Eigen::Vector3d Local(const Eigen::Vector3d& p) const {
    return {u.dot(p), up.dot(p), w.dot(p) - d};
  }
};

struct Oriented {
  std::vector<Eigen::Vector3d> p, n;
};

// The dense cloud's points and normals on a 1 cm voxel grid.
Oriented Normals(const PointCloud& dense);

// Wall-plane candidates: the dominant near-horizontal normal direction and
// the second one across it (a reveal seen more than the wall face).
std::vector<Eigen::Vector3d> WallCandidates(const Oriented& c, const RefineOptions& o);

// Completes a wall normal into WallAxes: its sign (towards the sensors, else
// so that the relief lies behind the face, as reveals and frames do), the
// in-plane rotation from the relief normals (a 4-fold circular mean, the
// branch nearest the given up) and the face offset (the densest depth).
bool MakeAxes(const Oriented& c, const PointCloud& dense, Eigen::Vector3d w, WallAxes* a);

}  // namespace scan2bim::pipeline::internal
