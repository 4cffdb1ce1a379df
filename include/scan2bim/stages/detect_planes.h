// Stage "planes": region growing, refit, coplanar merge.
#pragma once

#include <vector>

#include "scan2bim/core/building_model.h"
#include "scan2bim/stages/working_cloud.h"

namespace scan2bim {

struct PlaneOptions {
  double max_distance_m = 0.03;   // point-to-plane distance while growing
  double max_angle_deg = 15.0;    // normal deviation while growing
  int min_points = 60;            // smallest region kept
  double merge_angle_deg = 5.0;   // coplanar merge: normals within this angle
  double merge_distance_m = 0.05; // coplanar merge: offsets within this distance
  double merge_gap_m = 2.0;       // coplanar merge: in-plane gap up to this (doorways up to door_max_width_m)
  // Depth noise and quantisation per squared metre of range, widening the
  // distance thresholds far from the sensor; < 0 = auto: 0.003 for organized
  // depth-camera frames (Kinect v1 disparity steps), 0 for laser scans.
  double range_noise_per_m2 = -1.0;
  // Noise-aware membership: each plane's robust residual sigma (MAD over
  // in-plane tiles, far parts of depth-camera planes are noisier) decides which
  // of the points left over by region growing take its label (Plane::band),
  // and which nearly coplanar planes are one surface (Kinect disparity steps).
  // No sensor model is needed: a laser plane's sigma stays at millimetres.
  double label_k_sigma = 3.0;         // a point within this many sigmas belongs (0 = off)
  double noise_tile_m = 0.5;          // in-plane tile of the sigma estimate
  double noise_min_sigma_m = 0.002;   // floor of a tile's sigma
  double noise_max_sigma_m = 0.04;    // cap of a tile's sigma
  double noise_max_angle_deg = 60.0;  // cap of the noise-loosened normal deviation
  double merge_k_sigma = 2.0;         // coplanar merge: offsets within this many sigmas
  double merge_band_share = 0.9;      // a plane this much inside a larger one's band merges
  double merge_band_angle_deg = 30.0; // ... when their normals are within this angle
  template <class V>
  void Visit(V& v) {
    v("plane_max_distance_m", max_distance_m, "region growing: max point-to-plane distance");
    v("plane_max_angle_deg", max_angle_deg, "region growing: max normal deviation (degrees)");
    v("plane_min_points", min_points, "smallest plane kept (points)");
    v("merge_angle_deg", merge_angle_deg, "merge coplanar planes: max normal angle (degrees)");
    v("merge_distance_m", merge_distance_m, "merge coplanar planes: max offset difference");
    v("merge_gap_m", merge_gap_m,
      "merge coplanar planes: max in-plane gap (metres; bridges doorways as wide as doors may be)");
    v("range_noise_per_m2", range_noise_per_m2,
      "distance thresholds grow by this times range^2 (m per m^2); <0 auto (0.003 for "
      "depth cameras, 0 for laser scans)");
    v("label_k_sigma", label_k_sigma,
      "a point left over by region growing joins the plane within this many of the plane's "
      "robust residual sigmas (0 disables it)");
    v("noise_tile_m", noise_tile_m,
      "in-plane tile over which a plane's residual sigma is estimated (metres)");
    v("noise_min_sigma_m", noise_min_sigma_m, "floor of a plane tile's residual sigma (metres)");
    v("noise_max_sigma_m", noise_max_sigma_m, "cap of a plane tile's residual sigma (metres)");
    v("noise_max_angle_deg", noise_max_angle_deg,
      "cap of the normal deviation allowed to noisy points, which grows with the sigma "
      "(degrees)");
    v("merge_k_sigma", merge_k_sigma,
      "merge coplanar planes whose offsets differ by up to this many residual sigmas (0 keeps "
      "merge_distance_m only)");
    v("merge_band_share", merge_band_share,
      "merge a plane into a larger one when this share of its points lies within merge_k_sigma "
      "of the larger one");
    v("merge_band_angle_deg", merge_band_angle_deg,
      "... and their normals are within this angle (degrees)");
  }
  void Check() const;
};

std::vector<Plane> DetectPlanes(const WorkingCloud& cloud, const PlaneOptions& options);

}  // namespace scan2bim
