// Plane classification on scenes the rules were not written for.
#include "scan2bim/stages/classify.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "kinect_test_util.h"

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

}  // namespace
}  // namespace scan2bim
