// Stage "planes": region growing, refit, coplanar merge.
#pragma once

#include <vector>

#include "scan2bim/core/building_model.h"
#include "scan2bim/core/option_range.h"
#include "scan2bim/stages/working_cloud.h"

namespace scan2bim {

struct PlaneOptions {
  double max_distance_m = 0.03;
  double max_angle_deg = 15.0;
  int min_points = 60;
  double merge_angle_deg = 5.0;
  double merge_distance_m = 0.05;
  double merge_gap_m = 2.0;
  // Depth noise and quantisation per squared metre of range, widening the
  // distance thresholds far from the sensor; < 0 = auto: 0.003 for organized
  // depth-camera frames (Kinect v1 disparity steps), 0 for laser scans.
  double range_noise_per_m2 = -1.0;
  // Noise-aware membership: each plane's robust residual sigma (MAD over
  // in-plane tiles, far parts of depth-camera planes are noisier) decides which
  // of the points left over by region growing take its label (Plane::band),
  // and which nearly coplanar planes are one surface (Kinect disparity steps).
  // No sensor model is needed: a laser plane's sigma stays at millimetres.
  double label_k_sigma = 3.0;
  double noise_tile_m = 0.5;
  double noise_min_sigma_m = 0.002;
  double noise_max_sigma_m = 0.04;
  double noise_max_angle_deg = 60.0;
  double merge_k_sigma = 2.0;
  double merge_band_share = 0.9;
  double merge_band_angle_deg = 30.0;
  template <class V>
  void Visit(V& v) {
    v("plane_max_distance_m", max_distance_m, Gt(0), "region growing: max point-to-plane distance");
    v("plane_max_angle_deg", max_angle_deg, Gt(0).Le(90),
      "region growing: max normal deviation (degrees)");
    v("plane_min_points", min_points, Ge(3), "smallest plane kept (points)");
    v("merge_angle_deg", merge_angle_deg, Ge(0),
      "merge coplanar planes: max normal angle (degrees)");
    v("merge_distance_m", merge_distance_m, Ge(0), "merge coplanar planes: max offset difference");
    v("merge_gap_m", merge_gap_m, Ge(0),
      "merge coplanar planes: max in-plane gap, bridging doorways (metres)");
    v("range_noise_per_m2", range_noise_per_m2,
      "distance thresholds grow by this times range^2 (m per m^2); <0 auto (0.003 for "
      "depth cameras, 0 for laser scans)");
    v("label_k_sigma", label_k_sigma, Ge(0),
      "a point left over by region growing joins the plane within this many of the plane's "
      "robust residual sigmas (0 disables it)");
    v("noise_tile_m", noise_tile_m, Gt(0),
      "in-plane tile over which a plane's residual sigma is estimated (metres)");
    v("noise_min_sigma_m", noise_min_sigma_m, Gt(0),
      "floor of a plane tile's residual sigma (metres)");
    v("noise_max_sigma_m", noise_max_sigma_m, Gt(0),
      "cap of a plane tile's residual sigma (metres)");
    v("noise_max_angle_deg", noise_max_angle_deg, Gt(0).Lt(90),
      "cap of the normal deviation allowed to noisy points, which grows with the sigma "
      "(degrees)");
    v("merge_k_sigma", merge_k_sigma, Ge(0),
      "merge coplanar planes whose offsets differ by up to this many residual sigmas (0 keeps "
      "merge_distance_m only)");
    v("merge_band_share", merge_band_share, Gt(0).Le(1),
      "merge a plane into a larger one when this share of its points lies within merge_k_sigma "
      "of the larger one");
    v("merge_band_angle_deg", merge_band_angle_deg, Ge(0).Lt(90),
      "... and their normals are within this angle (degrees)");
  }
  void Check() const;
};

std::vector<Plane> DetectPlanes(const WorkingCloud& cloud, const PlaneOptions& options);

}  // namespace scan2bim
