// Stage "frame": units, up axis and Manhattan directions of a raw cloud.
#pragma once

#include <string>

#include "scan2bim/core/frame.h"
#include "scan2bim/core/option_range.h"
#include "scan2bim/core/point_cloud.h"

namespace scan2bim {

struct FrameOptions {
  std::string up = "auto";
  std::string units = "auto";
  int sample_points = 200000;
  int normal_k = 16;
  double axis_tolerance_deg = 15.0;
  template <class V>
  void Visit(V& v) {
    v("up", up, OneOf({"auto", "x", "y", "z", "-x", "-y", "-z"}),
      "up axis: auto, x, y, z, -x, -y, -z (Kinect camera frames are -y)");
    v("units", units, OneOf({"auto", "m", "cm", "mm"}), "input units: auto, m, cm, mm");
    v("frame_sample_points", sample_points, Ge(1000), "points sampled to detect units and axes");
    v("frame_normal_k", normal_k, Ge(3), "neighbours per normal when detecting axes");
    v("axis_tolerance_deg", axis_tolerance_deg,
      "a dominant direction within this angle of a file axis snaps to it");
  }
  void Check() const;
};

struct FrameResult {
  Frame frame;
  double median_spacing = 0.0;  // median nearest-neighbour distance, file units
  std::string up_reason;        // how the up axis was decided
  std::string units_reason;
};

// `thinning`: each point of `cloud` stands for that many input points (cloud
// is every thinning-th point of a bigger one, as split's streaming sample):
// the spacing that decides the units is scaled back to the full density.
FrameResult DetectFrame(const PointCloud& cloud, const FrameOptions& options,
                        size_t thinning = 1);

}  // namespace scan2bim
