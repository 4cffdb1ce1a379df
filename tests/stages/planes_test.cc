// Noise-aware plane membership: simulated Kinect v1 sweeps read without
// sensor origins (so nothing tells the pipeline it is a depth camera) keep
// their far, noisy wall parts; laser scans are unchanged.
#include <gtest/gtest.h>

#include <algorithm>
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
