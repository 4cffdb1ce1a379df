// MergeModels on two tile parts of one 10 x 4 m room cut at x = 5 with a 1 m
// overlap: the wall pieces re-join, the door seen by both parts stays one,
// the room pieces unite, the room graph keeps its door.
#include "scan2bim/pipeline/merge.h"

#include <gtest/gtest.h>

namespace scan2bim {
namespace {

Wall MakeWall(double x0, double y0, double x1, double y1, int room) {
  Wall w;
  w.start = {x0, y0};
  w.end = {x1, y1};
  w.normal = {0.0, 1.0};
  w.top_z = 2.7;
  w.thickness_m = 0.2;
  w.thickness_measured = true;
  w.rooms = {room};
  return w;
}

// The part of the room over [x0, x1]: its front wall, the room and, when the
// part reaches x = 5.5, the door there with a passage link to a second room.
PartModel Tile(double x0, double x1) {
  PartModel p;
  BuildingModel& m = p.model;
  m.walls.push_back(MakeWall(x0, 0.0, x1, 0.0, 0));
  Room r;
  r.footprint = {{x0, 0.1}, {x1, 0.1}, {x1, 4.0}, {x0, 4.0}};
  r.ceiling_z = 2.7;
  r.area_m2 = (x1 - x0) * 3.9;
  m.rooms.push_back(r);
  Room outside = r;
  outside.footprint = {{x0, -4.0}, {x1, -4.0}, {x1, -0.1}, {x0, -0.1}};
  m.rooms.push_back(outside);
  if (x0 < 5.5 && x1 > 5.5) {
    Opening door;
    door.center = {5.5 + (x0 < 1 ? 0.02 : -0.02), 0.0, 1.0};  // each part measures it a bit apart
    door.width_m = 0.9;
    door.height_m = 2.0;
    door.host_wall = 0;
    m.openings.push_back(door);
    m.rooms[0].doors = {0};
    m.room_links.push_back({0, 1, 0});
  }
  return p;
}

TEST(Merge, TilePiecesRejoin) {
  std::vector<PartModel> parts = {Tile(0.0, 6.0), Tile(4.0, 10.0)};
  nlohmann::json summary;
  const BuildingModel m = MergeModels(parts, MergeOptions(), &summary);
  ASSERT_EQ(m.walls.size(), 1u);
  EXPECT_NEAR(m.walls[0].length(), 10.0, 1e-9);
  EXPECT_EQ(summary["walls_rejoined"], 1);
  ASSERT_EQ(m.openings.size(), 1u);
  EXPECT_EQ(m.openings[0].host_wall, 0);
  ASSERT_EQ(m.rooms.size(), 2u);
  EXPECT_NEAR(m.rooms[0].area_m2, 10.0 * 3.9, 1e-6);
  ASSERT_EQ(m.room_links.size(), 1u);
  EXPECT_EQ(m.room_links[0].opening, 0);
  EXPECT_EQ(m.rooms[0].doors, std::vector<int>{0});
}

TEST(Merge, StoreysStayApart) {
  PartModel low = Tile(0.0, 10.0), high = Tile(0.0, 10.0);
  for (Wall& w : high.model.walls) w.bottom_z += 3.0, w.top_z += 3.0;
  for (Room& r : high.model.rooms) r.floor_z += 3.0, r.ceiling_z += 3.0;
  for (Opening& o : high.model.openings) o.center.z() += 3.0;
  nlohmann::json summary;
  const BuildingModel m = MergeModels({low, high}, MergeOptions(), &summary);
  EXPECT_EQ(m.walls.size(), 2u);
  EXPECT_EQ(m.rooms.size(), 4u);
  EXPECT_EQ(m.openings.size(), 2u);
  EXPECT_EQ(m.room_links.size(), 2u);
}

}  // namespace
}  // namespace scan2bim
