// Simulated Kinect v1 room sweeps written without sensor origins (as a bare
// x y z file would be read), and point IoU of the stages' labels against the
// simulator's truth.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "scan2bim/sim/scene.h"
#include "scan2bim/sim/simulate.h"
#include "scan2bim/stages/classify.h"
#include "scan2bim/stages/detect_frame.h"
#include "scan2bim/stages/detect_planes.h"
#include "scan2bim/stages/preprocess.h"

namespace scan2bim::testing {

inline sim::Scene Sample(const std::string& name) {
  return sim::LoadScene(std::string(SCAN2BIM_SOURCE_DIR) + "/samples/" + name + ".json");
}

// Kinect tilt/pan sweeps of every station (every `stride`-th pixel).
inline PointCloud KinectSweeps(const sim::Scene& scene, int seed, int stride = 6) {
  sim::SimulateOptions so;
  so.sensor = "kinect";
  so.seed = seed;
  so.kinect_pixel_stride = stride;
  return sim::Simulate(scene, so).cloud;
}

// Kinect v1 depth is quantised in disparity: steps of `step_per_m` in 1/range
// (0.0028 / m: 4.5 cm at 4 m, 7 cm at 5 m), along the rays from each station.
inline void QuantiseDisparity(double step_per_m, PointCloud* c) {
  for (size_t i = 0; i < c->size(); ++i) {
    const Eigen::Vector3d o = c->OriginOf(i)->cast<double>();
    const Eigen::Vector3d d = c->points[i].cast<double>() - o;
    const double r = d.norm();
    const double q = std::round(1.0 / r / step_per_m) * step_per_m;
    c->points[i] = (o + d * (1.0 / q / r)).cast<float>();
  }
}

// Keeps the points of one station (one room), or all for station < 0.
inline PointCloud Station(const PointCloud& c, int station) {
  if (station < 0) return c;
  PointCloud out = c;
  out.points.clear();
  out.origin_index.clear();
  for (auto& [name, v] : out.int_fields) v.clear();
  const auto& st = c.int_fields.at("station");
  for (size_t i = 0; i < c.size(); ++i) {
    if (st[i] != station) continue;
    out.points.push_back(c.points[i]);
    if (!c.origin_index.empty()) out.origin_index.push_back(c.origin_index[i]);
    for (auto& [name, v] : out.int_fields) v.push_back(c.int_fields.at(name)[i]);
  }
  return out;
}

// The cloud as a bare x y z file gives it: no sensor origins, moved by a rigid
// transform (`up` = where the scene's z goes in the file frame).
inline PointCloud Bare(PointCloud c, double yaw_deg, const Eigen::Vector3d& shift,
                       const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ()) {
  const Eigen::Matrix3d r =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), up).toRotationMatrix() *
      Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (auto& p : c.points) p = (r * p.cast<double>() + shift).cast<float>();
  c.sensor_origins.clear();
  c.origin_index.clear();
  return c;
}

struct ClassIoU {
  double floor = 0, ceiling = 0, wall = 0;
  Eigen::Vector3d up = Eigen::Vector3d::Zero();  // detected, file frame
  size_t walls = 0;                              // wall planes
};

// Frame, preprocess, planes and classify; every input point takes the class
// of the plane its voxel joined. Door and window points (leaves, frames,
// reveals: the openings stage labels them) are left out of the scores.
inline ClassIoU StageIoU(const PointCloud& cloud, const PlaneOptions& po = PlaneOptions()) {
  const FrameResult fr = DetectFrame(cloud, FrameOptions());
  const WorkingCloud wc = Preprocess(cloud, fr.frame, PreprocessOptions());
  std::vector<Plane> planes = DetectPlanes(wc, po);
  ClassifyPlanes(wc, ClassifyOptions(), &planes);
  std::vector<PointClass> cls(wc.size(), PointClass::kOther);
  ClassIoU r;
  for (const Plane& p : planes) {
    for (int32_t i : p.inliers) cls[i] = p.cls;
    for (int32_t i : p.band) cls[i] = p.cls;
    r.walls += p.cls == PointClass::kWall;
  }
  const auto& truth = cloud.int_fields.at("class");
  auto iou = [&](PointClass c) {
    size_t tp = 0, fp = 0, fn = 0;
    for (size_t i = 0; i < cloud.size(); ++i) {
      if (truth[i] == static_cast<int32_t>(PointClass::kDoor) ||
          truth[i] == static_cast<int32_t>(PointClass::kWindow))
        continue;
      const PointClass pred = wc.of_input[i] >= 0 ? cls[wc.of_input[i]] : PointClass::kOther;
      const bool t = truth[i] == static_cast<int32_t>(c), p = pred == c;
      tp += t && p;
      fp += !t && p;
      fn += t && !p;
    }
    return tp ? static_cast<double>(tp) / static_cast<double>(tp + fp + fn) : 0.0;
  };
  r.floor = iou(PointClass::kFloor);
  r.ceiling = iou(PointClass::kCeiling);
  r.wall = iou(PointClass::kWall);
  r.up = fr.frame.up_in_file;
  return r;
}

}  // namespace scan2bim::testing
