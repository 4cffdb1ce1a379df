// refine-openings on the simulated frames scene: a TLS scan converted, a
// Kinect v2 capture of each window and of the door given 1 cm / 0.3 degrees
// off its pose, frames and jambs rebuilt within a few millimetres of the truth (paper 001
// section 6: mean cloud-to-mesh deformation -1 mm); the refined model read by
// glTF-Validator, assimp and web-ifc.
#include "scan2bim/pipeline/refine_openings.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <random>

#include "model_check_util.h"
#include "refine_test_util.h"
#include "scan2bim/formats/write_ply.h"
#include "scan2bim/pipeline/convert.h"
#include "scan2bim/sim/scene.h"
#include "scan2bim/sim/simulate.h"
#include "test_util.h"

namespace scan2bim {
namespace {

using nlohmann::json;

TEST(pipeline_refine_openings, WindowFramesAndDoorJambsWithinMillimetres) {
  const std::string dir = testing::TempDir("refine_openings");
  const sim::Scene scene = testing::FramesScene();
  const sim::SimulateResult scan = testing::ScanFramesTls(scene, dir + "/tls.ply");
  std::vector<std::string> dense;
  for (const char* station : {"1", "2", "3"}) {
    sim::SimulateResult r = testing::CaptureKinect2(scene, station, 5);
    // The given pose is off by 1 cm and 0.3 degrees: ICP brings it back.
    const Eigen::Affine3f off(
        Eigen::Translation3f(0.006, -0.005, 0.006) *
        Eigen::AngleAxisf(0.3f * 3.14159265f / 180, Eigen::Vector3f::UnitZ()));
    for (auto& p : r.cloud.points) p = off * p;
    dense.push_back(dir + "/k2_" + station + ".ply");
    WritePointCloudPly(dense.back(), r.cloud);
  }
  ConvertOptions co;
  co.output.formats = "obj,gltf,json";
  ConvertFile(dir + "/tls.ply", dir + "/model", co);
  RefineOptions ro;
  const json doc = RefineModelDir(dir + "/model", dense, dir + "/out", ro);
  ASSERT_TRUE(std::filesystem::exists(dir + "/out/refine.json"));
  const std::vector<testing::FrameTruth> truth = testing::WindowTruth(scan.truth);
  ASSERT_EQ(truth.size(), 2u);
  for (const json& p : doc["poses"]) EXPECT_EQ(p["method"], "given") << p.dump(1);
  const int refined = testing::CheckRefined(doc, truth);
  EXPECT_EQ(refined, 3);

  // A partial view (as paper 001 4.2.1, one corner of the frame): the sides
  // not seen take the TLS opening's edges, the frame profile is measured.
  sim::Scene corner = scene;
  sim::SceneStation st;
  st.position = {1.3, 0.9, 1.2};
  st.yaw_deg = -110;
  st.kinect_tilt_deg = {-15};
  corner.stations.push_back(st);
  WritePointCloudPly(
      dir + "/corner.ply",
      testing::CaptureKinect2(corner, std::to_string(corner.stations.size() - 1), 1).cloud);
  const json part = RefineModelDir(dir + "/model", {dir + "/corner.ply"}, dir + "/out_corner", ro);
  ASSERT_EQ(part["openings"].size(), 1u);
  const json& o = part["openings"][0];
  ASSERT_TRUE(o["ok"].get<bool>()) << o.dump(1);
  EXPECT_NE(o["reason"].get<std::string>().find("partial view"), std::string::npos);
  EXPECT_NEAR(o["width_m"].get<double>(), 1.2, 0.015);  // one side from the TLS
  EXPECT_NEAR(o["frame_bar_m"].get<double>(), 0.06, 0.004);
  EXPECT_NEAR(o["frame_depth_m"].get<double>(), 0.07, 0.006);
  EXPECT_NEAR(o["frame_offset_m"].get<double>(), 0.10, 0.004);
}

// Region growing and MLESAC under the orthogonality constraint (paper 001
// 5.2) on captures with 3% flying pixels (depths moved along their rays,
// seeded): either way every opening within the same millimetres of the
// truth.
TEST(pipeline_refine_openings, RegionAndMlesacPlanesWithFlyingPixels) {
  const std::string dir = testing::TempDir("refine_flying");
  const sim::Scene scene = testing::FramesScene();
  const sim::SimulateResult scan = testing::ScanFramesTls(scene, dir + "/tls.ply");
  std::vector<std::string> dense;
  std::mt19937 rng(7);
  for (const char* station : {"1", "2", "3"}) {
    sim::SimulateResult r = testing::CaptureKinect2(scene, station, 11);
    // Flying pixels: 3% of the depths moved along their ray by up to +-50%.
    std::uniform_real_distribution<float> scale(0.5f, 1.5f);
    std::uniform_int_distribution<size_t> pick(0, r.cloud.size() - 1);
    for (size_t k = 0; k < r.cloud.size() * 3 / 100; ++k) {
      const size_t i = pick(rng);
      const Eigen::Vector3f* o = r.cloud.OriginOf(i);
      ASSERT_NE(o, nullptr);
      r.cloud.points[i] = *o + scale(rng) * (r.cloud.points[i] - *o);
    }
    dense.push_back(dir + "/k2_" + station + ".ply");
    WritePointCloudPly(dense.back(), r.cloud);
  }
  ConvertOptions co;
  co.output.formats = "json";
  ConvertFile(dir + "/tls.ply", dir + "/model", co);
  for (const char* planes : {"region", "mlesac"}) {
    RefineOptions ro;
    ro.planes = planes;
    const json doc = RefineModelDir(dir + "/model", dense, dir + "/out_" + planes, ro);
    EXPECT_EQ(testing::CheckRefined(doc, testing::WindowTruth(scan.truth)), 3) << planes;
  }
}

// The refined model read by independent clients: glTF-Validator (glTF and
// GLB), assimp (OBJ and GLB: one mesh per element, the rebuilt frames
// included) and web-ifc (every check of scripts/check_ifc.mjs, one IfcWindow
// / IfcDoor per opening). Skipped when a tool is not installed.
TEST(pipeline_refine_openings, RefinedModelPassesTheValidatorAssimpAndWebIfc) {
  const std::string dir = testing::TempDir("refine_clients");
  const sim::Scene scene = testing::FramesScene();
  testing::ScanFramesTls(scene, dir + "/tls.ply");
  WritePointCloudPly(dir + "/k2.ply", testing::CaptureKinect2(scene, "1", 5).cloud);
  ConvertOptions co;
  co.output.formats = "obj,gltf,glb,ifc,json";
  ConvertFile(dir + "/tls.ply", dir + "/model", co);
  const json doc = RefineModelDir(dir + "/model", {dir + "/k2.ply"}, dir + "/out", RefineOptions());
  ASSERT_GE(doc["refined"].get<int>(), 1) << doc.dump(1);
  const json report = testing::ReadJsonFile(dir + "/out/report.json");
  const json& counts = report["element_counts"];
  const int elements = [&] {
    int n = 0;
    for (const auto& [cls, c] : counts.items()) n += c.get<int>();
    return n;
  }();
  int checked = 0;
  const std::string validator =
      std::string(SCAN2BIM_SOURCE_DIR) + "/tools/node/node_modules/gltf-validator";
  if (std::filesystem::exists(validator)) {
    for (const char* f : {"/out/model.gltf", "/out/model.glb"}) {
      const std::string cmd = "node " + std::string(SCAN2BIM_SOURCE_DIR) +
                              "/tests/formats/validate_gltf.js " + validator + " " + dir + f;
      EXPECT_EQ(std::system(cmd.c_str()), 0) << "glTF-Validator reported errors in " << f;
    }
    ++checked;
  }
  std::string why;
  for (const char* f : {"/out/model.obj", "/out/model.glb"}) {
    why.clear();
    const std::string info = testing::AssimpInfo(dir + f, &why);
    if (why == "assimp not installed") break;
    ASSERT_TRUE(why.empty()) << why;
    const std::string key = "Meshes:";
    const size_t at = info.find(key);
    ASSERT_NE(at, std::string::npos) << info;
    EXPECT_GE(std::stoi(info.substr(at + key.size())), elements) << f << "\n" << info;
    ++checked;
  }
  why.clear();
  const std::string web_ifc = testing::WebIfcOrWhy(&why);
  if (!web_ifc.empty()) {
    int rc = 0;
    const json check = testing::CheckIfc(web_ifc, dir + "/out", &rc);
    EXPECT_EQ(rc, 0) << check["errors"].dump(1);
    EXPECT_TRUE(check["errors"].empty()) << check["errors"].dump(1);
    EXPECT_EQ(check["counts"]["IFCWINDOW"], counts.value("window", 0));
    EXPECT_EQ(check["counts"]["IFCDOOR"], counts.value("door", 0));
    ++checked;
  }
  if (!checked) GTEST_SKIP() << "no validator, assimp or web-ifc installed";
}

}  // namespace
}  // namespace scan2bim
