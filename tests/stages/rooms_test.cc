// Room segmentation on simulated multi-room scenes (scored against the truth
// "room" field) and on real single-room scans.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <set>

#include "scan2bim/core/error.h"
#include "scan2bim/core/log.h"
#include "scan2bim/formats/read_cloud.h"
#include "scan2bim/sim/scene.h"
#include "scan2bim/sim/simulate.h"
#include "scan2bim/stages/classify.h"
#include "scan2bim/stages/detect_frame.h"
#include "scan2bim/stages/detect_planes.h"
#include "scan2bim/stages/preprocess.h"
#include "scan2bim/stages/segment_rooms.h"
#include "test_util.h"

namespace scan2bim {
namespace {

struct Prepared {
  PointCloud input;
  nlohmann::json truth;
  WorkingCloud cloud;
  std::vector<Plane> planes;
};

void Prepare(const Frame& frame, Prepared* p) {
  p->cloud = Preprocess(p->input, frame, PreprocessOptions());
  p->planes = DetectPlanes(p->cloud, PlaneOptions());
  ClassifyPlanes(p->cloud, ClassifyOptions(), &p->planes);
}

// Simulated once per scene and shared by the tests of this binary.
const Prepared& Simulated(const sim::Scene& scene) {
  static std::map<std::string, std::unique_ptr<Prepared>> cache;
  auto& slot = cache[scene.name];
  if (!slot) {
    slot = std::make_unique<Prepared>();
    sim::SimulateOptions so;
    if (scene.simulate.contains("tls_step_deg")) so.tls_step_deg = scene.simulate["tls_step_deg"];
    sim::SimulateResult sr = sim::Simulate(scene, so);
    slot->input = std::move(sr.cloud);
    slot->truth = std::move(sr.truth);
    Prepare(Frame(), slot.get());
  }
  return *slot;
}

sim::Scene Sample(const std::string& name) {
  return sim::LoadScene(std::string(SCAN2BIM_SOURCE_DIR) + "/samples/" + name);
}

sim::SceneBox Box(Eigen::Vector3d lo, Eigen::Vector3d hi) {
  sim::SceneBox b;
  b.min = lo;
  b.max = hi;
  return b;
}

// A 5 x 4 m room and a 1.6 x 1.5 m store full of shelves behind an 0.8 m door.
sim::Scene SmallStore() {
  sim::Scene s;
  s.name = "small_store";
  sim::SceneRoom big, store;
  big.name = "big";
  big.polygon = {{0, 0}, {5, 0}, {5, 4}, {0, 4}};
  store.name = "store";
  store.polygon = {{5.15, 0}, {6.75, 0}, {6.75, 1.5}, {5.15, 1.5}};
  s.rooms = {big, store};
  sim::SceneDoor door;
  door.at = {5.0, 0.75};
  door.width_m = 0.8;
  s.doors = {door};
  s.boxes = {Box({5.17, 0.02, 0}, {6.73, 0.35, 1.9}), Box({6.35, 0.4, 0}, {6.73, 1.48, 1.6}),
             Box({5.6, 1.1, 0}, {6.3, 1.48, 0.9}), Box({1, 1, 0}, {2.2, 1.8, 0.75})};
  sim::SceneStation a, b;
  a.position = {2.5, 2.0, 1.5};
  b.position = {5.8, 0.75, 1.4};
  s.stations = {a, b};
  s.simulate = {{"tls_step_deg", 0.5}};
  return s;
}

// Doors as the openings stage would give them, from the truth: host plane =
// the wall plane nearest the door centre and parallel to its face.
std::vector<Opening> TruthDoors(const Prepared& p) {
  std::vector<Opening> doors;
  for (const auto& e : p.truth["elements"]) {
    if (e["class"] != "door") continue;
    Opening d;
    d.cls = PointClass::kDoor;
    d.center = Eigen::Vector3d(e["center"][0], e["center"][1], e["center"][2]);
    d.width_m = e["width"];
    d.height_m = e["height"];
    Eigen::Vector3d n(e["normal"][0], e["normal"][1], e["normal"][2]);
    double best = 0.3;
    for (const Plane& pl : p.planes) {
      if (pl.cls != PointClass::kWall || std::abs(pl.normal.dot(n)) < 0.95) continue;
      double dist = std::abs(pl.Distance(d.center));
      if (dist < best) best = dist, d.host_plane = pl.id;
    }
    doors.push_back(d);
  }
  return doors;
}

double SignedAreaOf(const std::vector<Eigen::Vector2d>& poly) {
  double a = 0;
  for (size_t i = 0; i < poly.size(); ++i) {
    const auto& q = poly[(i + 1) % poly.size()];
    a += poly[i].x() * q.y() - q.x() * poly[i].y();
  }
  return 0.5 * a;
}

struct Score {
  std::vector<std::vector<long>> confusion;  // [truth room][predicted room + 1]
  std::vector<int> truth_of_pred;            // majority truth room of each predicted room
  std::vector<int> found;                    // predicted room found for each truth room, -1
  double share = 0;                          // points of the truth rooms in the right room
};

Score ScoreRooms(const Prepared& p, const RoomResult& r) {
  const auto& truth_room = p.input.int_fields.at("room");
  int truth_n = 0;
  for (const auto& e : p.truth["elements"]) truth_n += e["class"] == "room";
  Score s;
  const int pred_n = int(r.rooms.size());
  s.confusion.assign(truth_n, std::vector<long>(pred_n + 1, 0));
  for (size_t i = 0; i < p.input.size(); ++i) {
    int w = p.cloud.of_input[i];
    if (w < 0 || truth_room[i] < 0) continue;
    s.confusion[truth_room[i]][r.point_room[w] + 1]++;
  }
  s.truth_of_pred.assign(pred_n, -1);
  for (int q = 0; q < pred_n; ++q) {
    long best = 0;
    for (int t = 0; t < truth_n; ++t)
      if (s.confusion[t][q + 1] > best) best = s.confusion[t][q + 1], s.truth_of_pred[q] = t;
  }
  long right = 0, total = 0;
  s.found.assign(truth_n, -1);
  for (int t = 0; t < truth_n; ++t) {
    long row = 0;
    for (long c : s.confusion[t]) row += c;
    total += row;
    for (int q = 0; q < pred_n; ++q) {
      if (s.truth_of_pred[q] != t) continue;
      right += s.confusion[t][q + 1];
      if (s.confusion[t][q + 1] >= 0.5 * row) s.found[t] = q;
    }
  }
  s.share = total ? double(right) / total : 0;
  return s;
}

void Print(const std::string& title, const Prepared& p, const RoomResult& r, const Score& s) {
  std::printf("%s: %zu rooms, %d storeys, cube %.2f m, share %.4f\n", title.c_str(), r.rooms.size(),
              r.storeys, r.se_m, s.share);
  std::printf("  truth\\pred  none");
  for (size_t q = 0; q < r.rooms.size(); ++q) std::printf("  %s", r.rooms[q].name.c_str());
  std::printf("\n");
  for (size_t t = 0; t < s.confusion.size(); ++t) {
    long row = 0;
    for (long c : s.confusion[t]) row += c;
    std::printf("  %-10s", p.truth["elements"][t]["name"].get<std::string>().c_str());
    for (long c : s.confusion[t]) std::printf(" %7.4f", row ? double(c) / row : 0.0);
    std::printf("\n");
  }
  for (const Room& room : r.rooms)
    std::printf("  %s area %.2f m2 floor %.2f ceiling %.2f, %zu vertices, %zu doors\n",
                room.name.c_str(), room.area_m2, room.floor_z, room.ceiling_z,
                room.footprint.size(), room.doors.size());
  if (std::getenv("ROOMS_VERBOSE"))
    for (const Room& room : r.rooms) {
      std::printf("  %s:", room.name.c_str());
      for (const auto& q : room.footprint) std::printf(" (%.2f %.2f)", q.x(), q.y());
      std::printf("\n");
    }
}

void ExpectRoomsFound(const Prepared& p, const RoomResult& r, const Score& s) {
  EXPECT_GE(s.share, 0.97);
  for (size_t t = 0; t < s.found.size(); ++t) {
    const auto& e = p.truth["elements"][t];
    ASSERT_GE(s.found[t], 0) << "truth room " << e["name"] << " not found";
    const Room& room = r.rooms[s.found[t]];
    const double area = e["area"];
    EXPECT_NEAR(room.area_m2, area, 0.1 * area) << e["name"];
    EXPECT_NEAR(room.ceiling_z - room.floor_z, double(e["height"]), 0.1) << e["name"];
    EXPECT_GT(SignedAreaOf(room.footprint), 0) << "footprint not counter-clockwise";
  }
}

// Truth room pairs joined by a door (doors cutting two rooms' faces).
std::set<std::pair<int, int>> TruthAdjacency(const Prepared& p) {
  std::set<std::pair<int, int>> out;
  const auto& el = p.truth["elements"];
  for (const auto& e : el) {
    if (e["class"] != "door" || e["cuts"].size() < 2) continue;
    int a = el[e["cuts"][0].get<int>()]["room"], b = el[e["cuts"][1].get<int>()]["room"];
    if (a != b) out.insert(std::minmax(a, b));
  }
  return out;
}

TEST(RoomsTest, OptionsAreChecked) {
  RoomOptions o;
  EXPECT_NO_THROW(o.Check());
  o.room_connectivity = 8;
  EXPECT_THROW(o.Check(), Error);
  o = RoomOptions();
  o.room_voxel_m = 0;
  EXPECT_THROW(o.Check(), Error);
}

TEST(RoomsTest, ApartmentWithoutDoors) {
  const Prepared& p = Simulated(Sample("apartment.json"));
  if (std::getenv("ROOMS_VERBOSE")) SetLogLevel(LogLevel::kVerbose);
  RoomResult r = SegmentRooms(p.cloud, p.planes, {}, RoomOptions());
  Score s = ScoreRooms(p, r);
  Print("apartment, no doors", p, r, s);
  EXPECT_EQ(r.rooms.size(), 5u);
  ExpectRoomsFound(p, r, s);
  // Deterministic.
  RoomResult again = SegmentRooms(p.cloud, p.planes, {}, RoomOptions());
  EXPECT_EQ(again.point_room, r.point_room);
}

TEST(RoomsTest, ApartmentWithDoorsGivesTheDoorGraph) {
  const Prepared& p = Simulated(Sample("apartment.json"));
  std::vector<Opening> doors = TruthDoors(p);
  RoomResult r = SegmentRooms(p.cloud, p.planes, doors, RoomOptions());
  Score s = ScoreRooms(p, r);
  Print("apartment, truth doors", p, r, s);
  EXPECT_NEAR(r.se_m, 0.9, 1e-9);  // widest interior door; the 1.0 m entrance is exterior
  EXPECT_EQ(r.rooms.size(), 5u);
  ExpectRoomsFound(p, r, s);
  std::set<std::pair<int, int>> got;
  for (const RoomAdjacency& e : r.adjacency) {
    std::printf("  door %d: %s - %s\n", e.door, r.rooms[e.a].name.c_str(),
                r.rooms[e.b].name.c_str());
    got.insert(std::minmax(s.truth_of_pred[e.a], s.truth_of_pred[e.b]));
  }
  EXPECT_EQ(got, TruthAdjacency(p));
}

// Footprints end at the wall faces and take in what the room hides from its
// station: the living room's open door leaf shadows about 1 m2 behind it,
// the windows' embrasures and the doorways are wall. Every room's area is
// its truth area within 2 cm times its perimeter.
TEST(RoomsTest, ApartmentFootprintsReachTheWallsAndNoFurther) {
  const sim::Scene scene = Sample("apartment.json");
  const Prepared& p = Simulated(scene);
  RoomResult r = SegmentRooms(p.cloud, p.planes, TruthDoors(p), RoomOptions());
  Score s = ScoreRooms(p, r);
  for (size_t t = 0; t < s.found.size(); ++t) {
    const auto& e = p.truth["elements"][t];
    ASSERT_GE(s.found[t], 0) << e["name"];
    double perimeter = 0;
    for (const sim::SceneRoom& sr : scene.rooms)
      if (sr.name == e["name"].get<std::string>())
        for (size_t k = 0; k < sr.polygon.size(); ++k)
          perimeter += (sr.polygon[(k + 1) % sr.polygon.size()] - sr.polygon[k]).norm();
    ASSERT_GT(perimeter, 0) << e["name"];
    EXPECT_NEAR(r.rooms[s.found[t]].area_m2, e["area"].get<double>(), 0.02 * perimeter)
        << e["name"];
  }
}

TEST(RoomsTest, TwoStoreys) {
  const Prepared& p = Simulated(Sample("two_storey.json"));
  for (bool with_doors : {false, true}) {
    RoomResult r = SegmentRooms(p.cloud, p.planes,
                                with_doors ? TruthDoors(p) : std::vector<Opening>(), RoomOptions());
    Score s = ScoreRooms(p, r);
    Print(with_doors ? "two storeys, truth doors" : "two storeys, no doors", p, r, s);
    EXPECT_EQ(r.storeys, 2);
    EXPECT_EQ(r.rooms.size(), 4u);
    ExpectRoomsFound(p, r, s);
  }
}

TEST(RoomsTest, SmallClutteredRoomIsKept) {
  const Prepared& p = Simulated(SmallStore());
  RoomResult r = SegmentRooms(p.cloud, p.planes, {}, RoomOptions());
  Score s = ScoreRooms(p, r);
  Print("small store", p, r, s);
  EXPECT_EQ(r.rooms.size(), 2u);
  ExpectRoomsFound(p, r, s);
}

// A 6 x 4 m room glazed floor to ceiling on one side, looking into a
// walled courtyard: the rays through the glass reach the courtyard walls and
// its ground 20 cm below the floor; their contour encloses open space under
// no ceiling and over no floor of the storey.
sim::Scene GlazedRoomOnACourtyard() {
  sim::Scene s;
  s.name = "glazed_courtyard";
  sim::SceneRoom room;
  room.name = "room";
  room.polygon = {{0, 0}, {6, 0}, {6, 4}, {0, 4}};
  s.rooms = {room};
  sim::SceneWindow glazing;
  glazing.at = {3.0, 4.0};
  glazing.width_m = 5.0;
  glazing.sill_m = 0.0;
  glazing.height_m = 2.6;
  glazing.frame_m = 0.0;
  s.windows = {glazing};
  s.boxes = {Box({-0.15, 4.2, 0}, {0.15, 9, 2.6}), Box({5.85, 4.2, 0}, {6.15, 9, 2.6}),
             Box({-0.15, 8.7, 0}, {6.15, 9, 2.6})};
  sim::SceneStation a;
  a.position = {3.0, 1.5, 1.5};
  s.stations = {a};
  s.simulate = {{"tls_step_deg", 0.5}};
  return s;
}

TEST(RoomsTest, GlazedRoomDoesNotTakeTheCourtyard) {
  const Prepared& p = Simulated(GlazedRoomOnACourtyard());
  RoomResult r = SegmentRooms(p.cloud, p.planes, {}, RoomOptions());
  Score s = ScoreRooms(p, r);
  Print("glazed room on a courtyard", p, r, s);
  ASSERT_EQ(r.rooms.size(), 1u);
  ExpectRoomsFound(p, r, s);
  // The courtyard walls' points belong to no room.
  size_t outside = 0, in_room = 0;
  for (size_t i = 0; i < p.cloud.size(); ++i)
    if (p.cloud.points[i].y() > 4.6) ++outside, in_room += r.point_room[i] >= 0;
  ASSERT_GT(outside, 1000u);
  EXPECT_LT(in_room, outside / 20) << in_room << " of " << outside << " courtyard points";
  // Unbounded by the slab zone, the courtyard joins the room.
  RoomOptions unbounded;
  unbounded.room_bound_by_slabs = false;
  RoomResult u = SegmentRooms(p.cloud, p.planes, {}, unbounded);
  Print("unbounded", p, u, ScoreRooms(p, u));
  double area = 0;
  for (const Room& room : u.rooms) area += room.area_m2;
  EXPECT_GT(area, 1.5 * 24.0);
}

// A 5 x 4 m office and a 3.5 x 3 m room behind a closed door, one station
// in each.
sim::Scene TwoRoomsClosedDoor() {
  sim::Scene s;
  s.name = "two_rooms_closed_door";
  sim::SceneRoom office, back;
  office.name = "office";
  office.polygon = {{0, 0}, {5, 0}, {5, 4}, {0, 4}};
  back.name = "back";
  back.polygon = {{5.15, 0}, {8.65, 0}, {8.65, 3}, {5.15, 3}};
  s.rooms = {office, back};
  sim::SceneDoor door;
  door.at = {5.0, 1.5};
  door.state = sim::DoorState::kClosed;
  s.doors = {door};
  s.boxes = {Box({1, 1, 0}, {2.2, 1.8, 0.75}), Box({7.8, 0.2, 0}, {8.5, 1.2, 1.8})};
  sim::SceneStation a, b;
  a.position = {2.5, 2.0, 1.5};
  b.position = {6.9, 1.8, 1.4};
  s.stations = {a, b};
  s.simulate = {{"tls_step_deg", 0.5}};
  return s;
}

// The back room's points carry no sensor origin (a merged cloud whose
// second scan lost its pose, or virtual viewpoints that all fell in the
// office): no line of sight crosses it and its space touches no observed
// space. It is still a room, since its points face it.
TEST(RoomsTest, RoomNoSightLineCrossesIsKept) {
  Prepared p = Simulated(TwoRoomsClosedDoor());
  const auto& station = p.input.int_fields.at("station");
  size_t dropped = 0;
  for (size_t i = 0; i < p.input.size(); ++i) {
    const int32_t w = p.cloud.of_input[i];
    if (w >= 0 && station[i] == 1 && p.cloud.origin_index[w] >= 0)
      p.cloud.origin_index[w] = -1, ++dropped;
  }
  ASSERT_GT(dropped, 1000u);
  RoomResult r = SegmentRooms(p.cloud, p.planes, {}, RoomOptions());
  Score s = ScoreRooms(p, r);
  Print("two rooms, back room without origins", p, r, s);
  EXPECT_EQ(r.rooms.size(), 2u);
  ExpectRoomsFound(p, r, s);
}

// A 16 x 7 m open office glazed floor to ceiling along one long side, rows
// of desks, one station near an end; a closed 3 x 3 m store beside it.
sim::Scene GlazedOpenOffice() {
  sim::Scene s;
  s.name = "glazed_open_office";
  sim::SceneRoom office, store;
  office.name = "office";
  office.polygon = {{0, 0}, {16, 0}, {16, 7}, {0, 7}};
  store.name = "store";
  store.polygon = {{-3.15, 0}, {-0.15, 0}, {-0.15, 3}, {-3.15, 3}};
  s.rooms = {office, store};
  sim::SceneWindow glazing;
  glazing.at = {8.0, 7.0};
  glazing.width_m = 15.6;
  glazing.sill_m = 0.0;
  glazing.height_m = 2.6;
  glazing.frame_m = 0.0;
  s.windows = {glazing};
  sim::SceneDoor door;
  door.at = {0.0, 1.5};
  door.state = sim::DoorState::kClosed;
  s.doors = {door};
  for (double x = 3; x < 15.5; x += 2.5)
    for (double y : {1.5, 4.5}) s.boxes.push_back(Box({x, y, 0}, {x + 1.6, y + 0.8, 0.75}));
  sim::SceneStation a, b;
  a.position = {1.5, 3.5, 1.5};
  b.position = {-1.6, 1.6, 1.4};
  s.stations = {a, b};
  s.simulate = {{"tls_step_deg", 0.5}};
  return s;
}

// The rays through the glazing open the building contour, and the floor
// and ceiling planes end short of the far, sparse samples; what is over the
// floor level and under the ceiling is inside all the same. (Measured: the
// office's footprint 46.1 m2 without that rule, 49.9 m2 with it, of 112 m2:
// the desks hide the far floor, whose coverage gaps exceed the closing. On
// Office_A level 2 the rule took room 203 from 71 to 162 m2.) Asserted: both
// rooms found, their points right, the footprint not past the glazing.
TEST(RoomsTest, GlazedOpenOfficeKeepsItsRooms) {
  const Prepared& p = Simulated(GlazedOpenOffice());
  RoomResult r = SegmentRooms(p.cloud, p.planes, {}, RoomOptions());
  Score s = ScoreRooms(p, r);
  Print("glazed open office", p, r, s);
  EXPECT_EQ(r.rooms.size(), 2u);
  EXPECT_GE(s.share, 0.95);
  const int office = 0, store = 1;  // truth rooms in scene order
  ASSERT_GE(s.found[office], 0);
  ASSERT_GE(s.found[store], 0);
  EXPECT_NEAR(r.rooms[s.found[store]].area_m2, 9.0, 0.9);
  EXPECT_GT(r.rooms[s.found[office]].area_m2, 0.4 * 112.0);
  for (const auto& q : r.rooms[s.found[office]].footprint) EXPECT_LT(q.y(), 7.0 + 0.5);
}

// A 5 x 4 m room with a 1.8 m double door onto a walled courtyard paved at
// the floor's level, and a 3 x 4 m room behind a 0.9 m interior door.
sim::Scene DoubleDoorOntoACourtyard() {
  sim::Scene s;
  s.name = "double_door_courtyard";
  sim::SceneRoom hall, side;
  hall.name = "hall";
  hall.polygon = {{0, 0}, {5, 0}, {5, 4}, {0, 4}};
  side.name = "side";
  side.polygon = {{5.15, 0}, {8.15, 0}, {8.15, 4}, {5.15, 4}};
  s.rooms = {hall, side};
  sim::SceneDoor exterior, interior;
  exterior.at = {2.5, 4.0};
  exterior.width_m = 1.8;
  interior.at = {5.0, 2.0};
  s.doors = {exterior, interior};
  s.boxes = {Box({-0.15, 4.15, 0}, {0.15, 9, 2.6}), Box({4.85, 4.15, 0}, {5.15, 9, 2.6}),
             Box({-0.15, 8.7, 0}, {5.15, 9, 2.6}), Box({0.15, 4.15, -0.1}, {4.85, 8.7, 0})};
  sim::SceneStation a, b;
  a.position = {2.5, 1.5, 1.5};
  b.position = {6.6, 2.0, 1.4};
  s.stations = {a, b};
  s.simulate = {{"tls_step_deg", 0.5}};
  return s;
}

// Both sides of the double door are free space inside the contour (the
// courtyard's walls close it, its paving is at the floor's level), but
// outside there is sky: the cube is the interior door's width. (The
// courtyard itself is inside the slab zone, over a floor-level surface;
// the hall's area is not checked.)
TEST(RoomsTest, ExteriorDoubleDoorDoesNotSetTheCube) {
  const Prepared& p = Simulated(DoubleDoorOntoACourtyard());
  RoomResult r = SegmentRooms(p.cloud, p.planes, TruthDoors(p), RoomOptions());
  Score s = ScoreRooms(p, r);
  Print("double door onto a courtyard", p, r, s);
  EXPECT_NEAR(r.se_m, 0.9, 1e-9);
  EXPECT_GE(s.share, 0.97);
  const int side = 1;  // truth rooms in scene order
  ASSERT_GE(s.found[side], 0);
  EXPECT_NEAR(r.rooms[s.found[side]].area_m2, 12.0, 1.2);
}

// Two 5 x 4 m rooms and a 0.9 m doorway between them, tall cabinets either
// side of it in both rooms: 1.0 m pockets in front of the doorway that the
// door-wide cube does not enter. No door is given (the openings stage may
// miss it), so the cube is the default door width.
sim::Scene DoorwayBetweenPockets() {
  sim::Scene s;
  s.name = "doorway_between_pockets";
  sim::SceneRoom a, b;
  a.name = "a";
  a.polygon = {{0, 0}, {5, 0}, {5, 4}, {0, 4}};
  b.name = "b";
  b.polygon = {{5.15, 0}, {10.15, 0}, {10.15, 4}, {5.15, 4}};
  s.rooms = {a, b};
  sim::SceneDoor door;
  door.at = {5.0, 2.0};
  s.doors = {door};
  s.boxes = {Box({4.4, 1.1, 0}, {4.98, 1.5, 2.2}), Box({4.4, 2.5, 0}, {4.98, 2.9, 2.2}),
             Box({5.17, 1.1, 0}, {5.75, 1.5, 2.2}), Box({5.17, 2.5, 0}, {5.75, 2.9, 2.2})};
  sim::SceneStation sa, sb;
  sa.position = {2.0, 2.0, 1.5};
  sb.position = {8.0, 2.0, 1.4};
  s.stations = {sa, sb};
  s.simulate = {{"tls_step_deg", 0.5}};
  return s;
}

// What the first pass leaves there (both pockets and the doorway between)
// holds one small-room core; it touches both rooms off their walls. It
// joins one of them, not both: two rooms, their points right but for one
// pocket's.
TEST(RoomsTest, SmallRoomCoreInADoorwayDoesNotJoinTwoRooms) {
  const Prepared& p = Simulated(DoorwayBetweenPockets());
  RoomResult r = SegmentRooms(p.cloud, p.planes, {}, RoomOptions());
  Score s = ScoreRooms(p, r);
  Print("doorway between pockets", p, r, s);
  EXPECT_EQ(r.rooms.size(), 2u);
  EXPECT_GE(s.found[0], 0);
  EXPECT_GE(s.found[1], 0);
  EXPECT_NE(s.found[0], s.found[1]);
  EXPECT_GE(s.share, 0.95);
}

// Real single-room scans: exactly one room each.
void RealRoom(const std::string& relative) {
  std::string path = testing::RealData(relative);
  if (path.empty()) GTEST_SKIP() << "real data not present";
  Prepared p;
  p.input = ReadPointCloud(path);
  FrameResult f = DetectFrame(p.input, FrameOptions());
  Prepare(f.frame, &p);
  if (std::getenv("ROOMS_VERBOSE")) SetLogLevel(LogLevel::kVerbose);
  auto t0 = std::chrono::steady_clock::now();
  RoomResult r = SegmentRooms(p.cloud, p.planes, {}, RoomOptions());
  double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  size_t labelled = 0;
  for (int32_t l : r.point_room) labelled += l >= 0;
  std::printf("%s: %zu rooms, %zu working points, %.1f%% in a room, %.2f s\n", relative.c_str(),
              r.rooms.size(), p.cloud.size(),
              100.0 * labelled / std::max<size_t>(1, p.cloud.size()), secs);
  for (const Room& room : r.rooms)
    std::printf("  %s area %.2f m2 height %.2f (floor %.2f ceiling %.2f)\n", room.name.c_str(),
                room.area_m2, room.ceiling_z - room.floor_z, room.floor_z, room.ceiling_z);
  EXPECT_EQ(r.rooms.size(), 1u);
}

TEST(RoomsTest, RealTumRoom1) { RealRoom("tum_office_rooms/room1_gt_fine.pcd"); }
TEST(RoomsTest, RealTumRoom2) { RealRoom("tum_office_rooms/room2_gt_fine.pcd"); }
TEST(RoomsTest, RealPclRoomScan1) { RealRoom("pcl_room_scans/room_scan1.pcd"); }

}  // namespace
}  // namespace scan2bim
