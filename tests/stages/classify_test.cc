// Plane classification on scenes the rules were not written for.
#include "scan2bim/stages/classify.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "kinect_test_util.h"
#include "scan2bim/sim/kinect_frames.h"

namespace scan2bim {
namespace {

// A 24 x 16 m hall swept by a Kinect 2 m from its north wall and again 2 m
// from its east wall: with its 4.5 m range each sweep sees one wall, so from
// most of the floor no ray meets two walls; it is still the floor the camera
// stood on, not one seen through an opening.
TEST(Classify, KinectInALargeHallKeepsItsFloor) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "scan2bim_classify_hall.json").string();
  {
    std::ofstream f(path);
    f << R"({"name": "hall", "wall_thickness_m": 0.2,
      "rooms": [{"name": "hall", "polygon": [[0, 0], [24, 0], [24, 16], [0, 16]],
                 "floor_z": 0.0, "ceiling_z": 3.0}],
      "boxes": [{"name": "table", "min": [7.0, 11.5, 0.0], "max": [8.6, 12.3, 0.75]}],
      "stations": [{"position": [6.0, 14.0, 1.3], "yaw_deg": 0},
                   {"position": [22.0, 4.0, 1.3], "yaw_deg": 0}]})";
  }
  const sim::Scene scene = sim::LoadScene(path);
  std::filesystem::remove(path);
  const PointCloud bare = testing::Bare(testing::KinectSweeps(scene, 3), 20, {5, -3, 1});
  const testing::ClassIoU r = testing::StageIoU(bare);
  std::printf("hall without origins: floor %.3f ceiling %.3f\n", r.floor, r.ceiling);
  EXPECT_GT(r.floor, 0.9);
  EXPECT_GT(r.ceiling, 0.9);
}

// A plane that stays clutter says which wall test it failed, so a user can
// see in report.json why a surface is not a wall: a 1.5 m cabinet stops
// short of the ceiling; the room's four walls are walls.
TEST(Classify, ClutterPlanesSayWhichWallTestTheyFailed) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "scan2bim_classify_reasons.json").string();
  {
    std::ofstream f(path);
    f << R"({"name": "box", "wall_thickness_m": 0.2,
      "rooms": [{"name": "room", "polygon": [[0, 0], [5, 0], [5, 4], [0, 4]],
                 "floor_z": 0.0, "ceiling_z": 2.6}],
      "boxes": [{"name": "cabinet", "min": [1.0, 3.4, 0.0], "max": [3.0, 4.0, 1.5]}],
      "stations": [{"position": [2.5, 1.5, 1.4]}]})";
  }
  const sim::Scene scene = sim::LoadScene(path);
  std::filesystem::remove(path);
  sim::SimulateOptions tls;
  tls.tls_step_deg = 0.5;
  const PointCloud cloud = sim::Simulate(scene, tls).cloud;
  const FrameResult fr = DetectFrame(cloud, FrameOptions());
  const WorkingCloud wc = Preprocess(cloud, fr.frame, PreprocessOptions());
  std::vector<Plane> planes = DetectPlanes(wc, PlaneOptions());
  ClassifyPlanes(wc, ClassifyOptions(), &planes);
  int walls = 0;
  const Plane* front = nullptr;  // the cabinet's front, facing the station
  for (const Plane& p : planes) {
    walls += p.cls == PointClass::kWall;
    const bool vertical = std::abs(p.normal.z()) < 0.2;
    if (vertical && p.area_m2 > 1.5 && p.max.z() < 1.7 && p.max.z() > 1.3) front = &p;
  }
  EXPECT_EQ(walls, 4);
  ASSERT_NE(front, nullptr);
  EXPECT_EQ(front->cls, PointClass::kOther);
  EXPECT_EQ(front->reason, "vertical, stops short of the ceiling");
}

// One Kinect frame tilted 10 deg down in a room 2.8 m high: its view stops
// 2.1 m up on the far wall 4.2 m away, lower on the side wall 0.6 m to its
// right (the room narrows by 0.2 m past it, so that side has a wall and the
// missing-wall rule leaves it alone), and sees no ceiling. The side wall's
// top is where the view ends: it is a wall. The front of a 1.5 m cabinet
// against the far wall, standing on the floor and a large share of that
// storey, has the far wall seen over it: it is not.
sim::Scene FrameWithoutCeiling() {
  const std::string path =
      (std::filesystem::temp_directory_path() / "scan2bim_classify_frame.json").string();
  {
    std::ofstream f(path);
    f << R"({"name": "frame", "wall_thickness_m": 0.2,
      "rooms": [{"name": "office", "polygon": [[0, 0], [3, 0], [3, 2.8], [2.8, 2.8], [2.8, 4.6],
                                               [0, 4.6]], "floor_z": 0.0, "ceiling_z": 2.8}],
      "boxes": [{"name": "cabinet", "min": [0.6, 4.0, 0.0], "max": [1.8, 4.6, 1.5]}],
      "stations": [{"position": [2.4, 0.4, 1.2], "yaw_deg": 90, "kinect_pan_deg": [0],
                    "kinect_tilt_deg": [-10]}]})";
  }
  const sim::Scene scene = sim::LoadScene(path);
  std::filesystem::remove(path);
  return scene;
}

