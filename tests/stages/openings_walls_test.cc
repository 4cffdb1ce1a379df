// Openings where walls meet or stop short, against the simulator's truth (the
// cases of Office_A Level 2 at full density): a partition lower than the
// storey in line with a full-height wall's end has no window above it, and
// two doors beside a T junction stay two doors of their own width.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>

#include "pipeline/pipeline_test_util.h"
#include "scan2bim/stages/classify.h"
#include "scan2bim/stages/detect_openings.h"
#include "scan2bim/stages/detect_planes.h"
#include "scan2bim/stages/preprocess.h"

namespace scan2bim {
namespace {

// Planes, classes and openings of a working cloud, printed.
std::vector<Opening> OpeningsOf(const WorkingCloud& cloud) {
  std::vector<Plane> planes = DetectPlanes(cloud, PlaneOptions());
  ClassifyPlanes(cloud, ClassifyOptions(), &planes);
  std::vector<Opening> found = DetectOpenings(cloud, planes, OpeningOptions());
  for (const Opening& o : found)
    std::printf("  %s c=(%.2f %.2f %.2f) w=%.3f h=%.3f b=%.2f\n",
                o.cls == PointClass::kDoor ? "door  " : "window", o.center.x(), o.center.y(),
                o.center.z(), o.width_m, o.height_m, o.bottom_m);
  return found;
}

std::vector<Opening> Openings(const sim::Scene& scene,
                              const sim::SimulateOptions& so = sim::SimulateOptions()) {
  return OpeningsOf(Preprocess(sim::Simulate(scene, so).cloud, Frame(), PreprocessOptions()));
}

sim::SceneRoom Room(const std::vector<Eigen::Vector2d>& polygon) {
  sim::SceneRoom r;
  r.polygon = polygon;
  r.ceiling_z = 2.6;
  return r;
}

sim::SceneDoor Door(double x, double y) {
  sim::SceneDoor d;
  d.at = {x, y};
  d.width_m = 0.9;
  d.height_m = 2.1;
  return d;
}

// One room with a door at (1, 0), the given boxes and one station.
sim::Scene OneStationRoom(const std::vector<Eigen::Vector2d>& polygon,
                          const std::vector<sim::SceneBox>& boxes, const Eigen::Vector3d& station) {
  sim::Scene s;
  s.rooms = {Room(polygon)};
  s.boxes = boxes;
  s.doors = {Door(1.0, 0.0)};
  sim::SceneStation st;
  st.position = station;
  s.stations = {st};
  return s;
}

// A 5 x 4 room with a 15 cm wall stub from its back wall down to y = 2.5 and
// a 25 mm toilet partition (0.5-1.8 m above the floor) from the stub's end to
// the side wall, its face in the plane of the stub's end: that face is one
// wall plane reaching floor and ceiling. The band above the partition is
// closed by the partition below, the stub's end on one side and the ceiling
// strip above, but it is the partition's free top, no window.
TEST(OpeningsWalls, NoWindowAboveALowPartition) {
  sim::SceneBox partition;
  partition.min = {2.5, 2.5, 0.5};
  partition.max = {5.0, 2.525, 1.8};
  const std::vector<Opening> found = Openings(
      OneStationRoom({{0, 0}, {5, 0}, {5, 4}, {2.5, 4}, {2.5, 2.5}, {2.35, 2.5}, {2.35, 4}, {0, 4}},
                     {partition}, {1.5, 1.0, 1.5}));
  ASSERT_EQ(found.size(), 1u);  // the door only
  EXPECT_EQ(found[0].cls, PointClass::kDoor);
  EXPECT_NEAR(found[0].center.x(), 1.0, 0.05);
  EXPECT_NEAR(found[0].width_m, 0.9, 0.05);
}

// Two 3.4 x 4 rooms side by side (the wall between them 15 cm) off a
// corridor, each with a door 10 cm from that wall: the piers beside the
// junction are 10 cm, seen from each room only, and the gaps of the two
// doors touch the junction. Each door keeps its own jambs.
TEST(OpeningsWalls, DoorsBesideATJunction) {
  sim::Scene s;
  s.rooms = {Room({{0, 0}, {3.4, 0}, {3.4, 4}, {0, 4}}),
             Room({{3.55, 0}, {6.95, 0}, {6.95, 4}, {3.55, 4}}),
             Room({{0, 4.15}, {6.95, 4.15}, {6.95, 6}, {0, 6}})};
  s.doors = {Door(2.85, 4.0), Door(4.1, 4.0)};
  sim::SceneStation a, b;
  a.position = {1.7, 2.0, 1.5};
  b.position = {5.25, 2.0, 1.5};
  s.stations = {a, b};
  const std::vector<Opening> found = Openings(s);
  ASSERT_EQ(found.size(), 2u);
  for (const double x : {2.85, 4.1}) {
    const Opening* door = nullptr;
    for (const Opening& o : found)
      if (o.cls == PointClass::kDoor && std::abs(o.center.x() - x) < 0.1) door = &o;
    ASSERT_NE(door, nullptr) << "door at x = " << x;
    EXPECT_NEAR(door->width_m, 0.9, 0.06);
    EXPECT_NEAR(door->height_m, 2.1, 0.05);
  }
}

// A 5 x 4 room with a 1.4 x 1.1 m window (sill 0.9 m) in its far wall and a
// curtain hanging 10 cm in front of the wall over the window's left 57%: the
// right part is seen through, the curtain stands on the face within the
// wall's depth like a mounted panel, but what is left uncovered is window
// sized. Real rooms have curtains and blinds (pcl_room_scans/room_scan1).
TEST(OpeningsWalls, WindowHalfBehindACurtainIsAWindow) {
  sim::SceneBox curtain;
  curtain.min = {1.6, 3.88, 0.7};
  curtain.max = {2.6, 3.90, 2.3};
  sim::Scene s = OneStationRoom({{0, 0}, {5, 0}, {5, 4}, {0, 4}}, {curtain}, {2.5, 1.5, 1.4});
  sim::SceneWindow win;
  win.at = {2.5, 4.0};
  win.width_m = 1.4, win.height_m = 1.1, win.sill_m = 0.9;
  s.windows = {win};
  const std::vector<Opening> found = Openings(s);
  const Opening* window = nullptr;
  for (const Opening& o : found)
    if (o.cls == PointClass::kWindow) window = &o;
  ASSERT_NE(window, nullptr);
  EXPECT_NEAR(window->center.x() + 0.5 * window->width_m, 3.2, 0.05);  // the seen jamb
  EXPECT_NEAR(window->center.z() + 0.5 * window->height_m, 2.0, 0.05);
}

// The windows of a scene found with their widths: each truth window (centre
// x along a wall y = const) has one window within 10 cm of its centre and 5
// cm of its width.
void ExpectWindows(const std::vector<Opening>& found, const std::vector<sim::SceneWindow>& truth) {
  for (const sim::SceneWindow& t : truth) {
    const Opening* w = nullptr;
    for (const Opening& o : found)
      if (o.cls == PointClass::kWindow && std::abs(o.center.x() - t.at.x()) < 0.1) w = &o;
    ASSERT_NE(w, nullptr) << "window at x = " << t.at.x();
    EXPECT_NEAR(w->width_m, t.width_m, 0.05) << "window at x = " << t.at.x();
    EXPECT_NEAR(w->height_m, t.height_m, 0.05) << "window at x = " << t.at.x();
  }
}

// A row of five 1.0 x 2.3 m windows with 0.2 m piers in the long wall of a
// 12 x 6 m room (IFC tested_sample_project), one station at the room's far end.
sim::Scene RibbonRoom() {
  sim::Scene s = OneStationRoom({{0, 0}, {12, 0}, {12, 6}, {0, 6}}, {}, {1.0, 1.8, 1.5});
  s.wall_thickness_m = 0.25;
  s.rooms[0].ceiling_z = 3.0;
  for (int k = 0; k < 5; ++k) {
    sim::SceneWindow w;
    w.at = {5.0 + 1.2 * k, 6.0};
    w.width_m = 1.0, w.height_m = 2.3, w.sill_m = 0.25;
    s.windows.push_back(w);
  }
  return s;
}

// The ribbon room at 0.35 degrees: nothing lies behind the windows (the sky),
// so only the far reveals and sills return points and each pier is a column
// or two of samples. Each window is found on its own, not merged with its
// neighbours.
TEST(OpeningsWalls, RibbonWindowsWithNarrowPiersOntoTheSky) {
  const sim::Scene s = RibbonRoom();
  sim::SimulateOptions so;
  so.tls_step_deg = 0.35;
  ExpectWindows(Openings(s, so), s.windows);
}

// Two 1.2 x 1.5 m windows whose tops are 9 cm under the ceiling, seen
// square-on from 4 m (Office_A level 2): the rays through them return nothing
// above the sill; the lintel is a few samples high.
TEST(OpeningsWalls, WindowsJustUnderTheCeiling) {
  sim::Scene s = OneStationRoom({{0, 0}, {6, 0}, {6, 5}, {0, 5}}, {}, {3.0, 1.0, 1.5});
  s.rooms[0].ceiling_z = 2.5;
  for (const double x : {2.0, 4.2}) {
    sim::SceneWindow w;
    w.at = {x, 5.0};
    w.width_m = 1.2, w.height_m = 1.5, w.sill_m = 0.91;
    s.windows.push_back(w);
  }
  sim::SimulateOptions so;
  so.tls_step_deg = 0.5;
  ExpectWindows(Openings(s, so), s.windows);
}

// The ribbon of windows onto the sky above, read as a bare x y z export
// whose virtual viewpoint stands where the station stood: the lines of
// sight to the far reveals and sills are the seen-through cells, and the
// dark cells between them and the face count as seen through as with the
// measured station (Office_A level 2 TLS xyz found none of its windows onto
// the sky, the same scan with its origins 3 of 4).
TEST(OpeningsWalls, RibbonWindowsOntoTheSkyFromAVirtualViewpoint) {
  const sim::Scene s = RibbonRoom();
  sim::SimulateOptions so;
  so.tls_step_deg = 0.35;
  WorkingCloud cloud = Preprocess(sim::Simulate(s, so).cloud, Frame(), PreprocessOptions());
  cloud.virtual_origins = true;
  cloud.view_offsets.resize(cloud.size() + 1);
  std::iota(cloud.view_offsets.begin(), cloud.view_offsets.end(), 0u);
  cloud.views = cloud.origin_index;  // each point seen from that viewpoint only
  ExpectWindows(OpeningsOf(cloud), s.windows);
}

}  // namespace
}  // namespace scan2bim
