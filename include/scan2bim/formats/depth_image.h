// 16-bit depth images (PNG, PGM, TIFF; millimetres) and their conversion to
// point clouds with pinhole intrinsics.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "scan2bim/core/option_range.h"
#include "scan2bim/core/point_cloud.h"

namespace scan2bim {

// Kinect v1 depth camera defaults (Burrus calibration); pixels, metres.
struct DepthIntrinsics {
  double fx_px = 594.2, fy_px = 594.2, cx_px = 339.3, cy_px = 242.7;
  double depth_scale_m = 0.001;
  double min_depth_m = 0.3, max_depth_m = 10.0;
  template <class V>
  void Visit(V& v) {
    v("capture_fx_px", fx_px, Gt(0), "depth camera focal length x (pixels)");
    v("capture_fy_px", fy_px, Gt(0), "depth camera focal length y (pixels)");
    v("capture_cx_px", cx_px, "depth camera principal point x (pixels)");
    v("capture_cy_px", cy_px, "depth camera principal point y (pixels)");
    v("capture_depth_scale_m", depth_scale_m, Gt(0),
      "metres per depth image unit (0.001: millimetres)");
    v("capture_min_depth_m", min_depth_m, "nearer depths are dropped (metres)");
    v("capture_max_depth_m", max_depth_m, "farther depths are dropped (metres)");
  }
  void Check() const;
};

// Reads {"fx": .., "fy": .., "cx": .., "cy": .., "depth_scale_m": ..} (the
// capture_* option names are accepted too); missing keys keep their value.
void ReadIntrinsicsJson(const std::string& path, DepthIntrinsics* k);

struct DepthImage {
  int width = 0, height = 0;
  std::vector<uint16_t> data;  // row-major, 0 = no depth
  uint16_t at(int x, int y) const { return data[static_cast<size_t>(y) * width + x]; }
};

// 16-bit greyscale PNG, binary PGM (P5, maxval > 255, big-endian as the
// format says) or TIFF (16-bit unsigned, or 32-bit float metres converted to
// mm). Throws Error("read", path, ...).
DepthImage ReadDepthImage(const std::string& path);
// 16-bit greyscale PNG. Atomic; throws Error("write", path, ...).
void WriteDepthPng(const std::string& path, const DepthImage& image);
// Binary PGM; little_endian writes the byte order of fakenect recordings.
void WriteDepthPgm(const std::string& path, const DepthImage& image, bool little_endian = false);

// Valid pixels in the optical frame (x right, y down, z forward), metres, in
// pixel order; sensor origin (0, 0, 0).
PointCloud DepthToCloud(const DepthImage& image, const DepthIntrinsics& k);

}  // namespace scan2bim
