// Point labelling of the rooms stage on a hand-made voxel row: which side of
// its surface a point's room is taken from when its normal points the wrong
// way (virtual viewpoints) or the right way (measured origins).
#include <gtest/gtest.h>

#include "internal/rooms_grid.h"

namespace scan2bim {
namespace {

using stages::internal::rooms::kEmpty;
using stages::internal::rooms::kOccupied;
using stages::internal::rooms::VoxelGrid;

constexpr double kVoxelM = 0.1;

// A row of voxels along x at j = k = 0: room 0 on x < 0, the scanned wall
// face at [0, 0.1) holding the point, then far_cells voxels of room 1.
VoxelGrid Row(int far_cells) {
  VoxelGrid g;
  for (int i = -6; i < 0; ++i) {
    g.At(i, 0, 0).state = kEmpty;
    g.At(i, 0, 0).label = 0;
  }
  g.At(0, 0, 0).state = kOccupied;
  for (int i = 1; i <= far_cells; ++i) {
    g.At(i, 0, 0).state = kEmpty;
    g.At(i, 0, 0).label = 1;
  }
  return g;
}

// One point on the face, its normal towards +x (room 1's side).
int LabelOfPoint(const VoxelGrid& g, bool virtual_views) {
  WorkingCloud cloud;
  cloud.points = {Eigen::Vector3f(0.05f, 0.05f, 0.05f)};
  cloud.normals = {Eigen::Vector3f(1, 0, 0)};
  if (virtual_views) {
    cloud.views = {0};
    cloud.view_offsets = {0, 1};
  }
  std::vector<char> by_probe;
  return stages::internal::rooms::LabelPoints(cloud, g, kVoxelM, 0.4, &by_probe)[0];
}

// Past the far face of a wall that no ray reached there is one cell of
// inside space (the slab cover's closing took it): with virtual viewpoints
// the point belongs to the room it faces on the other side; with measured
// origins the normal is trusted.
TEST(RoomsProbe, WrongNormalIntoAThinBandIsOverruled) {
  const VoxelGrid g = Row(1);
  EXPECT_EQ(LabelOfPoint(g, true), 0);
  EXPECT_EQ(LabelOfPoint(g, false), 1);
}

// A room behind a thin wall fills nearly as much of the probe as the room
// the point was seen from: the normal is kept.
TEST(RoomsProbe, RoomBehindAWallDoesNotOverruleTheNormal) {
  const VoxelGrid g = Row(6);
  EXPECT_EQ(LabelOfPoint(g, true), 1);
  EXPECT_EQ(LabelOfPoint(g, false), 1);
}

}  // namespace
}  // namespace scan2bim
