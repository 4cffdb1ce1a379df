// Closed room models: walls seen from one side extruded behind the face they
// were seen on (with and without sensor origins), joined into a ring also
// where clutter hid a corner, floor and ceiling slabs bounded by the walls.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "pipeline_test_util.h"
#include "scan2bim/core/mesh.h"
#include "scan2bim/formats/read_cloud.h"
#include "scan2bim/pipeline/convert.h"
#include "test_util.h"

namespace scan2bim {
namespace {

PointCloud WithoutOrigins(PointCloud c) {
  c.sensor_origins.clear();
  c.origin_index.clear();
  return c;
}

// The largest distance from a wall end to the nearest end of another wall.
double WorstEndGap(const std::vector<Wall>& walls) {
  double worst = 0;
  for (size_t i = 0; i < walls.size(); ++i)
    for (const Eigen::Vector2d& e : {walls[i].start, walls[i].end}) {
      double best = 1e300;
      for (size_t j = 0; j < walls.size(); ++j)
        if (j != i) best = std::min({best, (e - walls[j].start).norm(), (e - walls[j].end).norm()});
      worst = std::max(worst, best);
    }
  return worst;
}

double SlabArea(const BuildingModel& m, PointClass cls) {
  double a = 0;
  for (const Slab& s : m.slabs)
    if (s.cls == cls) a += std::abs(PolygonArea(s.polygon));
  return a;
}

// Signed distance of p outside the axis-aligned room [0, w] x [0, d]
// (negative inside).
double Outside(const Eigen::Vector2d& p, double w, double d) {
  const double dx = std::max(-p.x(), p.x() - w), dy = std::max(-p.y(), p.y() - d);
  return std::max(dx, dy);
}

// Every wall of a w x d single room: its axis half a thickness behind the
// face, outside the room, and its normal towards the room.
void ExpectWallsBehindFaces(const BuildingModel& m, double w, double d, const std::string& what) {
  for (const Wall& wall : m.walls) {
    const Eigen::Vector2d mid = 0.5 * (wall.start + wall.end);
    EXPECT_NEAR(Outside(mid, w, d), 0.5 * wall.thickness_m, 0.02) << what;
    EXPECT_LT(Outside(mid + (0.5 * wall.thickness_m + 0.2) * wall.normal, w, d), 0) << what;
  }
}

TEST(ClosedModelTest, SingleRoomIsAClosedRingOfWallsBehindTheirFaces) {
  const sim::Scene scene = testing::BoxRoom(5.0, 4.0, 2.7);  // table, cupboard, open door
  const PointCloud scan = testing::Scan(scene);
  for (bool origins : {true, false}) {
    const std::string what = origins ? "with origins" : "without origins";
    ConvertResult r = Convert(origins ? scan : WithoutOrigins(scan), ConvertOptions());
    ASSERT_EQ(r.model.walls.size(), 4u) << what;
    EXPECT_LT(WorstEndGap(r.model.walls), 0.03) << what;
    ExpectWallsBehindFaces(r.model, 5.0, 4.0, what);
    EXPECT_NEAR(SlabArea(r.model, PointClass::kFloor), 20.0, 0.03 * 20.0) << what;
    EXPECT_NEAR(SlabArea(r.model, PointClass::kCeiling), 20.0, 0.03 * 20.0) << what;
  }
}

// A cupboard in the corner of a 6 x 4 m room hides both walls over 1.2 m
// from the station (a low one, so that no wall shows above the cupboard).
sim::Scene HiddenCorner() {
  sim::Scene s;
  s.name = "hidden_corner";
  sim::SceneRoom room;
  room.name = "room";
  room.polygon = {{0, 0}, {6, 0}, {6, 4}, {0, 4}};
  room.ceiling_z = 2.7;
  s.rooms = {room};
  sim::SceneBox cupboard, table;
  cupboard.min = {4.8, 2.8, 0.0};
  cupboard.max = {5.98, 3.98, 2.3};
  table.min = {1.5, 2.5, 0.0};
  table.max = {2.7, 3.3, 0.75};
  s.boxes = {cupboard, table};
  sim::SceneStation st;
  st.position = {2.0, 1.5, 1.0};
  s.stations = {st};
  return s;
}

TEST(ClosedModelTest, CornerHiddenByClutterIsJoined) {
  const PointCloud scan = testing::Scan(HiddenCorner());
  for (bool origins : {true, false}) {
    const std::string what = origins ? "with origins" : "without origins";
    ConvertResult r = Convert(origins ? scan : WithoutOrigins(scan), ConvertOptions());
    ASSERT_EQ(r.model.walls.size(), 4u) << what;
    EXPECT_LT(WorstEndGap(r.model.walls), 0.03) << what;
    ExpectWallsBehindFaces(r.model, 6.0, 4.0, what);
    // The floor under the cupboard was not seen; the ring of walls bounds the slab.
    EXPECT_NEAR(SlabArea(r.model, PointClass::kFloor), 24.0, 0.03 * 24.0) << what;
  }
  // Without the corner join the walls stop short of it.
  ConvertOptions o;
  o.model.corner_gap_m = 0;
  ConvertResult r = Convert(scan, o);
  EXPECT_GT(WorstEndGap(r.model.walls), 1.0);
}

// The real office scan: its floor slab stays inside the walls' lines where
// they were seen instead of running out through the open side (it reached
// 5 m beyond the south wall), and every wall faces the station.
TEST(ClosedModelTest, RoomScan1SlabStaysWithinItsWalls) {
  const std::string path = testing::RealData("pcl_room_scans/room_scan1.pcd");
  if (path.empty()) GTEST_SKIP() << "real data not present";
  ConvertResult r = Convert(ReadPointCloud(path), ConvertOptions());
  ASSERT_GE(r.model.walls.size(), 3u);
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const Wall& w : r.model.walls) {
    lo = lo.cwiseMin(w.start.cwiseMin(w.end));
    hi = hi.cwiseMax(w.start.cwiseMax(w.end));
    // The station stands at the origin, on the wall's seen side.
    EXPECT_GT(-w.normal.dot(0.5 * (w.start + w.end)), 0.0);
  }
  int floors = 0;
  for (const Slab& s : r.model.slabs) {
    if (s.cls != PointClass::kFloor) continue;
    ++floors;
    for (const Eigen::Vector2d& p : s.polygon) {
      EXPECT_GT(p.x(), lo.x() - 0.3);
      EXPECT_GT(p.y(), lo.y() - 0.3);
      EXPECT_LT(p.x(), hi.x() + 0.3);
      EXPECT_LT(p.y(), hi.y() + 0.3);
    }
  }
  EXPECT_EQ(floors, 1);
}

}  // namespace
}  // namespace scan2bim
