#include "scan2bim/sim/kinect_frames.h"

#include <cmath>
#include <random>

#include "internal/raycast.h"
#include "internal/scene_mesh.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/math.h"

namespace scan2bim::sim {

std::vector<KinectFrame> SimulateKinectFrames(const Scene& scene, const SimulateOptions& o,
                                              int station) {
  o.Check();
  if (station < 0 || station >= static_cast<int>(scene.stations.size()))
    throw Error("simulate", "", "no station " + std::to_string(station) + " in the scene");
  const internal::SceneModel model = internal::BuildSceneModel(scene);
  const internal::RayCaster caster(model.triangles);
  const SceneStation& st = scene.stations[station];
  std::vector<double> pans = st.kinect_pan_deg, tilts = st.kinect_tilt_deg;
  if (pans.empty())
    for (int k = 0; k < 7; ++k) pans.push_back(360.0 * k / 7);
  if (tilts.empty())
    for (int k = -30; k <= 30; k += 10) tilts.push_back(k);
  using K = KinectIntrinsicsSim;
  std::mt19937_64 rng(o.seed * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(station));
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<KinectFrame> frames;
  for (double pan : pans)
    for (double tilt : tilts) {
      // Same geometry as the simulator's Kinect: camera kinect_tilt_axis_m
      // above the tilt axis, pan about the vertical through the station.
      const double psi = (st.yaw_deg + pan) * kDeg, th = tilt * kDeg;
      const Eigen::Vector3d fh(std::cos(psi), std::sin(psi), 0),
          right(std::sin(psi), -std::cos(psi), 0), up(0, 0, 1);
      const Eigen::Vector3d fwd = std::cos(th) * fh + std::sin(th) * up;
      const Eigen::Vector3d cam_up = -std::sin(th) * fh + std::cos(th) * up;
      const double L = o.kinect_tilt_axis_m;
      const Eigen::Vector3d origin = st.position - L * up + L * cam_up;
      KinectFrame f;
      f.pan_deg = pan;
      f.tilt_deg = tilt;
      Eigen::Matrix3d R;
      R.col(0) = right;
      R.col(1) = -cam_up;
      R.col(2) = fwd;
      f.camera_to_scene.topLeftCorner<3, 3>() = R;
      f.camera_to_scene.topRightCorner<3, 1>() = origin;
      f.depth_mm.assign(K::kWidth * K::kHeight, 0);
      for (int y = 0; y < K::kHeight; y += o.kinect_pixel_stride)
        for (int x = 0; x < K::kWidth; x += o.kinect_pixel_stride) {
          const double u = (x - K::kCx) / K::kF, v = (y - K::kCy) / K::kF;
          const Eigen::Vector3d dir = (fwd + u * right - v * cam_up).normalized();
          const double cosang = dir.dot(fwd);
          internal::RayHit hit;
          if (!caster.Cast(origin, dir, o.kinect_max_range_m / cosang + 1e-6, &hit)) continue;
          const double z = hit.t * cosang;
          if (z < o.kinect_min_range_m || z > o.kinect_max_range_m) continue;
          const double zn = z + o.kinect_noise_coeff * z * z * gauss(rng);
          f.depth_mm[y * K::kWidth + x] =
              static_cast<uint16_t>(std::min(65535.0, std::max(1.0, std::round(zn * 1000))));
          f.cloud.points.emplace_back(static_cast<float>(u * zn), static_cast<float>(v * zn),
                                      static_cast<float>(zn));
        }
      f.cloud.sensor_origins.push_back(Eigen::Vector3f::Zero());
      f.cloud.format = "simulated";
      f.cloud.fields = {"x", "y", "z"};
      frames.push_back(std::move(f));
    }
  return frames;
}

}  // namespace scan2bim::sim
