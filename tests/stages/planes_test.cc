// Noise-aware plane membership: simulated Kinect v1 sweeps read without
// sensor origins (so nothing tells the pipeline it is a depth camera) keep
// their far, noisy wall parts; laser scans are unchanged.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "kinect_test_util.h"
#include "scan2bim/core/error.h"

namespace scan2bim {
namespace {

using testing::Bare;
using testing::ClassIoU;
using testing::KinectSweeps;
using testing::Sample;
using testing::StageIoU;
using testing::Station;

void Print(const char* what, const ClassIoU& r) {
  std::printf("%-34s floor %.3f ceiling %.3f wall %.3f (%zu wall planes)\n", what, r.floor,
              r.ceiling, r.wall, r.walls);
}

// The planes stage before the per-plane scales: fixed tolerances only.
PlaneOptions FixedTolerance() {
  PlaneOptions o;
  o.label_k_sigma = 0;
  o.merge_k_sigma = 0;
  return o;
}

TEST(Planes, KinectRoomWithoutOrigins) {
  const PointCloud c = Bare(KinectSweeps(Sample("room"), 3), 37, {3, -2, 1});
  const ClassIoU now = StageIoU(c), before = StageIoU(c, FixedTolerance());
  Print("room, kinect, no origins", now);
  Print("  fixed tolerance", before);
  EXPECT_GE(now.wall, 0.9);
  EXPECT_GE(now.floor, 0.9);
  EXPECT_GE(now.ceiling, 0.9);
  EXPECT_EQ(now.walls, 4u);
  EXPECT_GT(now.wall, before.wall + 0.03);
}

// Every room of the apartment on its own (one station sweeps one room), each
// turned and shifted differently, and the whole apartment.
TEST(Planes, KinectApartmentRoomsWithoutOrigins) {
  const PointCloud all = KinectSweeps(Sample("apartment"), 4, 8);
  for (int station = -1; station < 5; ++station) {
    const double yaw = 71.0 * (station + 1);
    const PointCloud c = Bare(Station(all, station), yaw, {1.0 * station, -2, 0.5});
    const ClassIoU r = StageIoU(c);
    Print(("apartment station " + std::to_string(station)).c_str(), r);
    EXPECT_GE(r.wall, 0.9) << station;
    EXPECT_GE(r.ceiling, 0.9) << station;
    EXPECT_GE(r.floor, 0.85) << station;
  }
}

// Kinect v1 depth comes in disparity steps (4.5 cm at 4 m): without the
// noise scale, a far wall splits into parallel slices a step apart.
TEST(Planes, KinectDisparityStepsKeepOneWall) {
  PointCloud c = KinectSweeps(Sample("room"), 5);
  testing::QuantiseDisparity(0.0028, &c);
  c = Bare(c, -20, {0, 0, 0});
  const ClassIoU now = StageIoU(c), before = StageIoU(c, FixedTolerance());
  Print("room, kinect disparity steps", now);
  Print("  fixed tolerance", before);
  EXPECT_GE(now.wall, 0.9);
  EXPECT_EQ(now.walls, 4u);
  EXPECT_GT(now.wall, before.wall + 0.1);
}

// The sigma follows the sensor: millimetres for a laser scan, centimetres
// for the Kinect's far walls (sigma = 0.0015 z^2).
TEST(Planes, NoiseSigmaFollowsTheSensor) {
  const sim::Scene scene = Sample("room");
  auto wall_sigmas = [](const PointCloud& c) {
    const WorkingCloud wc = Preprocess(c, Frame(), PreprocessOptions());
    std::vector<Plane> planes = DetectPlanes(wc, PlaneOptions());
    ClassifyPlanes(wc, ClassifyOptions(), &planes);
    std::vector<double> s;
    for (const Plane& p : planes)
      if (p.cls == PointClass::kWall) s.push_back(p.noise_sigma_m);
    std::sort(s.begin(), s.end());
    return s;
  };
  sim::SimulateOptions tls;
  tls.tls_step_deg = 0.5;
  tls.tls_noise_m = 0.003;
  const std::vector<double> laser = wall_sigmas(sim::Simulate(scene, tls).cloud);
  const std::vector<double> kinect = wall_sigmas(Bare(KinectSweeps(scene, 6), 0, {0, 0, 0}));
  ASSERT_GE(laser.size(), 4u);
  ASSERT_GE(kinect.size(), 4u);
  for (double s : laser) std::printf("laser wall sigma %.4f\n", s);
  for (double s : kinect) std::printf("kinect wall sigma %.4f\n", s);
  EXPECT_LT(laser.back(), 0.006);
  // The room's walls are 1.5-3.5 m from the station: sigma 0.3-1.8 cm.
  EXPECT_GT(kinect.back(), 0.01);
  EXPECT_LT(kinect.back(), 0.04);
  EXPECT_GT(kinect.back(), 2 * laser.back());
}

// A laser scan (sigma ~3 mm) labels the same with and without the scales.
TEST(Planes, LaserScanIsNotWorse) {
  sim::SimulateOptions tls;
  tls.tls_step_deg = 0.6;
  const PointCloud c = sim::Simulate(Sample("apartment"), tls).cloud;
  const ClassIoU now = StageIoU(c), before = StageIoU(c, FixedTolerance());
  Print("apartment, laser", now);
  Print("  fixed tolerance", before);
  EXPECT_GE(now.wall, before.wall - 0.002);
  EXPECT_GE(now.floor, before.floor - 0.002);
  EXPECT_GE(now.ceiling, before.ceiling - 0.002);
}

struct TrueSurface {
  const char* name;
  Eigen::Vector3d normal;    // towards the station
  double offset;             // normal . p on the surface
  Eigen::Vector3d min, max;  // where it is (to count the working points on it)
};

// A 6 x 4.5 x 2.8 m room with a window and a table, one laser station:
// exactly one plane per surface, normal within 0.2 deg, offset within 5 mm,
// holding nearly all of the surface's working points.
TEST(Planes, RoomSurfacesMatchTheTruth) {
  const sim::Scene scene = sim::SceneFromJson(nlohmann::json::parse(R"({
    "name": "planes", "wall_thickness_m": 0.2,
    "rooms": [{"name": "r", "polygon": [[0, 0], [6, 0], [6, 4.5], [0, 4.5]],
               "floor_z": 0.0, "ceiling_z": 2.8}],
    "windows": [{"at": [6.0, 2.0], "width_m": 1.4, "height_m": 1.2, "sill_m": 0.9}],
    "boxes": [{"name": "table", "min": [1.0, 3.0, 0.0], "max": [2.2, 3.8, 0.75]}],
    "stations": [{"position": [3.3, 2.0, 1.5]}]})"));
  sim::SimulateOptions tls;
  tls.tls_step_deg = 0.4;
  const PointCloud c = sim::Simulate(scene, tls).cloud;
  const WorkingCloud wc = Preprocess(c, Frame(), PreprocessOptions());
  const std::vector<Plane> planes = DetectPlanes(wc, PlaneOptions());
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                        z = Eigen::Vector3d::UnitZ();
  const TrueSurface truth[] = {
      {"floor", z, 0.0, {0, 0, 0}, {6, 4.5, 0}},
      {"ceiling", -z, -2.8, {0, 0, 2.8}, {6, 4.5, 2.8}},
      {"wall x=0", x, 0.0, {0, 0, 0}, {0, 4.5, 2.8}},
      {"wall x=6", -x, -6.0, {6, 0, 0}, {6, 4.5, 2.8}},
      {"wall y=0", y, 0.0, {0, 0, 0}, {6, 0, 2.8}},
      {"wall y=4.5", -y, -4.5, {0, 4.5, 0}, {6, 4.5, 2.8}},
      {"table top", z, 0.75, {1.0, 3.0, 0.75}, {2.2, 3.8, 0.75}},
  };
  const double cos_max = std::cos(0.2 * M_PI / 180);
  std::vector<int> claimed(planes.size(), 0);
  for (const TrueSurface& t : truth) {
    // Working points within 2 cm of the surface, 5 cm inside its edges.
    std::vector<uint8_t> on(wc.size(), 0);
    size_t on_count = 0;
    for (size_t i = 0; i < wc.size(); ++i) {
      const Eigen::Vector3d q = wc.points[i].cast<double>();
      const Eigen::Vector3d lo = t.min.array() + 0.05, hi = t.max.array() - 0.05;
      bool inside = true;
      for (int a = 0; a < 3; ++a)
        if (std::abs(t.normal[a]) < 0.5) inside = inside && q[a] > lo[a] && q[a] < hi[a];
      on[i] = inside && std::abs(t.normal.dot(q) - t.offset) < 0.02;
      on_count += on[i];
    }
    int found = 0;
    for (size_t k = 0; k < planes.size(); ++k) {
      const Plane& p = planes[k];
      if (p.normal.dot(t.normal) < cos_max || std::abs(p.offset - t.offset) > 0.005) continue;
      if ((p.centroid.array() < t.min.array() - 0.1).any() ||
          (p.centroid.array() > t.max.array() + 0.1).any())
        continue;
      ++found;
      ++claimed[k];
      size_t held = 0;
      for (const auto* list : {&p.inliers, &p.band})
        for (int32_t i : *list) held += on[i];
      const double angle = std::acos(std::min(1.0, p.normal.dot(t.normal))) * 180 / M_PI;
      std::printf(
          "%-10s plane %d: %.3f deg, offset off by %.1f mm, rms %.1f mm, holds %zu of the %zu "
          "points on it (%zu inliers)\n",
          t.name, p.id, angle, 1000 * (p.offset - t.offset), 1000 * p.rms_m, held, on_count,
          p.inliers.size());
      EXPECT_GT(held, on_count * 98 / 100) << t.name;
      EXPECT_LT(p.rms_m, 0.005) << t.name;
    }
    EXPECT_EQ(found, 1) << t.name;
  }
  // Everything else is small: window reveals, the table's sides.
  for (size_t k = 0; k < planes.size(); ++k) {
    if (!claimed[k]) {
      EXPECT_LT(planes[k].area_m2, 1.0) << planes[k].id;
    }
  }
  std::printf("%zu planes\n", planes.size());
}

TEST(Planes, OptionsCheck) {
  PlaneOptions o;
  o.label_k_sigma = -1;
  EXPECT_THROW(o.Check(), Error);
  o = PlaneOptions();
  o.noise_min_sigma_m = 0.05;  // above the cap
  EXPECT_THROW(o.Check(), Error);
  o = PlaneOptions();
  o.merge_band_share = 0;
  EXPECT_THROW(o.Check(), Error);
  EXPECT_NO_THROW(PlaneOptions().Check());
}

}  // namespace
}  // namespace scan2bim
