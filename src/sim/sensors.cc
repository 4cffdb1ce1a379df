// The virtual scanners: TLS spherical patterns and the Kinect v1 tilt / pan
// sweep of paper 000 (section 2), cast in parallel blocks with per-block
// random streams so that the output does not depend on the thread count.
#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <random>
#include <thread>

#include "internal/raycast.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/log.h"
#include "scan2bim/core/math.h"
#include "scan2bim/sim/simulate.h"
#include "internal/scene_mesh.h"
#include "internal/truth.h"

namespace scan2bim::sim {
namespace {

using Eigen::Vector3d;
using internal::LabelledTriangle;
using internal::RayCaster;
using internal::RayHit;

// Depth camera intrinsics (pixels).
struct Pinhole {
  int width, height;
  double fx, fy, cx, cy;
};
// Kinect v1 (640x480) and v2 (512x424, 70.6 x 60 degrees field of view).
constexpr Pinhole kKinect1{640, 480, 525.0, 525.0, 319.5, 239.5};
constexpr Pinhole kKinect2{512, 424, 365.5, 367.2, 255.5, 211.5};

uint64_t SplitMix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

struct Block {
  int station = 0;
  // TLS: azimuth columns [col0, col1). Kinect: one frame (pan, tilt).
  int col0 = 0, col1 = 0;
  double pan_deg = 0, tilt_deg = 0;
};

struct BlockResult {
  std::vector<Eigen::Vector3f> points;
  std::vector<int32_t> cls, element, room;
  size_t rays = 0;
};

class Scanner {
 public:
  Scanner(const Scene& scene, const SimulateOptions& o, const internal::SceneModel& model,
          const RayCaster& caster)
      : scene_(scene), o_(o), tris_(model.triangles), relabel_(model.relabel), caster_(caster) {
    n_az_ = std::max(1, static_cast<int>(std::lround(360.0 / o.tls_step_deg)));
    n_el_ = static_cast<int>(std::floor(
                (o.tls_max_elevation_deg - o.tls_min_elevation_deg) / o.tls_step_deg + 1e-9)) + 1;
  }

  std::vector<Block> Blocks() const {
    std::vector<Block> blocks;
    for (size_t s = 0; s < scene_.stations.size(); ++s) {
      const SceneStation& st = scene_.stations[s];
      if (o_.sensor == "tls") {
        const int per = 8;
        for (int c = 0; c < n_az_; c += per) {
          Block b;
          b.station = static_cast<int>(s);
          b.col0 = c;
          b.col1 = std::min(n_az_, c + per);
          blocks.push_back(b);
        }
      } else {
        std::vector<double> pans = st.kinect_pan_deg, tilts = st.kinect_tilt_deg;
        const bool v2 = o_.sensor == "kinect2";  // close range: one frame unless listed
        if (pans.empty() && v2) pans.push_back(0.0);
        if (tilts.empty() && v2) tilts.push_back(0.0);
        if (pans.empty())
          for (int k = 0; k < 7; ++k) pans.push_back(360.0 * k / 7);
        if (tilts.empty())
          for (int k = -30; k <= 30; k += 10) tilts.push_back(k);
        for (double p : pans)
          for (double t : tilts) {
            Block b;
            b.station = static_cast<int>(s);
            b.pan_deg = p;
            b.tilt_deg = t;
            blocks.push_back(b);
          }
      }
    }
    return blocks;
  }

