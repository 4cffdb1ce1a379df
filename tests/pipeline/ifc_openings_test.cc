// Doors and windows of real architects' buildings (IFC models scanned by the
// simulator at 1 degree from at most 3 stations, as scripts/bench_ifc.sh
// --quick does): the openings rules that only such scans exercise. Skipped
// without node, web-ifc or ../shared/data/ifc.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "ifc_scan_util.h"
#include "ifc_test_util.h"
#include "scan2bim/eval/evaluate.h"
#include "scan2bim/formats/write_ply.h"
#include "scan2bim/pipeline/convert.h"
#include "scan2bim/sim/scene.h"
#include "scan2bim/sim/simulate.h"
#include "test_util.h"

namespace scan2bim {
namespace {

using Scan = testing::IfcScan;

// The bench's quick TLS scan of one storey (PLY with origins and the same
// points as bare x y z text), or empty paths when the scene is unavailable.
Scan Simulated(const std::string& ifc, const std::string& storey, const std::string& tag,
               const std::string& door_state = "", const std::string& sensor = "tls") {
  sim::SimulateOptions so;
  so.sensor = sensor;
  so.tls_step_deg = 1.0;
  so.kinect_pixel_stride = 8;
  so.storey = storey;
  so.max_stations = sensor == "kinect" ? 2 : 3;
  so.door_state = door_state;
  return testing::SimulateIfc(ifc, so, "ifc_openings_" + tag);
}

// The openings part of the evaluation of converting `input` into s.dir/out
// (*points: its point labels' part).
nlohmann::json Openings(const Scan& s, const std::string& input, const std::string& out,
                        nlohmann::json* points = nullptr) {
  ConvertFile(input, s.dir + "/" + out, ConvertOptions());
  const nlohmann::json ev =
      eval::EvaluateFiles(s.dir + "/" + out, {s.ply}, eval::EvaluateOptions());
  if (points) *points = ev["points"];
  for (const char* c : {"door", "window"}) {
    const auto& o = ev["openings"][c];
    std::printf("%s %s: %d found, %d true of %d (%d observed), %d false\n", out.c_str(), c,
                o["pred_count"].get<int>(), o["tp"].get<int>(), o["truth_count"].get<int>(),
                o.value("observed_count", -1), o["fp"].get<int>());
  }
  return ev["openings"];
}

// Office_A level 2 without origins: far walls seen at grazing incidence are
// sampled every 20-25 cm, wider than the 10 cm alpha radius, and a virtual
// viewpoint behind such a wall sees through the gaps between its scan lines.
// Their points are as dense inside such a "window" as around it: no window
// (before: a 1.99 x 2.08 m and a 0.99 x 1.89 m one).
TEST(IfcOpenings, OfficeSparseWallsAreNoWindows) {
  const Scan s = Simulated("Office_A_20110811.ifc", "1", "office2");
  if (s.ply.empty()) GTEST_SKIP() << "IFC scenes unavailable";
  const nlohmann::json o = Openings(s, s.xyz, "xyz");
  EXPECT_EQ(o["window"]["fp"].get<int>(), 0);
  EXPECT_EQ(o["door"]["fp"].get<int>(), 0);
  EXPECT_EQ(o["door"]["tp_observed"].get<int>(), o["door"]["observed_count"].get<int>());
}

// Office_A level 1: the rays through a doorway 3.4 m from the station cross
// the face about 6 cm apart, every second 5 cm cell, in runs of three cells
// vertically; the seen-through cells join across one cell (the alpha radius)
// and the doorway is found whole (before: 6 of the 7 observed doors).
TEST(IfcOpenings, OfficeDoorwaySeenThroughSparselyIsFound) {
  const Scan s = Simulated("Office_A_20110811.ifc", "0", "office1");
  if (s.ply.empty()) GTEST_SKIP() << "IFC scenes unavailable";
  for (const std::string& input : {s.ply, s.xyz}) {
    const nlohmann::json o = Openings(s, input, input == s.ply ? "ply" : "xyz");
    EXPECT_EQ(o["door"]["tp_observed"].get<int>(), o["door"]["observed_count"].get<int>()) << input;
    EXPECT_EQ(o["door"]["fp"].get<int>(), 0) << input;
    EXPECT_EQ(o["window"]["fp"].get<int>(), 0) << input;
  }
}

// IfcOpenHouse: three IfcWindows in a row share their jamb bars (one opening
// of three panes, found as one window of 3 parts, 4.8-5.1 m), and a fourth
// window stands 1.6 m of sparsely sampled wall away: its rays must not join
// the ribbon's across that wall (the alpha shape covers it).
TEST(IfcOpenings, OpenHouseRibbonWindowKeptApartFromItsNeighbour) {
  const Scan s = Simulated("IfcOpenHouse_IFC4.ifc", "0", "openhouse");
  if (s.ply.empty()) GTEST_SKIP() << "IFC scenes unavailable";
  const nlohmann::json o = Openings(s, s.ply, "ply");
  // The ribbon's one window of 3 parts matches its three IfcWindows, plus the fourth.
  EXPECT_EQ(o["window"]["tp"].get<int>(), 4);
  EXPECT_EQ(o["window"]["fp"].get<int>(), 0);
  std::ifstream in(s.dir + "/ply/report.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  int ribbons = 0;
  for (const auto& e : report["elements"])
    if (e["class"] == "window" && e["width"].get<double>() > 4.5) {
      ++ribbons;
      EXPECT_EQ(e["parts"].get<int>(), 3);
      EXPECT_LT(e["width"].get<double>(), 5.5);
    }
  EXPECT_EQ(ribbons, 1);
}

// Office_A level 2 with its doors closed: the flush leaves are framed by a
// trim 2-3 cm proud. The wall's plane has a worst-tile noise of 3 cm (its
// corner), so the trim must be judged against the face's own spread (3 mm);
// of two doors side by side, one of whose jambs lies in a corner and is not
// seen, the narrower pair of jambs is the door, not the 1.6 m pair around
// both (before: no door). door_000's 8 cm lining, proud in three 5 cm
// columns, is a jamb too (before session 9: counted five columns wide with
// the neighbours its pairs add, wider than a trim; 1 of the 2 observed doors).
// The flush leaves' points inside a found closed door are the door's, though
// they lie on the wall's plane (before session 12: 3% of the truth door
// points labelled door, 90% wall).
TEST(IfcOpenings, OfficeClosedFlushDoorByItsTrim) {
  const Scan s = Simulated("Office_A_20110811.ifc", "1", "office2_closed", "closed");
  if (s.ply.empty()) GTEST_SKIP() << "IFC scenes unavailable";
  nlohmann::json points;
  const nlohmann::json o = Openings(s, s.ply, "ply", &points);
  // Confusion rows are the truth classes: other, floor, ceiling, wall, door, window.
  const nlohmann::json& door_row = points["confusion"][4];
  double total = 0;
  for (const auto& v : door_row) total += v.get<double>();
  ASSERT_GT(total, 0);
  EXPECT_GE(door_row[4].get<double>() / total, 0.5) << door_row.dump();
  EXPECT_GE(o["door"]["tp"].get<int>(), 2);
  EXPECT_EQ(o["door"]["tp_observed"].get<int>(), o["door"]["observed_count"].get<int>());
  EXPECT_EQ(o["door"]["fp"].get<int>(), 0);
  EXPECT_EQ(o["window"]["fp"].get<int>(), 0);
}

// Ifc4_SampleHouse with origins: each inner door is found on both faces of
// its wall and the two merged, each edge from the face that saw it better.
// The face seeing an edge worse fits a wider rectangle, so its band reaches
// the other face's points beside the opening; those stay wall. Before, all of
// the twin's band joined the door: door point precision 0.42 (580 wall
// points labelled door), now 0.55, wall IoU 0.957 -> 0.962.
TEST(IfcOpenings, SampleHouseDoorKeepsTheOtherFaceBesideIt) {
  const Scan s = Simulated("Ifc4_SampleHouse.ifc", "0", "samplehouse_faces");
  if (s.ply.empty()) GTEST_SKIP() << "IFC scenes unavailable";
  nlohmann::json points;
  const nlohmann::json o = Openings(s, s.ply, "ply", &points);
  EXPECT_EQ(o["door"]["tp"].get<int>(), 3);
  const nlohmann::json& door = points["per_class"]["door"];
  std::printf("door points: precision %.3f recall %.3f; wall IoU %.4f\n",
              door["precision"].get<double>(), door["recall"].get<double>(),
              points["per_class"]["wall"]["iou"].get<double>());
  EXPECT_GE(door["precision"].get<double>(), 0.5);
  EXPECT_GE(door["recall"].get<double>(), 0.35);
  EXPECT_GT(points["per_class"]["wall"]["iou"].get<double>(), 0.96);
}

// Ifc4_SampleHouse with origins: a couch stands against the wall under
// window_002, its back 5-20 cm in front of the face and about as high as the
// sill, so the wall below the window is neither seen nor shadowed (a surface
// parallel to the wall that close casts no shadow, as a leaf would not). Its
// points in front of the face within the wall's depth explain the sill as a
// shadow does; before, the window counted as the top of a doorway whose foot
// nobody saw, and with no leaf found it was dropped (3 of 4 windows).
TEST(IfcOpenings, SampleHouseWindowAboveTheCouchKept) {
  const Scan s = Simulated("Ifc4_SampleHouse.ifc", "0", "samplehouse_couch");
  if (s.ply.empty()) GTEST_SKIP() << "IFC scenes unavailable";
  const nlohmann::json o = Openings(s, s.ply, "ply");
  EXPECT_EQ(o["window"]["tp"].get<int>(), o["window"]["truth_count"].get<int>());
  EXPECT_EQ(o["window"]["fp"].get<int>(), 0);
  EXPECT_EQ(o["door"]["fp"].get<int>(), 0);
}

// Ifc4_SampleHouse's Kinect sweeps without origins, doors closed: the leaves
// are flush inside a 2 cm lining, under 3 sigma of the depth noise. The
// lining's noisy strips grow into small tilted planes of their own, which the
// trim test must still count, and the virtual viewpoints see the thin leaf's
// back face through it (those rays are no doorway where the face shows the
// leaf). Before: 1 of the 2 doors; the wall-ceiling junction's noisy pieces
// made a false 2.2 m "door" head once the tilted pieces counted.
TEST(IfcOpenings, SampleHouseKinectClosedDoorsByNoisyTrim) {
  const Scan s =
      Simulated("Ifc4_SampleHouse.ifc", "0", "samplehouse_kinect_closed", "closed", "kinect");
  if (s.ply.empty()) GTEST_SKIP() << "IFC scenes unavailable";
  const nlohmann::json o = Openings(s, s.xyz, "xyz");
  EXPECT_EQ(o["door"]["tp"].get<int>(), o["door"]["truth_count"].get<int>());
  EXPECT_EQ(o["door"]["fp"].get<int>(), 0);
  EXPECT_EQ(o["window"]["fp"].get<int>(), 0);
}

// tested_sample_project scanned with its door closed: the leaf stands 1 cm
// proud of the face all over, with no trim or lining; a door-sized rectangle
// of proud cells from the floor, flush face beside and above, is a closed
// door, with sensor origins and without (before: missed).
TEST(IfcOpenings, TestedSampleClosedLeafProudOfTheFace) {
  const Scan s = Simulated("tested_sample_project.ifc", "0", "tested_closed", "closed");
  if (s.ply.empty()) GTEST_SKIP() << "IFC scenes unavailable";
  for (const std::string& input : {s.ply, s.xyz}) {
    const nlohmann::json o = Openings(s, input, input == s.ply ? "ply" : "xyz");
    EXPECT_EQ(o["door"]["tp"].get<int>(), 1) << input;
    EXPECT_EQ(o["door"]["fp"].get<int>(), 0) << input;
    EXPECT_EQ(o["window"]["fp"].get<int>(), 0) << input;
  }
}

// tested_sample_project's Kinect sweeps without origins: the door leads to
// a space beyond the depth camera's range, so no ray is seen through it and
// nothing stands before it; a door-sized hole reaching the floor with no
// ray, shadow or point within 1 m is a doorway (before: missed, and its
// upper part, seen past what hid its foot, was a 0.80 x 1.36 m window).
TEST(IfcOpenings, TestedSampleKinectDoorwayNobodySawThrough) {
  const Scan s = Simulated("tested_sample_project.ifc", "0", "tested_kinect", "", "kinect");
  if (s.ply.empty()) GTEST_SKIP() << "IFC scenes unavailable";
  const nlohmann::json o = Openings(s, s.xyz, "xyz");
  EXPECT_EQ(o["door"]["tp"].get<int>(), 1);
  EXPECT_EQ(o["door"]["fp"].get<int>(), 0);
  EXPECT_EQ(o["window"]["fp"].get<int>(), 0);
}

}  // namespace
}  // namespace scan2bim
