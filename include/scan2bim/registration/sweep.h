// Composing a Kinect tilt / pan sweep (paper 000 §2, eqs. 1-5) into the frame
// of the 0°/0° capture. Clouds are in the depth camera's optical frame: x
// right, y down, z forward (as PCL and OpenNI write Kinect frames).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "scan2bim/core/option_range.h"
#include "scan2bim/core/point_cloud.h"

namespace scan2bim {

struct SweepOptions {
  double tilt_axis_m = 0.03;
  double voxel_m = 0.0;
  template <class V>
  void Visit(V& v) {
    v("sweep_tilt_axis_m", tilt_axis_m, Ge(0).Lt(1),
      "camera centre above the Kinect tilt axis (paper 000 eqs. 1-3, metres)");
    v("sweep_voxel_m", voxel_m, Ge(0), "voxel resampling of the composed sweep, 0 = off (metres)");
  }
  void Check() const;
};

// Pose of the capture at (tilt, pan) in the 0°/0° camera frame: p_ref = T p_cam.
// Positive tilt looks up (motor angle), positive pan turns left, i.e.
// counter-clockwise seen from above; pan turns about the vertical axis
// through the 0° camera centre (eq. 5: no displacement).
Eigen::Matrix4d SweepPose(double tilt_deg, double pan_deg, double tilt_axis_m);

struct SweepCapture {
  std::string file;  // for messages
  double tilt_deg = 0, pan_deg = 0;
  PointCloud cloud;
};

// All captures in the 0°/0° frame, with int field "station" = capture index
// and one sensor origin per capture.
PointCloud ComposeSweep(const std::vector<SweepCapture>& captures, const SweepOptions& options);

struct SweepEntry {
  std::string file;
  double tilt_deg = 0, pan_deg = 0;
};
// A sweep list: JSON [{"file": F, "tilt_deg": T, "pan_deg": P}, ...] or text
// lines "FILE TILT_DEG [PAN_DEG]" ('#' comments). Relative paths are taken
// relative to the list's directory. Throws Error("sweep", path, ...).
std::vector<SweepEntry> ReadSweepList(const std::string& path);

}  // namespace scan2bim