  void Run(size_t block_index, const Block& b, BlockResult* out) const {
    std::mt19937_64 rng(SplitMix(SplitMix(o_.seed) ^ SplitMix(block_index + 0x51ED)));
    std::normal_distribution<double> gauss(0.0, 1.0);
    const SceneStation& st = scene_.stations[b.station];
    RayHit hit;
    // p: the noisy point; the labels come from the exact hit of ray (o, dir).
    auto keep = [&](const Vector3d& p, const Vector3d& o, const Vector3d& dir) {
      const LabelledTriangle& tri = tris_[hit.triangle];
      int32_t element = tri.element, room = tri.room;
      if (relabel_) relabel_(o + hit.t * dir, dir, tri, hit.triangle, &element, &room);
      out->points.push_back(p.cast<float>());
      out->cls.push_back(tri.cls);
      out->element.push_back(element);
      out->room.push_back(room);
    };
    if (o_.sensor == "tls") {
      const Vector3d origin = st.position;
      for (int c = b.col0; c < b.col1; ++c) {
        const double az = (st.yaw_deg + c * o_.tls_step_deg) * kDeg;
        const double ca = std::cos(az), sa = std::sin(az);
        for (int e = 0; e < n_el_; ++e) {
          const double el = (o_.tls_min_elevation_deg + e * o_.tls_step_deg) * kDeg;
          const Vector3d dir(std::cos(el) * ca, std::cos(el) * sa, std::sin(el));
          ++out->rays;
          if (!caster_.Cast(origin, dir, o_.tls_max_range_m, &hit)) continue;
          const double r = hit.t + o_.tls_noise_m * gauss(rng);
          keep(origin + r * dir, origin, dir);
        }
      }
      return;
    }
    // Kinect frame: heading psi, tilt theta; the camera sits kinect_tilt_axis_m
    // above the tilt axis and moves with it (paper 000 eqs. 1-4); pan about the
    // vertical axis has no displacement (eq. 5).
    const double psi = (st.yaw_deg + b.pan_deg) * kDeg, th = b.tilt_deg * kDeg;
    const Vector3d fh(std::cos(psi), std::sin(psi), 0), right(std::sin(psi), -std::cos(psi), 0),
        up(0, 0, 1);
    const Vector3d fwd = std::cos(th) * fh + std::sin(th) * up;
    const Vector3d cam_up = -std::sin(th) * fh + std::cos(th) * up;
    if (o_.sensor == "kinect2") {
      RunPinhole(kKinect2, o_.kinect2_pixel_stride, o_.kinect2_noise_base_m,
                 o_.kinect2_noise_per_m2, st.position, fwd, right, cam_up, keep, rng, gauss, hit,
                 out);
      return;
    }
    const double L = o_.kinect_tilt_axis_m;
    const Vector3d origin = st.position - L * up + L * cam_up;
    RunPinhole(kKinect1, o_.kinect_pixel_stride, 0.0, o_.kinect_noise_coeff, origin, fwd, right,
               cam_up, keep, rng, gauss, hit, out);
  }

 private:
  // One depth-camera frame: a pinhole image from `origin`, a range gate on
  // z and Gaussian depth noise of sigma base + per_m2 * z^2 (Kinect v1: 0 +
  // its disparity coefficient; v2, time of flight: nearly flat with range).
  template <class Keep, class Rng, class Gauss>
  void RunPinhole(const Pinhole& cam, int stride, double sigma_base_m, double sigma_per_m2,
                  const Vector3d& origin, const Vector3d& fwd, const Vector3d& right,
                  const Vector3d& cam_up, Keep& keep, Rng& rng, Gauss& gauss, RayHit& hit,
                  BlockResult* out) const {
    for (int y = 0; y < cam.height; y += stride)
      for (int x = 0; x < cam.width; x += stride) {
        Vector3d dir = fwd + ((x - cam.cx) / cam.fx) * right - ((y - cam.cy) / cam.fy) * cam_up;
        dir.normalize();
        ++out->rays;
        const double cosang = dir.dot(fwd);
        if (!caster_.Cast(origin, dir, o_.kinect_max_range_m / cosang + 1e-6, &hit)) continue;
        const double z = hit.t * cosang;
        if (z < o_.kinect_min_range_m || z > o_.kinect_max_range_m) continue;
        const double zn = z + (sigma_base_m + sigma_per_m2 * z * z) * gauss(rng);
        keep(origin + dir * (hit.t * zn / z), origin, dir);
      }
  }

  const Scene& scene_;
  const SimulateOptions& o_;
  const std::vector<LabelledTriangle>& tris_;
  const decltype(internal::SceneModel::relabel)& relabel_;
  const RayCaster& caster_;
  int n_az_ = 0, n_el_ = 0;
};

}  // namespace

namespace {

// The cloud (points, sensor origins) moved by a seeded rigid motion: a random
// axis and direction, the given angle about the first station and shift.
void ApplyPoseError(const SimulateOptions& o, SimulateResult* r) {
  std::mt19937_64 rng(o.seed ^ 0x5eed9e55ULL);
  std::normal_distribution<double> g(0.0, 1.0);
  auto unit = [&]() {
    Vector3d v(g(rng), g(rng), g(rng));
    return Vector3d(v.normalized());
  };
  const Vector3d axis = unit(), dir = unit();
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(o.pose_error_deg * 3.14159265358979323846 / 180, axis).toRotationMatrix();
  Vector3d c = Vector3d::Zero();
  if (!r->cloud.sensor_origins.empty()) c = r->cloud.sensor_origins[0].cast<double>();
  const Vector3d t = c - R * c + o.pose_error_m * dir;
  auto move = [&](Eigen::Vector3f& p) { p = (R * p.cast<double>() + t).cast<float>(); };
  for (auto& p : r->cloud.points) move(p);
  for (auto& p : r->cloud.sensor_origins) move(p);
  nlohmann::json T = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) T.push_back({R(i, 0), R(i, 1), R(i, 2), t[i]});
  T.push_back({0, 0, 0, 1});
  r->truth["pose_error"] = {{"transform", T}, {"shift_m", o.pose_error_m},
                            {"angle_deg", o.pose_error_deg}};
}

}  // namespace

