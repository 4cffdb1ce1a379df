// convert on the real scans of ../shared/data/real (skipped when absent).
#include <gtest/gtest.h>

#include "scan2bim/formats/read_cloud.h"
#include "scan2bim/pipeline/convert.h"
#include "test_util.h"

namespace scan2bim {
namespace {

std::array<int, kNumPointClasses> PlaneCounts(const ConvertResult& r) {
  std::array<int, kNumPointClasses> n{};
  for (const Plane& p : r.model.planes) ++n[static_cast<int>(p.cls)];
  return n;
}

TEST(RealDataTest, RoomScan1HasOneFloorOneCeilingAndItsWalls) {
  std::string path = testing::RealData("pcl_room_scans/room_scan1.pcd");
  if (path.empty()) GTEST_SKIP() << "real data not present";
  ConvertResult r = Convert(ReadPointCloud(path), ConvertOptions());
  auto n = PlaneCounts(r);
  EXPECT_EQ(r.model.frame.up_axis, "z");
  EXPECT_EQ(n[1], 1);
  EXPECT_EQ(n[2], 1);
  EXPECT_GE(n[3], 3);
  EXPECT_LE(n[3], 6);
  // Storey height of the office: about 2.9 m between floor and ceiling.
  double floor_z = 0, ceiling_z = 0;
  for (const Plane& p : r.model.planes) {
    if (p.cls == PointClass::kFloor) floor_z = p.centroid.z();
    if (p.cls == PointClass::kCeiling) ceiling_z = p.centroid.z();
  }
  EXPECT_NEAR(ceiling_z - floor_z, 2.9, 0.15);
}

TEST(RealDataTest, KinectOffice1IsYDownWithFloorAndWalls) {
  std::string path = testing::RealData("pcl_kinect_frames/office1.pcd");
  if (path.empty()) GTEST_SKIP() << "real data not present";
  ConvertResult r = Convert(ReadPointCloud(path), ConvertOptions());
  auto n = PlaneCounts(r);
  EXPECT_EQ(r.model.frame.up_axis, "-y");
  EXPECT_EQ(n[1], 1);
  EXPECT_GE(n[3], 1);
  // The far wall is one plane despite Kinect v1 depth quantisation at 5 m.
  int far_walls = 0;
  for (const Plane& p : r.model.planes)
    far_walls += p.cls == PointClass::kWall && std::abs(p.offset) > 4.0;
  EXPECT_EQ(far_walls, 1);
  // The side wall on the right: no ceiling seen, its top cut by the camera's
  // view lower than the far wall's; a wall all the same.
  int side_walls = 0;
  for (const Plane& p : r.model.planes)
    side_walls += p.cls == PointClass::kWall && std::abs(p.normal.x()) > 0.9;
  EXPECT_EQ(side_walls, 1);
}

// A merged cloud (its default viewpoint dropped) with floor and ceiling
// cropped: no slab is left to find, the walls still are; the desk tops, the
// lowest up-facing surfaces left, are not the floor (the scan goes on below
// them).
TEST(RealDataTest, TumRoom1CroppedHasWallsAndNoDeskFloor) {
  std::string path = testing::RealData("tum_office_rooms/room1_gt_fine.pcd");
  if (path.empty()) GTEST_SKIP() << "real data not present";
  ConvertResult r = Convert(ReadPointCloud(path), ConvertOptions());
  auto n = PlaneCounts(r);
  EXPECT_EQ(r.model.frame.up_axis, "z");
  EXPECT_EQ(n[1], 0);
  EXPECT_GE(n[3], 3);
  EXPECT_EQ(r.model.rooms.size(), 1u);
}

// The second TUM room, cropped the same way (kept 1.5-3.44 m): no floor plane
// either (its table top faces down by the point counts), its walls found.
TEST(RealDataTest, TumRoom2CroppedHasWallsAndNoFloorPlane) {
  std::string path = testing::RealData("tum_office_rooms/room2_gt_fine.pcd");
  if (path.empty()) GTEST_SKIP() << "real data not present";
  ConvertResult r = Convert(ReadPointCloud(path), ConvertOptions());
  auto n = PlaneCounts(r);
  EXPECT_EQ(n[1], 0);
  EXPECT_GE(n[3], 3);
}

}  // namespace
}  // namespace scan2bim
