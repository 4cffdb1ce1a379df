// Which points can touch one wall's raster, found without visiting them all:
// a grid of the points (those near the face) and, per sensor origin, the
// points it sees binned by direction (those whose ray crosses the face).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "scan2bim/core/building_model.h"
#include "scan2bim/stages/working_cloud.h"

namespace scan2bim::stages::internal {

// The face area of a wall's raster: u = t . xy in [u0, u1], z in [v0, v1],
// on the plane (t: the horizontal tangent, n the horizontal normal).
struct FaceRect {
  Eigen::Vector2d n, t;
  double u0, u1, v0, v1;
};

// Built once per openings run; queries are const (one per wall and thread).
// Candidates are a superset of the points that touch the raster, in the
// order the full pass visits them, so the raster does not change.
class RasterPointIndex {
 public:
  explicit RasterPointIndex(const WorkingCloud& cloud);
  // Points within depth_m of plane w over the face area, and points whose ray
  // from their own origin crosses it (origins nearer the plane than
  // min_origin_m are left out: their points count for nothing), ascending.
  void OwnCandidates(const Plane& w, const FaceRect& f, double depth_m, double min_origin_m,
                     std::vector<int32_t>* points) const;
  // Slots k of cloud.views (other views than a point's first) whose ray
  // crosses the face area, ascending.
  void ViewCandidates(const Plane& w, const FaceRect& f, double min_origin_m,
                      std::vector<uint32_t>* slots) const;
  // The largest squared distance of a point to its own origin (0 without).
  double max_range2() const { return max_range2_; }

 private:
  struct Bins {  // entries by key (grid cell, or origin and direction bin), CSR
    std::vector<uint32_t> first;
    std::vector<uint32_t> entries;
  };
  static int Bin(const Eigen::Vector3d& d);
  template <class Emit>
  void ConeBins(const Plane& w, const FaceRect& f, size_t origin, Emit emit) const;
  void NearFace(const Plane& w, const FaceRect& f, double depth_m,
                std::vector<int32_t>* points) const;
  const WorkingCloud& cloud_;
  // The grid: cells of cell_m from lo_, dims_[0] * dims_[1] * dims_[2].
  Eigen::Vector3d lo_ = Eigen::Vector3d::Zero();
  double cell_m_ = 1;
  int dims_[3] = {0, 0, 0};
  Bins grid_;              // point indices by cell
  Bins own_;               // point indices by their own origin's direction bin
  Bins views_;             // view slots k by origin and direction bin
  bool rays_all_ = false;  // too many origins to bin: every ray is a candidate
  double max_range2_ = 0;
};

}  // namespace scan2bim::stages::internal