SimulateResult Simulate(const Scene& full_scene, const SimulateOptions& options) {
  options.Check();
  const Scene scene = internal::SelectScene(full_scene, options);
  if (scene.stations.empty()) throw Error("simulate", "", "scene \"" + scene.name + "\" has no stations");
  internal::SceneModel model = internal::BuildSceneModel(scene);
  for (size_t s = 0; s < scene.stations.size(); ++s) {
    const Vector3d& p = scene.stations[s].position;
    if ((model.room_at ? model.room_at(p) : internal::RoomContaining(scene, p)) < 0)
      LogWarning("simulate: station " + std::to_string(s) + " is not inside any room");
  }

  Timer timer;
  RayCaster caster(model.triangles);
  const double build_s = timer.Seconds();
  Scanner scanner(scene, options, model, caster);
  const std::vector<Block> blocks = scanner.Blocks();
  std::vector<BlockResult> results(blocks.size());
  std::atomic<size_t> next{0};
  Timer cast_timer;
  auto worker = [&]() {
    for (size_t i = next++; i < blocks.size(); i = next++) scanner.Run(i, blocks[i], &results[i]);
  };
  const int nthreads = std::max(1, std::min<int>(options.sim_threads, static_cast<int>(blocks.size())));
  std::vector<std::thread> threads;
  for (int k = 1; k < nthreads; ++k) threads.emplace_back(worker);
  worker();
  for (auto& th : threads) th.join();
  const double cast_s = cast_timer.Seconds();

  SimulateResult result;
  PointCloud& cloud = result.cloud;
  size_t total = 0, rays = 0;
  for (const BlockResult& r : results) {
    total += r.points.size();
    rays += r.rays;
  }
  cloud.points.reserve(total);
  std::vector<int32_t> cls, element, room, station;
  cls.reserve(total);
  element.reserve(total);
  room.reserve(total);
  station.reserve(total);
  for (size_t i = 0; i < results.size(); ++i) {
    BlockResult& r = results[i];
    cloud.points.insert(cloud.points.end(), r.points.begin(), r.points.end());
    cls.insert(cls.end(), r.cls.begin(), r.cls.end());
    element.insert(element.end(), r.element.begin(), r.element.end());
    room.insert(room.end(), r.room.begin(), r.room.end());
    station.insert(station.end(), r.points.size(), blocks[i].station);
    r = BlockResult();
  }
  cloud.origin_index = station;
  cloud.int_fields["class"] = std::move(cls);
  cloud.int_fields["element"] = std::move(element);
  cloud.int_fields["room"] = std::move(room);
  cloud.int_fields["station"] = std::move(station);
  for (const SceneStation& s : scene.stations) cloud.sensor_origins.push_back(s.position.cast<float>());
  cloud.source_path = "simulated";
  cloud.format = "simulated";
  cloud.fields = {"x", "y", "z", "class", "element", "room", "station"};

  const double rate = cast_s > 0 ? rays / cast_s : 0.0;
  LogVerbose("simulate: " + std::to_string(model.triangles.size()) + " triangles, tree built in " +
             std::to_string(build_s) + " s; " + std::to_string(rays) + " rays in " +
             std::to_string(cast_s) + " s (" + std::to_string(static_cast<long long>(rate)) +
             " rays/s on " + std::to_string(nthreads) + " threads), " + std::to_string(total) +
             " points");
  result.truth = internal::MakeTruth(scene, model);
  if (options.pose_error_m > 0 || options.pose_error_deg > 0) ApplyPoseError(options, &result);
  return result;
}

}  // namespace scan2bim::sim
