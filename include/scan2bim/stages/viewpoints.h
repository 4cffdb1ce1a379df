// Virtual viewpoints: sensor origins placed in the empty space of a cloud
// that carries none (merged LAS / XYZ / PLY exports), so that normal
// orientation, openings and rooms can reason about what was seen from where
// without the real stations. Part of the preprocess stage.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "scan2bim/core/option_range.h"

namespace scan2bim {

struct ViewpointOptions {
  bool virtual_viewpoints = true;
  double viewpoint_voxel_m = 0.1;
  double viewpoint_clearance_m = 0.45;
  double viewpoint_spacing_m = 0.5;
  double viewpoint_min_free_height_m = 1.6;
  double viewpoint_max_range_m = 25.0;
  int viewpoint_max_count = 200;
  int viewpoint_sample_points = 60000;
  double viewpoint_min_gain = 0.002;
  template <class V>
  void Visit(V& v) {
    v("virtual_viewpoints", virtual_viewpoints,
      "without sensor origins, place virtual viewpoints in the empty space (else MST orientation)");
    v("viewpoint_voxel_m", viewpoint_voxel_m, Gt(0.01).Le(1),
      "occupancy cell of the line-of-sight test (metres)");
    v("viewpoint_clearance_m", viewpoint_clearance_m, Ge(0),
      "a viewpoint has no point within this distance, per axis (metres)");
    v("viewpoint_spacing_m", viewpoint_spacing_m, Gt(0),
      "candidate viewpoint lattice step in plan (metres)");
    v("viewpoint_min_free_height_m", viewpoint_min_free_height_m, Ge(0),
      "candidates lie in a free vertical run at least this tall, between surfaces (metres)");
    v("viewpoint_max_range_m", viewpoint_max_range_m, Gt(0),
      "longest line of sight tested (metres)");
    v("viewpoint_max_count", viewpoint_max_count, Ge(1).Le(30000),
      "at most this many virtual viewpoints");
    v("viewpoint_sample_points", viewpoint_sample_points, Ge(100),
      "points sampled to decide what each viewpoint covers");
    v("viewpoint_min_gain", viewpoint_min_gain, Ge(0).Lt(1),
      "a further viewpoint must newly see at least this share of the sample");
  }
  void Check() const;
};

struct Viewpoints {
  std::vector<Eigen::Vector3f> positions;  // working frame
  // Per point: the nearest viewpoint with a free line of sight, -1 for none.
  std::vector<int32_t> of_point;
  // Every viewpoint (of the nearest few) that sees point i, nearest first:
  // views[view_offsets[i] .. view_offsets[i + 1]].
  std::vector<uint32_t> view_offsets;
  std::vector<int32_t> views;
  size_t unseen = 0;  // points no viewpoint sees
};

// Places viewpoints in free space (z up, metres) and assigns each point the
// nearest one that sees it. `normals` are unoriented PCA normals: they set
// how far a grazing ray may run through the point's own surface cells.
// With `thin_layers`, lines of sight also stop at a layer of points thinner
// than a cell in front of the target (a partition's near face): for clouds
// whose noise is well under the 2.5 cm layer gap (not depth cameras, whose
// noise at 3 m is as large). Deterministic.
Viewpoints PlaceViewpoints(const std::vector<Eigen::Vector3f>& points,
                           const std::vector<Eigen::Vector3f>& normals,
                           const ViewpointOptions& options, bool thin_layers = true);

}  // namespace scan2bim
