// The virtual scanner: ray casts TLS or Kinect v1 scans of a Scene and
// labels every point with ground truth.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "scan2bim/core/option_range.h"
#include "scan2bim/core/point_cloud.h"
#include "scan2bim/sim/scene.h"

namespace scan2bim::sim {

struct SimulateOptions {
  std::string sensor = "tls";
  uint64_t seed = 1;
  double tls_step_deg = 0.25;
  double tls_max_range_m = 30.0;
  double tls_noise_m = 0.003;
  double kinect_min_range_m = 0.5;
  double kinect_max_range_m = 4.5;
  double kinect_noise_coeff = 0.0015;
  int kinect_pixel_stride = 2;
  double tls_min_elevation_deg = -85.0;
  double tls_max_elevation_deg = 85.0;
  double kinect_tilt_axis_m = 0.03;
  // Kinect v2 (sensor "kinect2", time of flight, 512x424, 70.6x60 deg, range
  // kinect_min/max_range_m): depth sigma = base + per_m2 * z^2 (about 1.4 mm
  // at 1 m, 3.6 mm at 4 m); one frame per pan x tilt (default one, 0/0), no
  // tilt-axis offset (handheld or tripod close-range captures).
  double kinect2_noise_base_m = 0.0012;
  double kinect2_noise_per_m2 = 0.00015;
  int kinect2_pixel_stride = 1;
  int sim_threads = 2;
  // A capture whose pose is not known exactly (a handheld close-range
  // camera): the written cloud is moved by a seeded rigid motion of this
  // size about its first station, recorded as the truth's "pose_error".
  double pose_error_m = 0.0;
  double pose_error_deg = 0.0;
  // Scene selection (applied before scanning; the truth follows it).
  std::string storey;
  std::string stations;
  int max_stations = 0;
  std::string door_state;
  template <class V>
  void Visit(V& v) {
    v("sensor", sensor, OneOf({"tls", "kinect", "kinect2"}),
      "simulated sensor: tls, kinect (v1 sweep) or kinect2 (close range)");
    v("seed", seed, "random seed for noise");
    v("tls_step_deg", tls_step_deg, Ge(0.01).Le(45), "TLS angular step (degrees)");
    v("tls_max_range_m", tls_max_range_m, Gt(0), "TLS maximum range (metres)");
    v("tls_noise_m", tls_noise_m, Ge(0), "TLS range noise sigma (metres)");
    v("kinect_min_range_m", kinect_min_range_m, Ge(0), "Kinect minimum range (metres)");
    v("kinect_max_range_m", kinect_max_range_m, Gt(0), "Kinect maximum range (metres)");
    v("kinect_noise_coeff", kinect_noise_coeff, Ge(0),
      "Kinect depth sigma per squared metre (depth sigma = coeff * z^2)");
    v("kinect_pixel_stride", kinect_pixel_stride, Ge(1).Le(64),
      "use every n-th Kinect pixel (1 = full 640x480)");
    v("tls_min_elevation_deg", tls_min_elevation_deg, Ge(-90).Le(90),
      "TLS lowest elevation (degrees)");
    v("tls_max_elevation_deg", tls_max_elevation_deg, Ge(-90).Le(90),
      "TLS highest elevation (degrees)");
    v("kinect_tilt_axis_m", kinect_tilt_axis_m, Ge(0).Lt(1),
      "Kinect camera centre above its tilt axis; paper 000 eqs. 1-3 (metres)");
    v("kinect2_noise_base_m", kinect2_noise_base_m, Ge(0),
      "Kinect v2 depth sigma at zero range (metres)");
    v("kinect2_noise_per_m2", kinect2_noise_per_m2, Ge(0),
      "Kinect v2 depth sigma growth per squared metre");
    v("kinect2_pixel_stride", kinect2_pixel_stride, Ge(1).Le(64),
      "use every n-th Kinect v2 pixel (1 = 512x424)");
    v("pose_error_m", pose_error_m, Ge(0),
      "move the written cloud by a seeded random shift of this length (metres)");
    v("pose_error_deg", pose_error_deg, Ge(0).Le(180),
      "... and a seeded random rotation of this angle about its first station (degrees)");
    v("sim_threads", sim_threads, Ge(1).Le(256),
      "ray-casting threads (results do not depend on it)");
    v("storey", storey, "mesh scenes: scan only this storey (name or index; empty = all)");
    v("stations", stations, "keep only these stations (comma-separated indices; empty = all)");
    v("max_stations", max_stations, Ge(0),
      "keep at most this many stations, evenly spread (0 = all)");
    v("door_state", door_state, OneOf({"", "open", "closed", "mixed"}),
      "override door states: open, closed or mixed (seeded; empty = the scene's own)");
  }
  void Check() const;
};

struct SimulateResult {
  // Points in scene coordinates (metres, z up) with int fields "class",
  // "element", "room", "station"; sensor_origins = stations, origin_index set.
  PointCloud cloud;
  // Ground truth: {"scene", "units", "up", "elements": [...]} (see samples/README.md).
  nlohmann::json truth;
};

SimulateResult Simulate(const Scene& scene, const SimulateOptions& options);

// Ground truth of the scene alone (no scan), same "elements" as Simulate.
nlohmann::json SceneTruth(const Scene& scene);

}  // namespace scan2bim::sim
