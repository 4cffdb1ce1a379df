// scan2bim info FILE: what a cloud holds and how scan2bim reads its frame.
#include <Eigen/Geometry>
#include <iostream>

#include "cli_options.h"
#include "commands.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/math.h"
#include "scan2bim/formats/read_cloud.h"
#include "scan2bim/stages/detect_frame.h"

namespace scan2bim::app {

namespace {

// What `info` reports about a cloud and its detected frame.
struct CloudInfo {
  std::string input;
  const PointCloud& cloud;
  FrameResult fr;
  Eigen::Vector3d mn, mx;  // bounding box in file coordinates
};

std::string Joined(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : " ") + w;
  return out;
}

nlohmann::json InfoJson(const CloudInfo& c) {
  const PointCloud& cloud = c.cloud;
  nlohmann::json j;
  j["path"] = c.input;
  j["format"] = cloud.format;
  j["points"] = cloud.size();
  j["dropped_nonfinite"] = cloud.dropped_nonfinite;
  j["fields"] = cloud.fields;
  j["organized"] = cloud.organized() ? nlohmann::json{cloud.organized_width, cloud.organized_height}
                                     : nlohmann::json(nullptr);
  j["bbox_min"] = {c.mn.x(), c.mn.y(), c.mn.z()};
  j["bbox_max"] = {c.mx.x(), c.mx.y(), c.mx.z()};
  j["units"] = c.fr.frame.units;
  j["units_reason"] = c.fr.units_reason;
  j["up_axis"] = c.fr.frame.up_axis;
  const Eigen::Vector3d& up = c.fr.frame.up_in_file;
  j["up"] = {up.x(), up.y(), up.z()};
  j["up_reason"] = c.fr.up_reason;
  j["median_spacing"] = c.fr.median_spacing;
  j["sensor_origins"] = cloud.sensor_origins.size();
  j["scans"] = nlohmann::json::array();
  for (const ScanInfo& s : cloud.scans) {
    const Eigen::Quaterniond q(Eigen::Matrix3d(s.pose.topLeftCorner<3, 3>()));
    j["scans"].push_back({{"name", s.name},
                          {"points", s.points},
                          {"records", s.records},
                          {"position", {s.pose(0, 3), s.pose(1, 3), s.pose(2, 3)}},
                          {"rotation_wxyz", {q.w(), q.x(), q.y(), q.z()}},
                          {"fields", s.fields}});
  }
  j["warnings"] = cloud.warnings;
  return j;
}

void PrintInfo(const CloudInfo& c) {
  const PointCloud& cloud = c.cloud;
  const Frame& frame = c.fr.frame;
  std::printf("file:        %s (%s)\n", c.input.c_str(), cloud.format.c_str());
  std::printf("points:      %zu (%zu non-finite dropped)\n", cloud.size(), cloud.dropped_nonfinite);
  std::printf("fields:      %s\n", Joined(cloud.fields).c_str());
  if (cloud.organized())
    std::printf("organized:   %d x %d\n", cloud.organized_width, cloud.organized_height);
  std::printf("bbox min:    %.4f %.4f %.4f\n", c.mn.x(), c.mn.y(), c.mn.z());
  std::printf("bbox max:    %.4f %.4f %.4f\n", c.mx.x(), c.mx.y(), c.mx.z());
  std::printf("units:       %s (%s)\n", frame.units.c_str(), c.fr.units_reason.c_str());
  std::printf("up axis:     %s (%s)\n", frame.up_axis.c_str(), c.fr.up_reason.c_str());
  std::printf("spacing:     %.4g %s (median nearest neighbour)\n", c.fr.median_spacing,
              frame.units.c_str());
  std::printf("origins:     %zu sensor origin(s)\n", cloud.sensor_origins.size());
  for (size_t k = 0; k < cloud.scans.size(); ++k) {
    const ScanInfo& s = cloud.scans[k];
    const Eigen::Quaterniond q(Eigen::Matrix3d(s.pose.topLeftCorner<3, 3>()));
    std::printf(
        "scan %zu:      '%s', %zu points (%zu records), position %.4f %.4f %.4f, "
        "rotation wxyz %.6f %.6f %.6f %.6f, fields %s\n",
        k, s.name.c_str(), s.points, s.records, s.pose(0, 3), s.pose(1, 3), s.pose(2, 3), q.w(),
        q.x(), q.y(), q.z(), Joined(s.fields).c_str());
  }
  for (const auto& w : cloud.warnings) std::printf("warning:     %s\n", w.c_str());
}

}  // namespace

int RunInfo(const Args& args) {
  ReadOptions read;
  FrameOptions frame;
  std::string input;
  po::options_description desc("info");
  AddCommonFlags(&desc);
  desc.add_options()("input", po::value<std::string>(&input), "input point cloud")(
      "json", "print JSON instead of text");
  RegisterOptions("read", &read, &desc);
  RegisterOptions("frame", &frame, &desc);
  po::positional_options_description pos;
  pos.add("input", 1);
  po::variables_map vm;
  if (!ParseCommandLine("info", "FILE [options]", args, desc, pos, &vm)) return 0;
  if (input.empty()) throw Error("info", "", "no input file given (see scan2bim info --help)");

  const PointCloud cloud = ReadPointCloud(input, read);
  CloudInfo c{input, cloud, DetectFrame(cloud, frame), Eigen::Vector3d::Constant(kInf),
              Eigen::Vector3d::Constant(-kInf)};
  for (const auto& p : cloud.points) {
    c.mn = c.mn.cwiseMin(p.cast<double>());
    c.mx = c.mx.cwiseMax(p.cast<double>());
  }
  c.mn += cloud.offset;
  c.mx += cloud.offset;
  if (vm.count("json"))
    std::cout << InfoJson(c).dump(2) << "\n";
  else
    PrintInfo(c);
  return 0;
}

}  // namespace scan2bim::app
