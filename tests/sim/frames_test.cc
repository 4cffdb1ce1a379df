// Close-range Kinect v2 captures and opening details (paper 001 ground truth):
// window frame profiles, reveals, sill boards and door linings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "scan2bim/core/error.h"
#include "scan2bim/sim/scene.h"
#include "scan2bim/sim/simulate.h"

namespace scan2bim::sim {
namespace {

using nlohmann::json;

Scene Frames() { return LoadScene(std::string(SCAN2BIM_SOURCE_DIR) + "/samples/frames.json"); }

SimulateResult Kinect2(const Scene& s, const std::string& station, uint64_t seed = 1) {
  SimulateOptions o;
  o.sensor = "kinect2";
  o.stations = station;
  o.seed = seed;
  return Simulate(s, o);
}

const json* Find(const json& truth, const std::string& id) {
  for (const json& e : truth["elements"])
    if (e["id"] == id) return &e;
  return nullptr;
}

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

TEST(sim_frames, Kinect2FrameIsOne512x424ImageWithinRange) {
  const Scene s = Frames();
  const SimulateResult r = Kinect2(s, "1");
  EXPECT_GT(r.cloud.size(), 100000u);  // the wall fills most of the 217k pixels
  EXPECT_LE(r.cloud.size(), 512u * 424u);
  ASSERT_EQ(r.cloud.sensor_origins.size(), 1u);
  const Eigen::Vector3f o = r.cloud.sensor_origins[0];
  for (const Eigen::Vector3f& p : r.cloud.points) {
    const double z = o.y() - p.y();  // camera looks along -y
    ASSERT_GE(z, 0.5 - 0.02);
    ASSERT_LE(z, 4.5 + 0.02);
  }
}

TEST(sim_frames, Kinect2DepthNoiseFollowsItsModel) {
  const Scene s = Frames();
  const SimulateResult r = Kinect2(s, "1", 3);
  // The wall face y = 0 seen from 1.6 m: sigma = 1.2 mm + 0.15 mm * 1.6^2 = 1.58 mm.
  std::vector<double> dev;
  for (const Eigen::Vector3f& p : r.cloud.points)
    if (std::abs(p.y()) < 0.02 && std::abs(p.x() - 1.6) < 0.5 && p.z() > 2.3)
      dev.push_back(std::abs(p.y()));
  ASSERT_GT(dev.size(), 2000u);
  const double sigma = 1.4826 * Median(dev);  // the face is at y = 0 exactly
  EXPECT_NEAR(sigma, 0.00158, 0.0003);
}

TEST(sim_frames, WindowFrameProfileAndTruth) {
  const Scene s = Frames();
  ASSERT_EQ(s.windows.size(), 2u);
  const SimulateResult r = Kinect2(s, "1");
  const json* w = Find(r.truth, "window_000");
  ASSERT_NE(w, nullptr);
  const json& d = (*w)["detail"];
  EXPECT_DOUBLE_EQ(d["frame_depth_m"].get<double>(), 0.07);
  EXPECT_DOUBLE_EQ(d["frame_offset_m"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(d["reveal_depth_m"].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(d["frame_bar_m"].get<double>(), 0.06);
  EXPECT_NEAR(d["local_frame"]["origin"][0].get<double>(), 1.0, 1e-9);  // 1.6 - 1.2 / 2
  EXPECT_NEAR(d["local_frame"]["origin"][2].get<double>(), 0.9, 1e-9);
  // The frame's room-side face sits 10 cm behind the wall face (y = -0.1), over
  // the bars only; reveals run from y = 0 to the frame.
  std::vector<double> face, reveal_x;
  for (const Eigen::Vector3f& p : r.cloud.points) {
    const bool in_x = p.x() > 1.0 && p.x()<2.2, in_z = p.z()> 0.95 && p.z() < 2.15;
    if (in_x && in_z && p.y() < -0.09 && p.y() > -0.11) face.push_back(p.y());
    if (p.y() < -0.01 && p.y() > -0.09 && in_z && p.x() < 1.3) reveal_x.push_back(p.x());
  }
  ASSERT_GT(face.size(), 1000u);
  EXPECT_NEAR(Median(face), -0.10, 0.0005);
  ASSERT_GT(reveal_x.size(), 200u);
  EXPECT_NEAR(Median(reveal_x), 1.0, 0.002);  // the left reveal
  // Nothing of the frame or beyond it is seen behind its depth except through the pane.
  size_t behind_bar = 0;
  for (const Eigen::Vector3f& p : r.cloud.points)
    if (p.y() < -0.175 && p.y() > -0.35 && p.x() > 1.0 && p.x() < 1.06 && p.z() > 1.0 &&
        p.z() < 2.1)
      ++behind_bar;
  EXPECT_EQ(behind_bar, 0u);
}

TEST(sim_frames, SillBoardAndDoorLining) {
  const Scene s = Frames();
  const SimulateResult rw = Kinect2(s, "2");
  const json* w = Find(rw.truth, "window_001");
  ASSERT_NE(w, nullptr);
  EXPECT_DOUBLE_EQ((*w)["detail"]["sill_depth_m"].get<double>(), 0.05);
  // The board's top at z = 0.95 + 0.025, from the frame face (x = 4.62) to 5 cm
  // in front of the wall face (x = 4.45).
  std::vector<double> top;
  for (const Eigen::Vector3f& p : rw.cloud.points)
    if (p.x() > 4.455 && p.x() < 4.6 && std::abs(p.y() - 1.8) < 0.4 &&
        std::abs(p.z() - 0.975) < 0.01)
      top.push_back(p.z());
  ASSERT_GT(top.size(), 100u);
  EXPECT_NEAR(Median(top), 0.975, 0.001);

  const SimulateResult rd = Kinect2(s, "3");
  const json* d = Find(rd.truth, "door_000");
  ASSERT_NE(d, nullptr);
  EXPECT_DOUBLE_EQ((*d)["detail"]["lining_m"].get<double>(), 0.025);
  EXPECT_NEAR((*d)["detail"]["clear_width_m"].get<double>(), 0.85, 1e-12);
  // The linings' faces at y = 1.8 -/+ (0.45 - 0.025), through the wall depth x in (-0.3, 0).
  size_t lo = 0, hi = 0;
  for (const Eigen::Vector3f& p : rd.cloud.points) {
    if (p.x() > -0.28 && p.x() < -0.02 && p.z() > 0.3 && p.z() < 1.9) {
      lo += std::abs(p.y() - 1.375) < 0.004;
      hi += std::abs(p.y() - 2.225) < 0.004;
    }
  }
  EXPECT_GT(lo + hi, 300u);
}

TEST(sim_frames, DetailsRoundTripThroughJson) {
  const Scene s = Frames();
  const Scene t = SceneFromJson(SceneToJson(s));
  EXPECT_DOUBLE_EQ(t.windows[0].frame_depth_m, 0.07);
  EXPECT_DOUBLE_EQ(t.windows[0].frame_offset_m, 0.1);
  EXPECT_DOUBLE_EQ(t.windows[1].sill_depth_m, 0.05);
  EXPECT_DOUBLE_EQ(t.windows[1].sill_thickness_m, 0.025);
  EXPECT_DOUBLE_EQ(t.doors[0].lining_m, 0.025);
  json bad = SceneToJson(s);
  bad["windows"][0]["frame_offset_m"] = 0.25;  // + 0.07 depth > 0.30 wall
  EXPECT_THROW(SceneFromJson(bad), Error);
}

}  // namespace
}  // namespace scan2bim::sim
