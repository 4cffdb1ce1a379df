// Real architects' buildings (IFC models scanned by the simulator), converted
// with and without sensor origins: the sloped roof of IfcOpenHouse is
// ceiling, the structural frame's walls between columns are walls, every
// scanned room of an Office_A storey and of the Revit house is
// found, the house's far floor, ceiling and eaves in Kinect sweeps are floor
// and ceiling, and the house's closed doors. Skipped without node, web-ifc or ../shared/data/ifc.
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

// A coarse TLS scan of the IFC building (PLY with origins and the same
// points as bare x y z text), or an empty path when the scene is unavailable.
Scan Simulated(const std::string& ifc, const std::string& storey, int max_stations,
               const std::string& tag, const std::string& sensor = "tls",
               const std::string& door_state = "", double tls_step_deg = 0.7) {
  sim::SimulateOptions so;
  so.sensor = sensor;
  so.kinect_pixel_stride = 8;
  so.tls_step_deg = tls_step_deg;
  so.storey = storey;
  so.max_stations = max_stations;
  so.door_state = door_state;
  return testing::SimulateIfc(ifc, so, "ifc_" + tag);
}

nlohmann::json ConvertAndEvaluate(const Scan& s, const std::string& input, const std::string& out) {
  ConvertOptions options;
  ConvertFile(input, s.dir + "/" + out, options);
  return eval::EvaluateFiles(s.dir + "/" + out, {s.ply}, eval::EvaluateOptions());
}

double Iou(const nlohmann::json& ev, const char* cls) {
  return ev["points"]["per_class"][cls]["iou"].get<double>();
}

TEST(IfcBuildings, OpenHouseSlopedRoofIsCeiling) {
  const Scan s = Simulated("IfcOpenHouse_IFC4.ifc", "", 0, "openhouse");
  if (s.ply.empty()) GTEST_SKIP() << "IFC scenes unavailable";
  for (const std::string& input : {s.ply, s.xyz}) {
    const nlohmann::json ev = ConvertAndEvaluate(s, input, input == s.ply ? "ply" : "xyz");
    std::printf("%s: IoU floor %.3f ceiling %.3f wall %.3f, room points %.3f\n", input.c_str(),
                Iou(ev, "floor"), Iou(ev, "ceiling"), Iou(ev, "wall"),
                ev["rooms"]["correct_share"].get<double>());
    EXPECT_GT(Iou(ev, "floor"), 0.95) << input;
    EXPECT_GT(Iou(ev, "ceiling"), 0.95) << input;  // the roof underside, 35-40 deg
    EXPECT_GT(Iou(ev, "wall"), 0.9) << input;
    EXPECT_GE(ev["rooms"]["correct_share"].get<double>(), 0.95) << input;
  }
}

// Kinect sweeps of the same house: the gable walls rise past the eaves to a
// ridge beyond the sensor's 4.5 m range, and must still be walls.
TEST(IfcBuildings, OpenHouseKinectGableWallsAreWalls) {
  const Scan s = Simulated("IfcOpenHouse_IFC4.ifc", "", 2, "openhouse_kinect", "kinect");
  if (s.ply.empty()) GTEST_SKIP() << "IFC scenes unavailable";
  const nlohmann::json ev = ConvertAndEvaluate(s, s.xyz, "xyz");
  const nlohmann::json& w = ev["walls"];
  std::printf(
      "kinect xyz: IoU floor %.3f ceiling %.3f wall %.3f, walls observed %.1f m, "
      "completeness there %.3f\n",
      Iou(ev, "floor"), Iou(ev, "ceiling"), Iou(ev, "wall"), w["observed_length_m"].get<double>(),
      w["completeness_observed"].get<double>());
  EXPECT_GT(Iou(ev, "wall"), 0.9);
  EXPECT_GT(Iou(ev, "ceiling"), 0.9);
  EXPECT_GT(w["completeness_observed"].get<double>(), 0.9);
  EXPECT_GT(w["correctness"].get<double>(), 0.9);
}

// Six rooms of the office's ground floor scanned from one station each: a
// partial scan whose doors open onto unscanned corridors.
TEST(IfcBuildings, OfficeStoreyEveryScannedRoomFound) {
  const Scan s = Simulated("Office_A_20110811.ifc", "0", 6, "office");
  if (s.ply.empty()) GTEST_SKIP() << "IFC scenes unavailable";
  for (const std::string& input : {s.ply, s.xyz}) {
    const nlohmann::json ev = ConvertAndEvaluate(s, input, input == s.ply ? "ply" : "xyz");
    const auto& rooms = ev["rooms"];
    std::printf("%s: rooms %d of %d, points right %.3f; IoU floor %.3f ceiling %.3f wall %.3f\n",
                input.c_str(), rooms["found_count"].get<int>(), rooms["truth_count"].get<int>(),
                rooms["correct_share"].get<double>(), Iou(ev, "floor"), Iou(ev, "ceiling"),
                Iou(ev, "wall"));
    EXPECT_EQ(rooms["found_count"].get<int>(), rooms["truth_count"].get<int>()) << input;
    EXPECT_GE(rooms["correct_share"].get<double>(), 0.95) << input;
    EXPECT_GT(Iou(ev, "floor"), 0.95) << input;
    EXPECT_GT(Iou(ev, "ceiling"), 0.95) << input;
    EXPECT_GT(Iou(ev, "wall"), 0.9) << input;
  }
}

