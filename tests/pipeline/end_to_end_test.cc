// The bundled apartment: simulate, convert, write, evaluate - and check that
// the evaluation's numbers are consistent with the labels written.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "scan2bim/eval/evaluate.h"
#include "scan2bim/formats/read_cloud.h"
#include "scan2bim/formats/write_ply.h"
#include "scan2bim/pipeline/convert.h"
#include "scan2bim/sim/scene.h"
#include "scan2bim/sim/simulate.h"
#include "test_util.h"

namespace scan2bim {
namespace {

TEST(EndToEndTest, SimulatedApartmentConvertedAndEvaluated) {
  namespace fs = std::filesystem;
  std::string dir = testing::TempDir("e2e");
  sim::Scene scene = sim::LoadScene(std::string(SCAN2BIM_SOURCE_DIR) + "/samples/apartment.json");
  sim::SimulateOptions so;
  so.tls_step_deg = 0.6;
  sim::SimulateResult scan = sim::Simulate(scene, so);
  std::string scan_path = dir + "/scan.ply";
  WritePointCloudPly(scan_path, scan.cloud);
  std::ofstream(dir + "/scan.truth.json") << scan.truth.dump();

  ConvertResult r = ConvertFile(scan_path, dir + "/result", ConvertOptions());
  ASSERT_TRUE(fs::exists(dir + "/result/labels.ply"));
  ASSERT_TRUE(fs::exists(dir + "/result/report.json"));

  nlohmann::json ev = eval::EvaluateFiles(dir + "/result", {scan_path}, eval::EvaluateOptions());
  const auto& pts = ev["points"];
  ASSERT_EQ(pts["count"].get<size_t>(), scan.cloud.size());

  // The confusion matrix is the one of the labels written and the truth.
  const auto& truth = scan.cloud.int_fields.at("class");
  std::vector<std::vector<size_t>> m(kNumPointClasses, std::vector<size_t>(kNumPointClasses, 0));
  for (size_t i = 0; i < truth.size(); ++i) ++m[truth[i]][r.point_class[i]];
  for (int t = 0; t < kNumPointClasses; ++t)
    for (int p = 0; p < kNumPointClasses; ++p)
      EXPECT_EQ(pts["confusion"][t][p].get<size_t>(), m[t][p]) << t << "," << p;
  for (const char* name : {"floor", "ceiling", "wall"}) {
    const auto& c = pts["per_class"][name];
    double tp = c["tp"], fp = c["fp"], fn = c["fn"];
    EXPECT_NEAR(c["precision"].get<double>(), tp / (tp + fp), 1e-12);
    EXPECT_NEAR(c["recall"].get<double>(), tp / (tp + fn), 1e-12);
    // Structure of a five-room apartment with clutter is found.
    EXPECT_GT(c["f1"].get<double>(), 0.9) << name;
  }
  // Door and window points (frames, reveals, leaves) are labelled as such.
  EXPECT_GT(pts["per_class"]["door"]["precision"].get<double>(), 0.8);
  EXPECT_GT(pts["per_class"]["window"]["f1"].get<double>(), 0.9);
  EXPECT_GT(pts["per_class"]["door"]["recall"].get<double>(), 0.7);
  // Every door (open, ajar, closed and recessed, the one hidden by its own
  // leaf) and window, sized within 3 cm (median).
  const auto& openings = ev["openings"];
  for (const char* cls : {"door", "window"}) {
    const auto& o = openings[cls];
    std::printf("%s: P %.3f R %.3f median |dw| %.3f |dh| %.3f; points P %.3f R %.3f\n", cls,
                o["precision"].get<double>(), o["recall"].get<double>(),
                o["median_abs_width_error_m"].get<double>(),
                o["median_abs_height_error_m"].get<double>(),
                pts["per_class"][cls]["precision"].get<double>(),
                pts["per_class"][cls]["recall"].get<double>());
    EXPECT_GE(o["precision"].get<double>(), 0.95) << cls;
    EXPECT_GE(o["recall"].get<double>(), 0.95) << cls;
    EXPECT_LT(o["median_abs_width_error_m"].get<double>(), 0.03) << cls;
    EXPECT_LT(o["median_abs_height_error_m"].get<double>(), 0.03) << cls;
  }

  // The model: walls within 2 cm (median) of the truth; every room found.
  const auto& walls = ev["walls"];
  EXPECT_GT(walls["completeness"].get<double>(), 0.9);
  EXPECT_GT(walls["correctness"].get<double>(), 0.95);
  EXPECT_LT(std::abs(walls["median_abs_length_error_m"].get<double>()), 0.02);
  EXPECT_LT(std::abs(walls["median_abs_height_error_m"].get<double>()), 0.02);
  EXPECT_LT(std::abs(walls["median_abs_thickness_error_m"].get<double>()), 0.02);
  const auto& rooms = ev["rooms"];
  EXPECT_EQ(rooms["found_count"].get<int>(), 5);
  EXPECT_GE(rooms["correct_share"].get<double>(), 0.97);
  fs::remove_all(dir);
}

// The same apartment from a Kinect v1 (tilt sweeps at each station, range^2
// noise, y-down camera frames merged): the living-room door is seen only above
// the foot of its open leaf, like a window; the leaf, hinged at its jamb and as
// high, makes it a door. The corridor-end door, hidden by clutter on both
// jambs, is missed; nothing is invented.
TEST(EndToEndTest, KinectApartmentOpenings) {
  std::string dir = testing::TempDir("e2e_kinect");
  sim::Scene scene = sim::LoadScene(std::string(SCAN2BIM_SOURCE_DIR) + "/samples/apartment.json");
  sim::SimulateOptions so;
  so.sensor = "kinect";
  so.kinect_pixel_stride = scene.simulate["kinect_pixel_stride"];  // as the CLI does
  sim::SimulateResult scan = sim::Simulate(scene, so);
  std::string scan_path = dir + "/scan.ply";
  WritePointCloudPly(scan_path, scan.cloud);
  std::ofstream(dir + "/scan.truth.json") << scan.truth.dump();
  ConvertFile(scan_path, dir + "/result", ConvertOptions());
  nlohmann::json ev = eval::EvaluateFiles(dir + "/result", {scan_path}, eval::EvaluateOptions());
  const auto& doors = ev["openings"]["door"];
  const auto& windows = ev["openings"]["window"];
  std::printf("kinect doors: P %.3f R %.3f, windows: P %.3f R %.3f\n",
              doors["precision"].get<double>(), doors["recall"].get<double>(),
              windows["precision"].get<double>(), windows["recall"].get<double>());
  EXPECT_EQ(doors["precision"].get<double>(), 1.0);
  EXPECT_GE(doors["recall"].get<double>(), 0.8);
  EXPECT_EQ(windows["precision"].get<double>(), 1.0);
  EXPECT_EQ(windows["recall"].get<double>(), 1.0);
  bool living_door = false;
  for (const auto& m : doors["matches"]) living_door |= m["truth"] == "door_000";
  EXPECT_TRUE(living_door) << "the door behind its own leaf";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace scan2bim
