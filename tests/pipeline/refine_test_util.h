// Shared by the refine-openings tests: the simulated frames scene, its TLS
// scan and Kinect v2 captures, its window truth and the accuracy checks of a
// refine.json document against it.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scan2bim/formats/write_ply.h"
#include "scan2bim/sim/scene.h"
#include "scan2bim/sim/simulate.h"

namespace scan2bim::testing {

inline sim::Scene FramesScene() {
  return sim::LoadScene(std::string(SCAN2BIM_SOURCE_DIR) + "/samples/frames.json");
}

// The frames scene's TLS scan (station 0 at 0.5 degrees), written to `ply`.
inline sim::SimulateResult ScanFramesTls(const sim::Scene& scene, const std::string& ply) {
  sim::SimulateOptions tls;
  tls.tls_step_deg = 0.5;
  tls.stations = "0";
  sim::SimulateResult scan = sim::Simulate(scene, tls);
  WritePointCloudPly(ply, scan.cloud);
  return scan;
}

// A Kinect v2 capture from `station` with noise seed `seed`, written off its
// pose by a seeded motion of m metres and deg degrees (truth "pose_error").
inline sim::SimulateResult CaptureKinect2(const sim::Scene& scene, const std::string& station,
                                          uint64_t seed, double m = 0, double deg = 0) {
  sim::SimulateOptions k2;
  k2.sensor = "kinect2";
  k2.stations = station;
  k2.seed = seed;
  k2.pose_error_m = m;
  k2.pose_error_deg = deg;
  return sim::Simulate(scene, k2);
}

struct FrameTruth {
  Eigen::Vector3d center;
  double width, height, bar, depth, offset;
};

inline std::vector<FrameTruth> WindowTruth(const nlohmann::json& truth) {
  std::vector<FrameTruth> out;
  for (const nlohmann::json& e : truth["elements"]) {
    if (e["class"] != "window") continue;
    const nlohmann::json& d = e["detail"];
    FrameTruth t;
    t.center = Eigen::Vector3d(e["center"][0].get<double>(), e["center"][1].get<double>(),
                               e["center"][2].get<double>());
    t.width = e["width"].get<double>();
    t.height = e["height"].get<double>() - d["sill_thickness_m"].get<double>();
    t.bar = d["frame_bar_m"].get<double>();
    t.depth = d["frame_depth_m"].get<double>();
    t.offset = d["frame_offset_m"].get<double>();
    if (d["sill_thickness_m"].get<double>() > 0)
      t.center.z() += 0.5 * d["sill_thickness_m"].get<double>();
    out.push_back(t);
  }
  return out;
}

// Every opening of `doc` refined: the door's clear size and jamb depth, each
// window's width, height, frame bar, depth and offset within millimetres of
// the truth (4 mm, depth 6 mm), cloud-to-mesh RMS below 3 mm. Returns how
// many openings were checked.
inline int CheckRefined(const nlohmann::json& doc, const std::vector<FrameTruth>& truth) {
  int refined = 0;
  for (const nlohmann::json& o : doc["openings"]) {
    EXPECT_TRUE(o["ok"].get<bool>()) << o.dump(1);
    if (!o["ok"].get<bool>()) continue;
    if (o["id"] == "door_000") {  // 25 mm linings in a 0.9 x 2.05 m doorway of a 30 cm wall
      ++refined;
      EXPECT_NEAR(o["width_m"].get<double>(), 0.85, 0.004);
      EXPECT_NEAR(o["height_m"].get<double>(), 2.025, 0.004);
      EXPECT_NEAR(o["reveal_depth_m"].get<double>(), 0.30, 0.006);
      EXPECT_LT(o["cloud_to_mesh_rms_mm"].get<double>(), 3.0);
      continue;
    }
    Eigen::Vector3d origin, u;
    for (int k = 0; k < 3; ++k) {
      origin[k] = o["local_frame"]["origin"][k].get<double>();
      u[k] = o["local_frame"]["u"][k].get<double>();
    }
    const double w = o["width_m"].get<double>(), h = o["height_m"].get<double>();
    const Eigen::Vector3d c = origin + 0.5 * w * u + Eigen::Vector3d(0, 0, 0.5 * h);
    const FrameTruth* t = nullptr;
    for (const FrameTruth& x : truth)
      if ((x.center.head<2>() - c.head<2>()).norm() < 0.4) t = &x;
    EXPECT_NE(t, nullptr) << o.dump(1);
    if (!t) continue;
    ++refined;
    EXPECT_LT(o["registration"]["shift_m"].get<double>(), 0.05);
    EXPECT_NEAR(w, t->width, 0.004) << o["id"];
    EXPECT_NEAR(h, t->height, 0.004) << o["id"];
    EXPECT_NEAR(o["frame_bar_m"].get<double>(), t->bar, 0.004) << o["id"];
    EXPECT_NEAR(o["frame_depth_m"].get<double>(), t->depth, 0.006) << o["id"];
    EXPECT_NEAR(o["frame_offset_m"].get<double>(), t->offset, 0.004) << o["id"];
    EXPECT_LT(std::abs(o["cloud_to_mesh_mean_mm"].get<double>()), 1.5) << o["id"];
    EXPECT_LT(o["cloud_to_mesh_rms_mm"].get<double>(), 3.0) << o["id"];
  }
  return refined;
}

}  // namespace scan2bim::testing