// The structural frame's walls run between columns; scanned at 1 deg from
// one end, the far pieces are sparse and lie behind column shadows, and half
// the points of a coarse scan's wall foot and head share voxels with the
// floor, the ceiling or a column. Both are wall points (0.87 of IoU before).
TEST(IfcBuildings, StructuralFrameWallsBetweenColumns) {
  const Scan s = Simulated("example.ifc", "0", 3, "frame", "tls", "", 1.0);
  if (s.ply.empty()) GTEST_SKIP() << "IFC scenes unavailable";
  for (const std::string& input : {s.ply, s.xyz}) {
    const nlohmann::json ev = ConvertAndEvaluate(s, input, input == s.ply ? "ply" : "xyz");
    const auto& w = ev["walls"];
    std::printf("%s: IoU wall %.3f, wall completeness observed %.3f, correctness %.3f\n",
                input.c_str(), Iou(ev, "wall"), w["completeness_observed"].get<double>(),
                w["correctness"].get<double>());
    EXPECT_GT(Iou(ev, "wall"), 0.91) << input;
    EXPECT_GT(w["completeness_observed"].get<double>(), 0.98) << input;
    EXPECT_GT(Iou(ev, "floor"), 0.97) << input;
    EXPECT_GT(Iou(ev, "ceiling"), 0.97) << input;
  }
}

TEST(IfcBuildings, RevitHouseRoomsFound) {
  const Scan s = Simulated("Ifc4_SampleHouse.ifc", "0", 0, "house");
  if (s.ply.empty()) GTEST_SKIP() << "IFC scenes unavailable";
  for (const std::string& input : {s.ply, s.xyz}) {
    const nlohmann::json ev = ConvertAndEvaluate(s, input, input == s.ply ? "ply" : "xyz");
    const auto& rooms = ev["rooms"];
    EXPECT_EQ(rooms["found_count"].get<int>(), 3) << input;
    EXPECT_GE(rooms["correct_share"].get<double>(), 0.93) << input;
    EXPECT_GT(Iou(ev, "ceiling"), 0.95) << input;
  }
}

// Kinect sweeps of the house's two rooms without origins: the far floor and
// ceiling 4-5 m away, too sparse for the outlier removal, and the eaves seen
// through the north windows (a roof underside, 41 deg, outside the walls) are
// floor and ceiling. Measured: floor 0.963 -> 0.988 and ceiling 0.940 ->
// 0.952 (outlier-dropped points labelled) -> 0.994 (eaves kept as ceiling).
TEST(IfcBuildings, RevitHouseKinectFarSlabsAndEaves) {
  const Scan s = Simulated("Ifc4_SampleHouse.ifc", "0", 2, "house_kinect", "kinect");
  if (s.ply.empty()) GTEST_SKIP() << "IFC scenes unavailable";
  const nlohmann::json ev = ConvertAndEvaluate(s, s.xyz, "xyz");
  std::printf("kinect xyz: IoU floor %.3f ceiling %.3f wall %.3f\n", Iou(ev, "floor"),
              Iou(ev, "ceiling"), Iou(ev, "wall"));
  EXPECT_GT(Iou(ev, "floor"), 0.975);
  EXPECT_GT(Iou(ev, "ceiling"), 0.975);
  EXPECT_GT(Iou(ev, "wall"), 0.95);
}

// The same house with every door closed: the exterior double door's leaf is
// recessed 7 cm in a 29 cm wall, the two inner doors' leaves are flush with
// one face and framed by a lining standing 1-3 cm proud of it (found by the
// trim rule), recessed 9.5 cm on the other.
TEST(IfcBuildings, RevitHouseClosedDoorsFound) {
  const Scan s = Simulated("Ifc4_SampleHouse.ifc", "0", 0, "house_closed", "tls", "closed");
  if (s.ply.empty()) GTEST_SKIP() << "IFC scenes unavailable";
  for (const std::string& input : {s.ply, s.xyz}) {
    const nlohmann::json ev = ConvertAndEvaluate(s, input, input == s.ply ? "ply" : "xyz");
    const auto& d = ev["openings"]["door"];
    std::printf("%s: closed doors %d of %d found, precision %.2f; IoU wall %.3f\n", input.c_str(),
                d["tp"].get<int>(), d["truth_count"].get<int>(), d["precision"].get<double>(),
                Iou(ev, "wall"));
    EXPECT_EQ(d["tp"].get<int>(), 3) << input;
    if (input == s.ply) {
      EXPECT_EQ(d["precision"].get<double>(), 1.0) << input;
      EXPECT_GT(Iou(ev, "wall"), 0.9) << input;
    } else {
      // Without origins two false doors remain (measured 0.60): a closed
      // "door" beside the inner door (found by the leaf rule before the trim
      // rule existed) and a window above a piano grown to the floor.
      EXPECT_GE(d["precision"].get<double>(), 0.6) << input;
      EXPECT_GT(Iou(ev, "wall"), 0.85) << input;
    }
  }
}

}  // namespace
}  // namespace scan2bim
