// refine-openings without a usable given pose (paper 001 section 4: a coarse
// registration before ICP): Kinect v2 captures 20 cm / 10 degrees off their
// pose are aligned automatically near the opening they see, or from 4+ point
// pairs, and the frames come out as accurate as from the given pose; a cloud
// that matches no opening is refused naming its file.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <random>

#include "refine_test_util.h"
#include "scan2bim/core/error.h"
#include "scan2bim/formats/write_ply.h"
#include "scan2bim/pipeline/convert.h"
#include "scan2bim/pipeline/refine_openings.h"
#include "scan2bim/sim/scene.h"
#include "scan2bim/sim/simulate.h"
#include "test_util.h"

namespace scan2bim {
namespace {

using Eigen::Matrix4d;
using nlohmann::json;

Matrix4d FromRows(const json& rows) {
  Matrix4d T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = rows[r][c].get<double>();
  return T;
}

Matrix4d FromFlat(const json& v) {
  Matrix4d T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = v[4 * r + c].get<double>();
  return T;
}

class RefineAlign : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(testing::TempDir("refine_align"));
    scene_ = new sim::Scene(testing::FramesScene());
    const sim::SimulateResult scan = testing::ScanFramesTls(*scene_, *dir_ + "/tls.ply");
    truth_ = new std::vector<testing::FrameTruth>(testing::WindowTruth(scan.truth));
    ConvertOptions co;
    co.output.formats = "json";
    ConvertFile(*dir_ + "/tls.ply", *dir_ + "/model", co);
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete scene_;
    delete truth_;
  }
  // A Kinect v2 capture from `station` written off its pose by the given
  // shift and angle (seeded), *error = the motion applied.
  static std::string Capture(const sim::Scene& scene, int station, double m, double deg,
                             uint64_t seed, Matrix4d* error) {
    const sim::SimulateResult r =
        testing::CaptureKinect2(scene, std::to_string(station), seed, m, deg);
    *error = r.truth.contains("pose_error") ? FromRows(r.truth["pose_error"]["transform"])
                                            : Matrix4d::Identity();
    const std::string path =
        *dir_ + "/k2_" + std::to_string(station) + "_" + std::to_string(seed) + ".ply";
    WritePointCloudPly(path, r.cloud);
    return path;
  }
  static std::string* dir_;
  static sim::Scene* scene_;
  static std::vector<testing::FrameTruth>* truth_;
};
std::string* RefineAlign::dir_ = nullptr;
sim::Scene* RefineAlign::scene_ = nullptr;
std::vector<testing::FrameTruth>* RefineAlign::truth_ = nullptr;

// The pose found (coarse or pairs, then ICP per opening) undoes the error:
// residual at the opening in millimetres and hundredths of a degree.
void ExpectPoseRecovered(const json& doc, const std::vector<Matrix4d>& errors) {
  ASSERT_EQ(doc["poses"].size(), errors.size());
  for (const json& o : doc["openings"]) {
    if (!o["ok"].get<bool>()) continue;
    // The cloud that covers this opening: the pose that matched it.
    for (size_t k = 0; k < errors.size(); ++k) {
      const json& p = doc["poses"][k];
      if (p.value("opening", -1) != o["opening"].get<int>()) continue;
      const Matrix4d total =
          FromFlat(o["registration"]["transform"]) * FromFlat(p["transform"]) * errors[k];
      Eigen::Vector3d at;
      for (int i = 0; i < 3; ++i) at[i] = o["local_frame"]["origin"][i].get<double>();
      const Eigen::Vector3d moved = total.topLeftCorner<3, 3>() * at + total.topRightCorner<3, 1>();
      EXPECT_LT((moved - at).norm(), 0.004) << o["id"];
      EXPECT_LT(Eigen::AngleAxisd(Eigen::Matrix3d(total.topLeftCorner<3, 3>())).angle() * 180 /
                    3.14159265358979,
                0.3)
          << o["id"];
    }
  }
}

