// The up axis of clouds without sensor origins: simulated Kinect v1 room
// sweeps and laser storeys in any orientation, furnished or bare.
#include <gtest/gtest.h>

#include <cstdio>

#include "kinect_test_util.h"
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

}  // namespace
}  // namespace scan2bim