// Classifies `cloud`, frame `cam_to_scene` from its file frame to the
// scene's; expects the side wall at x = 3 a wall, the cabinet front not.
void ExpectSideWallButNoCabinet(const PointCloud& cloud, const Eigen::Matrix4d& cam_to_scene) {
  const FrameResult fr = DetectFrame(cloud, FrameOptions());
  EXPECT_EQ(fr.frame.up_axis, "-y");
  const WorkingCloud wc = Preprocess(cloud, fr.frame, PreprocessOptions());
  std::vector<Plane> planes = DetectPlanes(wc, PlaneOptions());
  ClassifyPlanes(wc, ClassifyOptions(), &planes);
  const Plane *side = nullptr, *front = nullptr;
  const Eigen::Matrix3d r = cam_to_scene.topLeftCorner<3, 3>();
  for (const Plane& p : planes) {
    EXPECT_NE(p.cls, PointClass::kCeiling);
    if (std::abs(p.normal.z()) > 0.2 || p.area_m2 < 0.5) continue;
    const Eigen::Vector3d n = r * fr.frame.DirToFile(p.normal);
    const Eigen::Vector3d c = r * fr.frame.FromWorking(p.centroid) + cam_to_scene.col(3).head<3>();
    std::printf("vertical plane %d: n (%.2f %.2f), centre (%.2f %.2f), z %.2f..%.2f, %.2f m2: %s\n",
                p.id, n.x(), n.y(), c.x(), c.y(), p.min.z(), p.max.z(), p.area_m2,
                p.reason.c_str());
    if (std::abs(n.x()) > 0.9 && std::abs(c.x() - 3.0) < 0.1) side = &p;
    if (std::abs(n.y()) > 0.9 && std::abs(c.y() - 4.0) < 0.1 && c.x() < 1.9) front = &p;
  }
  ASSERT_NE(side, nullptr);
  ASSERT_NE(front, nullptr);
  EXPECT_EQ(side->cls, PointClass::kWall);
  EXPECT_EQ(front->cls, PointClass::kOther);
  EXPECT_EQ(front->reason, "vertical, stops short of the ceiling");
}

// The frame as a PCD file of an organized RGB-D frame gives it: camera axes
// (y down), the viewpoint at the origin, 640 x 480 with the no-return pixels dropped.
TEST(Classify, KinectFrameWithoutCeilingKeepsItsSideWallNotTheCabinet) {
  sim::SimulateOptions so;
  so.sensor = "kinect";
  so.seed = 5;
  const std::vector<sim::KinectFrame> frames =
      sim::SimulateKinectFrames(FrameWithoutCeiling(), so, 0);
  ASSERT_EQ(frames.size(), 1u);
  PointCloud cloud = frames[0].cloud;
  cloud.organized_width = sim::KinectIntrinsicsSim::kWidth;
  cloud.organized_height = sim::KinectIntrinsicsSim::kHeight;
  ExpectSideWallButNoCabinet(cloud, frames[0].camera_to_scene);
}

// Keeps the points `keep` accepts, with their truth fields (a merged cloud
// cropped, as the TUM office rooms are in height).
template <class Keep>
PointCloud Crop(const PointCloud& c, Keep keep) {
  PointCloud out = c;
  out.points.clear();
  out.origin_index.clear();
  for (auto& [name, v] : out.int_fields) v.clear();
  for (size_t i = 0; i < c.size(); ++i) {
    if (!keep(c.points[i])) continue;
    out.points.push_back(c.points[i]);
    if (!c.origin_index.empty()) out.origin_index.push_back(c.origin_index[i]);
    for (auto& [name, v] : out.int_fields) v.push_back(c.int_fields.at(name)[i]);
  }
  return out;
}

