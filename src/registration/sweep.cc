#include "scan2bim/registration/sweep.h"

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "internal/kdtree.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/math.h"
#include "scan2bim/core/options.h"

namespace scan2bim {
// The registration module's private helpers (src/registration/internal/).
namespace reg = registration::internal;

namespace {

std::string Resolve(const std::string& list, const std::string& file) {
  if (file.empty() || file[0] == '/') return file;
  const size_t slash = list.rfind('/');
  return slash == std::string::npos ? file : list.substr(0, slash + 1) + file;
}
}  // namespace

void SweepOptions::Check() const { CheckOptionRanges("sweep", *this); }

Eigen::Matrix4d SweepPose(double tilt_deg, double pan_deg, double L) {
  // Optical frame (y down): looking up by theta is a rotation about +x by
  // +theta (forward z -> (0, -sin, cos)). The tilt axis lies L below the
  // camera centre, at a = (0, L, 0) in both frames: p_ref = a + Rx (p - a)
  // (eqs. 1-4: displacement L(1 - cos) along y, L sin along z).
  const Eigen::Matrix3d Rx =
      Eigen::AngleAxisd(tilt_deg * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d a(0, L, 0);
  Eigen::Matrix4d tilt = Eigen::Matrix4d::Identity();
  tilt.topLeftCorner<3, 3>() = Rx;
  tilt.topRightCorner<3, 1>() = a - Rx * a;
  // Pan left (counter-clockwise from above) about the down axis y is -pan (eq. 5).
  Eigen::Matrix4d pan = Eigen::Matrix4d::Identity();
  pan.topLeftCorner<3, 3>() =
      Eigen::AngleAxisd(-pan_deg * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return pan * tilt;
}

PointCloud ComposeSweep(const std::vector<SweepCapture>& captures, const SweepOptions& options) {
  options.Check();
  PointCloud out;
  std::vector<int32_t> station;
  for (size_t c = 0; c < captures.size(); ++c) {
    const SweepCapture& cap = captures[c];
    const Eigen::Matrix4d T = SweepPose(cap.tilt_deg, cap.pan_deg, options.tilt_axis_m);
    const Eigen::Matrix3f R = T.topLeftCorner<3, 3>().cast<float>();
    const Eigen::Vector3f t = T.topRightCorner<3, 1>().cast<float>();
    const Eigen::Vector3f off = cap.cloud.offset.cast<float>();
    std::vector<Eigen::Vector3f> pts;
    pts.reserve(cap.cloud.size());
    for (const auto& p : cap.cloud.points) pts.push_back(R * (p + off) + t);
    if (options.voxel_m > 0) pts = reg::VoxelDownsample(pts, options.voxel_m);
    out.points.insert(out.points.end(), pts.begin(), pts.end());
    station.insert(station.end(), pts.size(), static_cast<int32_t>(c));
    out.sensor_origins.push_back(t);  // the camera centre of this capture
  }
  out.origin_index = station;
  out.int_fields["station"] = std::move(station);
  out.format = "sweep";
  out.fields = {"x", "y", "z", "station"};
  return out;
}

std::vector<SweepEntry> ReadSweepList(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("sweep", path, "cannot open the sweep list");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::vector<SweepEntry> out;
  const size_t first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && (text[first] == '[' || text[first] == '{')) {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text);
      if (j.is_object()) j = j.at("captures");
      for (const auto& e : j) {
        SweepEntry s;
        s.file = Resolve(path, e.at("file").get<std::string>());
        s.tilt_deg = e.value("tilt_deg", 0.0);
        s.pan_deg = e.value("pan_deg", 0.0);
        out.push_back(s);
      }
    } catch (const nlohmann::json::exception& e) {
      throw Error("sweep", path, std::string("bad sweep list: ") + e.what());
    }
  } else {
    std::istringstream ls(text);
    std::string line;
    int n = 0;
    while (std::getline(ls, line)) {
      ++n;
      const size_t hash = line.find('#');
      if (hash != std::string::npos) line.resize(hash);
      std::istringstream fs(line);
      SweepEntry s;
      if (!(fs >> s.file)) continue;
      if (!(fs >> s.tilt_deg))
        throw Error("sweep", path,
                    "line " + std::to_string(n) + ": expected FILE TILT_DEG [PAN_DEG]");
      fs >> s.pan_deg;
      s.file = Resolve(path, s.file);
      out.push_back(s);
    }
  }
  if (out.empty()) throw Error("sweep", path, "the sweep list names no captures");
  return out;
}

}  // namespace scan2bim
