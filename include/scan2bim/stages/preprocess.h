// Stage "preprocess": voxel grid, statistical outlier removal, oriented normals.
#pragma once

#include "scan2bim/core/frame.h"
#include "scan2bim/core/option_range.h"
#include "scan2bim/core/point_cloud.h"
#include "scan2bim/stages/viewpoints.h"
#include "scan2bim/stages/working_cloud.h"

namespace scan2bim {

struct PreprocessOptions {
  double voxel_size_m = 0.02;
  int outlier_k = 12;
  double outlier_std_ratio = 3.0;
  int normal_k = 16;
  // A curved normal estimate whose neighbours were seen from other sensors
  // (a thin wall's far face in a sparse scan) is refit over its own sensor's.
  double refit_min_curvature = 0.05;
  double refit_max_ratio = 0.5;
  ViewpointOptions viewpoints;  // stand-in sensor origins for clouds without any
  template <class V>
  void Visit(V& v) {
    v("voxel_size_m", voxel_size_m, Gt(0).Lt(1),
      "voxel grid cell size; 2 cm keeps 1-3 cm detail (metres)");
    v("outlier_k", outlier_k, Ge(0), "neighbours for statistical outlier removal (0 disables it)");
    v("outlier_std_ratio", outlier_std_ratio, Gt(0),
      "outlier threshold: mean + ratio * std of the mean neighbour distance");
    v("normal_k", normal_k, Ge(3), "neighbours per normal estimate");
    v("refit_min_curvature", refit_min_curvature, Ge(0).Le(1. / 3),
      "refit a normal this curved over the neighbours its own sensor saw (0 disables it)");
    v("refit_max_ratio", refit_max_ratio, Gt(0).Le(1),
      "keep the refit normal when its surface variation is at most this share of the first");
    viewpoints.Visit(v);
  }
  void Check() const;
};

// `cloud` is the raw input; `frame` maps it to working coordinates.
WorkingCloud Preprocess(const PointCloud& cloud, const Frame& frame,
                        const PreprocessOptions& options);

}  // namespace scan2bim