// An office 4.5 x 6 x 2.8 m with desks, a table and a cabinet, two TLS
// stations merged without origins.
PointCloud Office() {
  const std::string path =
      (std::filesystem::temp_directory_path() / "scan2bim_classify_office.json").string();
  {
    std::ofstream f(path);
    f << R"({"name": "office", "wall_thickness_m": 0.2,
      "rooms": [{"name": "office", "polygon": [[0, 0], [4.5, 0], [4.5, 6], [0, 6]],
                 "floor_z": 0.0, "ceiling_z": 2.8}],
      "boxes": [{"name": "desk", "min": [0.6, 5.0, 0.0], "max": [3.0, 5.9, 0.75]},
                {"name": "monitor", "min": [1.4, 5.6, 0.75], "max": [2.0, 5.7, 1.15]},
                {"name": "table", "min": [1.5, 2.0, 0.0], "max": [3.1, 3.0, 0.72]},
                {"name": "cabinet", "min": [4.0, 1.0, 0.0], "max": [4.5, 2.2, 1.2]}],
      "stations": [{"position": [1.2, 1.5, 1.5]}, {"position": [3.5, 4.2, 1.5]}]})";
  }
  const sim::Scene scene = sim::LoadScene(path);
  std::filesystem::remove(path);
  sim::SimulateOptions tls;
  tls.tls_step_deg = 0.5;
  return testing::Bare(sim::Simulate(scene, tls).cloud, 0, {0, 0, 0});
}

struct Slabs {
  int walls = 0, floors = 0;
  std::vector<double> floor_z;
};

// Frame, preprocess, planes and classify; prints the slab candidates.
Slabs Classified(const PointCloud& cloud) {
  const FrameResult fr = DetectFrame(cloud, FrameOptions());
  EXPECT_EQ(fr.frame.up_axis, "z");
  const WorkingCloud wc = Preprocess(cloud, fr.frame, PreprocessOptions());
  std::vector<Plane> planes = DetectPlanes(wc, PlaneOptions());
  ClassifyPlanes(wc, ClassifyOptions(), &planes);
  Slabs r;
  for (const Plane& p : planes) {
    r.walls += p.cls == PointClass::kWall;
    if (p.cls == PointClass::kFloor) r.floor_z.push_back(p.centroid.z());
    if (std::abs(p.normal.z()) > 0.9 && p.area_m2 > 0.5)
      std::printf("slab z %.2f, %.2f m2: %s\n", p.centroid.z(), p.area_m2, p.reason.c_str());
  }
  r.floors = static_cast<int>(r.floor_z.size());
  return r;
}

// Floor and ceiling cropped (kept 0.07-2.2 m): the desk tops are the lowest
// up-facing surfaces left, but the scan goes on below them (their sides, the
// walls, the cabinet); they are furniture, and the walls are still walls.
TEST(Classify, CroppedOfficeKeepsItsWallsAndNoDeskFloor) {
  const Slabs r = Classified(
      Crop(Office(), [](const Eigen::Vector3f& q) { return q.z() > 0.07f && q.z() < 2.2f; }));
  EXPECT_EQ(r.floors, 0);
  EXPECT_GE(r.walls, 4);
}

// As a view that sees only a bit of the floor: of the floor only a 1.2 x 1.3 m
// corner is left, the ceiling cropped. That bit is the floor, the desks are not.
TEST(Classify, OfficeWithABitOfFloorKeepsItAndNoDeskFloor) {
  const Slabs r = Classified(Crop(Office(), [](const Eigen::Vector3f& q) {
    return q.z() < 2.2f && (q.z() > 0.07f || (q.x() < 1.2f && q.y() < 1.3f));
  }));
  ASSERT_EQ(r.floors, 1);
  EXPECT_NEAR(r.floor_z[0], 0.0, 0.05);
  EXPECT_GE(r.walls, 2);  // those within wall_max_slab_distance_m of that bit
}

// The upper storey's floors have the whole lower storey below them, more
// than a storey down: they stay floors (as a mezzanine over its hall would);
// the planes stage joins the two rooms' floors of a storey into one plane.
TEST(Classify, UpperStoreyFloorsOverTheLowerStoreyStayFloors) {
  sim::SimulateOptions tls;
  tls.tls_step_deg = 0.5;
  const PointCloud bare =
      testing::Bare(sim::Simulate(testing::Sample("two_storey"), tls).cloud, 0, {0, 0, 0});
  const Slabs r = Classified(bare);
  int upper = 0;
  for (double z : r.floor_z) upper += std::abs(z - 3.0) < 0.05;
  EXPECT_GE(upper, 1);
  EXPECT_GT(testing::StageIoU(bare).floor, 0.9);
}

}  // namespace
}  // namespace scan2bim
