// The up axis of clouds without sensor origins: simulated Kinect v1 room
// sweeps and laser storeys in any orientation, furnished or bare.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "kinect_test_util.h"
#include "scan2bim/core/error.h"
#include "scan2bim/stages/detect_frame.h"

namespace scan2bim {
namespace {

using testing::Bare;
using testing::KinectSweeps;
using testing::Sample;
using testing::Station;

// The scene's z goes to each of these file directions.
const Eigen::Vector3d kUps[] = {Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ(),
                                Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitY()};

void ExpectUp(const PointCloud& scene_frame, const std::string& what) {
  for (const Eigen::Vector3d& up : kUps) {
    const PointCloud c = Bare(scene_frame, 23, {1, -3, 2}, up);
    const FrameResult r = DetectFrame(c, FrameOptions());
    std::printf("%-28s true up %+.0f %+.0f %+.0f: %s (%s)\n", what.c_str(), up.x(), up.y(), up.z(),
                r.frame.up_axis.c_str(), r.up_reason.c_str());
    EXPECT_GT(r.frame.up_in_file.dot(up), 0.99) << what << " " << up.transpose();
  }
}

TEST(Frame, KinectRoomSweeps) {
  ExpectUp(KinectSweeps(Sample("room"), 2, 8), "room");
  const PointCloud apt = KinectSweeps(Sample("apartment"), 3, 8);
  for (int s = 0; s < 5; ++s) ExpectUp(Station(apt, s), "apartment room " + std::to_string(s));
}

// Two storeys of a 4 m deep block are 6 m high: taller than deep, but only
// along z do the slabs stand a storey apart.
TEST(Frame, KinectTwoStoreys) {
  const PointCloud c = KinectSweeps(Sample("two_storey"), 4, 8);
  ExpectUp(c, "two storeys");
  for (int s = 0; s < 4; ++s) ExpectUp(Station(c, s), "two-storey room " + std::to_string(s));
}

// No furniture: the doorway (a wall gap from the floor to a lintel) gives
// the sign.
TEST(Frame, BareRoomByItsDoorway) {
  const sim::Scene bare = sim::SceneFromJson(nlohmann::json::parse(R"({
    "name": "bare", "wall_thickness_m": 0.2,
    "rooms": [{"name": "bare", "polygon": [[0, 0], [6, 0], [6, 4.5], [0, 4.5]],
               "floor_z": 0.0, "ceiling_z": 2.7}],
    "doors": [{"at": [1.2, 0.0], "width_m": 0.9, "height_m": 2.05, "state": "open"}],
    "windows": [{"at": [6.0, 2.2], "width_m": 1.4, "height_m": 1.4, "sill_m": 0.9},
                {"at": [3.0, 4.5], "width_m": 2.0, "height_m": 1.6, "sill_m": 0.8}],
    "stations": [{"position": [3.2, 2.0, 1.25], "yaw_deg": 20}]})"));
  ExpectUp(KinectSweeps(bare, 5, 6), "bare room");
}

// Downstand beams, pendant lamps as wide as a table and window and door
// heads all hang in the upper part of the room; one small table stands below.
TEST(Frame, BeamsAndLampsDoNotFlip) {
  const sim::Scene beams = sim::SceneFromJson(nlohmann::json::parse(R"({
    "name": "beams", "wall_thickness_m": 0.25,
    "rooms": [{"name": "beams", "polygon": [[0, 0], [7, 0], [7, 5], [0, 5]],
               "floor_z": 0.0, "ceiling_z": 3.0}],
    "doors": [{"at": [2.0, 0.0], "width_m": 1.0, "height_m": 2.2, "state": "open"},
              {"at": [7.0, 3.5], "width_m": 0.9, "height_m": 2.1, "state": "closed"}],
    "windows": [{"at": [3.5, 5.0], "width_m": 3.0, "height_m": 1.2, "sill_m": 1.2, "mullions": 2}],
    "boxes": [
      {"min": [2.3, 0.0, 2.55], "max": [2.6, 5.0, 3.0]}, {"min": [4.6, 0.0, 2.55], "max": [4.9, 5.0, 3.0]},
      {"min": [1.0, 1.5, 2.2], "max": [1.6, 2.1, 2.3]}, {"min": [3.3, 1.5, 2.2], "max": [3.9, 2.1, 2.3]},
      {"min": [5.6, 1.5, 2.2], "max": [6.2, 2.1, 2.3]}, {"min": [1.0, 3.2, 2.2], "max": [1.6, 3.8, 2.3]},
      {"min": [3.3, 3.2, 2.2], "max": [3.9, 3.8, 2.3]}, {"min": [5.6, 3.2, 2.2], "max": [6.2, 3.8, 2.3]},
      {"min": [5.5, 0.5, 0.0], "max": [6.0, 1.0, 0.5]}],
    "stations": [{"position": [3.4, 2.6, 1.4]}]})"));
  ExpectUp(KinectSweeps(beams, 5, 6), "beams and lamps");
}

// Laser storeys read without their stations (no scan pattern to go by).
TEST(Frame, LaserStoreysWithoutOrigins) {
  sim::SimulateOptions tls;
  tls.tls_step_deg = 0.6;
  ExpectUp(sim::Simulate(Sample("apartment"), tls).cloud, "laser apartment");
  ExpectUp(sim::Simulate(Sample("two_storey"), tls).cloud, "laser two storeys");
}

// The cloud moved by a rigid transform and scaled (file units per metre);
// sensor origins move with it or are dropped.
PointCloud Moved(PointCloud c, const Eigen::Matrix3d& r, const Eigen::Vector3d& shift, double scale,
                 bool keep_origins) {
  for (auto& p : c.points) p = (scale * (r * p.cast<double>() + shift)).cast<float>();
  for (auto& o : c.sensor_origins) o = (scale * (r * o.cast<double>() + shift)).cast<float>();
  if (!keep_origins) {
    c.sensor_origins.clear();
    c.origin_index.clear();
  }
  return c;
}

// Difference of two angles modulo 90 degrees, in [0, 45].
double Mod90Diff(double a, double b) {
  const double d = std::fmod(std::fabs(a - b), 90.0);
  return std::min(d, 90.0 - d);
}

struct FrameError {
  double up_deg = 0, manhattan_deg = 0;
};

// The detected frame against the truth: `r` maps the scene (z up, walls
// along x and y) into the file.
FrameError Compare(const FrameResult& fr, const Eigen::Matrix3d& r) {
  FrameError e;
  const Eigen::Vector3d up = r * Eigen::Vector3d::UnitZ();
  e.up_deg = std::acos(std::clamp(fr.frame.up_in_file.dot(up), -1.0, 1.0)) * 180 / M_PI;
  const Eigen::Vector3d wall = fr.frame.rotation * r * Eigen::Vector3d::UnitX();
  e.manhattan_deg = Mod90Diff(std::atan2(wall.y(), wall.x()) * 180 / M_PI, fr.frame.manhattan_deg);
  return e;
}

// The room stood on its side (file y up) and turned about the vertical.
Eigen::Matrix3d YUp() {
  return (Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

// Uniformly random rotations (seeded): the up axis and the wall directions
// come back to a fraction of a degree, with and without sensor origins.
TEST(Frame, UpAndManhattanUnderRandomRotations) {
  sim::SimulateOptions tls;
  tls.tls_step_deg = 0.5;
  const PointCloud scan = sim::Simulate(Sample("room"), tls).cloud;
  std::mt19937 rng(2026);
  std::normal_distribution<double> g;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
    const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
    const Eigen::Vector3d shift(g(rng) * 20, g(rng) * 20, g(rng) * 5);
    for (bool origins : {true, false}) {
      const FrameResult fr = DetectFrame(Moved(scan, r, shift, 1.0, origins), FrameOptions());
      const FrameError e = Compare(fr, r);
      std::printf("rotation %d, %s origins: up off by %.3f deg, Manhattan by %.3f deg (%s)\n", i,
                  origins ? "with" : "without", e.up_deg, e.manhattan_deg, fr.up_reason.c_str());
      EXPECT_LT(e.up_deg, 0.5) << i << " " << origins;
      EXPECT_TRUE(fr.frame.manhattan_found) << i;
      EXPECT_LT(e.manhattan_deg, 0.5) << i << " " << origins;
      EXPECT_EQ(fr.frame.units, "m");
    }
  }
}

PointCloud YUpRoom(double scale) {
  sim::SimulateOptions tls;
  tls.tls_step_deg = 0.6;
  const PointCloud scan = sim::Simulate(Sample("room"), tls).cloud;
  return Moved(scan, YUp(), {3, 1, -2}, scale, false);
}

// mm and m files are recognised by their extent and spacing, and the up
// axis is the same.
TEST(Frame, UnitsAndAxisNames) {
  const struct {
    double scale;
    const char* units;
  } cases[] = {{1.0, "m"}, {100.0, "cm"}, {1000.0, "mm"}};
  for (const auto& c : cases) {
    const FrameResult fr = DetectFrame(YUpRoom(c.scale), FrameOptions());
    std::printf("scale %g: units %s (%s), up %s, spacing %.4f\n", c.scale, fr.frame.units.c_str(),
                fr.units_reason.c_str(), fr.frame.up_axis.c_str(), fr.median_spacing);
    EXPECT_EQ(fr.frame.units, c.units);
    EXPECT_DOUBLE_EQ(fr.frame.scale, 1.0 / c.scale);
    EXPECT_EQ(fr.frame.up_axis, "y");
    EXPECT_LT(Compare(fr, YUp()).up_deg, 0.5);
    EXPECT_LT(Compare(fr, YUp()).manhattan_deg, 0.5);
  }
  FrameOptions given;
  given.units = "cm";
  given.up = "-z";
  const FrameResult fr = DetectFrame(YUpRoom(1.0), given);
  EXPECT_EQ(fr.frame.units, "cm");
  EXPECT_DOUBLE_EQ(fr.frame.scale, 0.01);
  EXPECT_EQ(fr.frame.up_axis, "-z");
  EXPECT_EQ(fr.up_reason, "given");
}

// The same y-up room in cm keeps its up axis (the up tests measure in
// metres; in file units they once saw storeys 100 times too small).
TEST(Frame, CentimetreFileKeepsItsUpAxis) {
  const FrameResult fr = DetectFrame(YUpRoom(100.0), FrameOptions());
  EXPECT_EQ(fr.frame.units, "cm");
  EXPECT_EQ(fr.frame.up_axis, "y") << fr.up_reason;
  EXPECT_LT(Compare(fr, YUp()).up_deg, 0.5);
}

TEST(Frame, OptionsCheck) {
  FrameOptions o;
  EXPECT_NO_THROW(o.Check());
  o.up = "up";
  EXPECT_THROW(o.Check(), Error);
  o = FrameOptions();
  o.units = "inch";
  EXPECT_THROW(o.Check(), Error);
  o = FrameOptions();
  o.sample_points = 10;
  EXPECT_THROW(o.Check(), Error);
}

}  // namespace
}  // namespace scan2bim