TEST_F(RefineAlign, CloudsFarOffTheirPoseAlignedAutomatically) {
  std::vector<std::string> dense;
  std::vector<Matrix4d> errors;
  // Each capture sees one opening: window_000 (1.2 x 1.3 m), window_001
  // (1.0 x 1.2 m, its capture fitted inside window_000's hole before the
  // intrusion test) and the open door (the next room seen through it).
  for (int st : {1, 2, 3}) {
    Matrix4d e;
    dense.push_back(Capture(*scene_, st, 0.2, 10, 10 + st, &e));
    errors.push_back(e);
  }
  RefineOptions ro;
  ro.align = "auto";
  const json doc = RefineModelDir(*dir_ + "/model", dense, *dir_ + "/out_auto", ro);
  for (const json& p : doc["poses"]) {
    EXPECT_EQ(p["method"], "coarse") << p.dump(1);
    EXPECT_GT(p["score"].get<double>(), p["given_score"].get<double>()) << p.dump(1);
  }
  ASSERT_EQ(doc["poses"].size(), 3u);
  EXPECT_EQ(doc["poses"][0]["opening_id"], "window_000");
  EXPECT_EQ(doc["poses"][1]["opening_id"], "window_001");
  EXPECT_EQ(doc["poses"][2]["opening_id"], "door_000");
  EXPECT_EQ(testing::CheckRefined(doc, *truth_), 3);
  ExpectPoseRecovered(doc, errors);
}

TEST_F(RefineAlign, CorrespondencesGiveThePose) {
  Matrix4d e;
  const std::string cloud = Capture(*scene_, 1, 0.25, 12, 7, &e);
  // Six points picked on window_000 (1.2 x 1.3 m, sill 0.9 m, wall y = 0) and
  // around it, in TLS coordinates, and where they lie in the moved cloud,
  // each picked 3 mm off (seeded).
  const std::vector<Eigen::Vector3d> tls_pts = {{1.0, 0, 0.9}, {2.2, 0, 0.9},    {2.2, 0, 2.2},
                                                {1.0, 0, 2.2}, {1.0, -0.1, 1.5}, {1.6, 0, 0.5}};
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0, 0.003);
  const std::string pairs = *dir_ + "/pairs.txt";
  {
    std::ofstream f(pairs);
    f << "# FROM TO xs ys zs xd yd zd\n";
    for (const Eigen::Vector3d& d : tls_pts) {
      const Eigen::Vector3d s = e.topLeftCorner<3, 3>() * d + e.topRightCorner<3, 1>() +
                                Eigen::Vector3d(g(rng), g(rng), g(rng));
      f << "1 0 " << s.x() << " " << s.y() << " " << s.z() << " " << d.x() << " " << d.y() << " "
        << d.z() << "\n";
    }
  }
  const json doc =
      RefineModelDir(*dir_ + "/model", {cloud}, *dir_ + "/out_pairs", RefineOptions(), pairs);
  ASSERT_EQ(doc["poses"].size(), 1u);
  EXPECT_EQ(doc["poses"][0]["method"], "correspondences");
  EXPECT_EQ(doc["poses"][0]["pairs"], 6);
  EXPECT_LT(doc["poses"][0]["pairs_rms_m"].get<double>(), 0.006);
  ASSERT_EQ(doc["openings"].size(), 1u);
  EXPECT_EQ(testing::CheckRefined(doc, *truth_), 1);

  // A mistyped pair (20 cm off) fails the residual check, naming the cloud.
  {
    std::ofstream f(pairs, std::ios::app);
    const Eigen::Vector3d s =
        e.topLeftCorner<3, 3>() * Eigen::Vector3d(1.6, 0, 2.4) + e.topRightCorner<3, 1>();
    f << "1 0 " << s.x() << " " << s.y() << " " << s.z() << " 1.6 0 2.6\n";
  }
  try {
    RefineModelDir(*dir_ + "/model", {cloud}, *dir_ + "/out_bad", RefineOptions(), pairs);
    ADD_FAILURE() << "a 20 cm pair error was accepted";
  } catch (const Error& err) {
    EXPECT_EQ(err.file(), cloud);
    EXPECT_NE(err.cause().find("pair 7"), std::string::npos) << err.what();
  }
}

TEST_F(RefineAlign, CloudMatchingNoOpeningIsRefused) {
  // A capture of the room's far corner (no opening in view), off its pose.
  sim::Scene scene = *scene_;
  sim::SceneStation st;
  st.position = {3.6, 2.7, 1.3};
  st.yaw_deg = 45;
  scene.stations.push_back(st);
  Matrix4d e;
  const std::string cloud =
      Capture(scene, static_cast<int>(scene.stations.size()) - 1, 0.2, 10, 3, &e);
  try {
    RefineOptions ro;
    ro.align = "auto";
    RefineModelDir(*dir_ + "/model", {cloud}, *dir_ + "/out_none", ro);
    ADD_FAILURE() << "a cloud of a blank corner was aligned";
  } catch (const Error& err) {
    EXPECT_EQ(err.file(), cloud) << err.what();
    EXPECT_EQ(err.stage(), "refine-openings");
  }
}

}  // namespace
}  // namespace scan2bim
