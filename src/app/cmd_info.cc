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

  PointCloud cloud = ReadPointCloud(input, read);
  FrameResult fr = DetectFrame(cloud, frame);
  Eigen::Vector3d mn = Eigen::Vector3d::Constant(kInf), mx = -mn;
  for (const auto& p : cloud.points) {
    mn = mn.cwiseMin(p.cast<double>());
    mx = mx.cwiseMax(p.cast<double>());
  }
  mn += cloud.offset;
  mx += cloud.offset;
  nlohmann::json j;
  j["path"] = input;
  j["format"] = cloud.format;
  j["points"] = cloud.size();
  j["dropped_nonfinite"] = cloud.dropped_nonfinite;
  j["fields"] = cloud.fields;
  j["organized"] = cloud.organized() ? nlohmann::json{cloud.organized_width, cloud.organized_height}
                                     : nlohmann::json(nullptr);
  j["bbox_min"] = {mn.x(), mn.y(), mn.z()};
  j["bbox_max"] = {mx.x(), mx.y(), mx.z()};
  j["units"] = fr.frame.units;
  j["units_reason"] = fr.units_reason;
  j["up_axis"] = fr.frame.up_axis;
  j["up"] = {fr.frame.up_in_file.x(), fr.frame.up_in_file.y(), fr.frame.up_in_file.z()};
  j["up_reason"] = fr.up_reason;
  j["median_spacing"] = fr.median_spacing;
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
  if (vm.count("json")) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("file:        %s (%s)\n", input.c_str(), cloud.format.c_str());
  std::printf("points:      %zu (%zu non-finite dropped)\n", cloud.size(), cloud.dropped_nonfinite);
  std::string fields;
  for (const auto& f : cloud.fields) fields += (fields.empty() ? "" : " ") + f;
  std::printf("fields:      %s\n", fields.c_str());
  if (cloud.organized())
    std::printf("organized:   %d x %d\n", cloud.organized_width, cloud.organized_height);
  std::printf("bbox min:    %.4f %.4f %.4f\n", mn.x(), mn.y(), mn.z());
  std::printf("bbox max:    %.4f %.4f %.4f\n", mx.x(), mx.y(), mx.z());
  std::printf("units:       %s (%s)\n", fr.frame.units.c_str(), fr.units_reason.c_str());
  std::printf("up axis:     %s (%s)\n", fr.frame.up_axis.c_str(), fr.up_reason.c_str());
  std::printf("spacing:     %.4g %s (median nearest neighbour)\n", fr.median_spacing,
              fr.frame.units.c_str());
  std::printf("origins:     %zu sensor origin(s)\n", cloud.sensor_origins.size());
  for (size_t k = 0; k < cloud.scans.size(); ++k) {
    const ScanInfo& s = cloud.scans[k];
    const Eigen::Quaterniond q(Eigen::Matrix3d(s.pose.topLeftCorner<3, 3>()));
    std::string sf;
    for (const auto& f : s.fields) sf += (sf.empty() ? "" : " ") + f;
    std::printf(
        "scan %zu:      '%s', %zu points (%zu records), position %.4f %.4f %.4f, "
        "rotation wxyz %.6f %.6f %.6f %.6f, fields %s\n",
        k, s.name.c_str(), s.points, s.records, s.pose(0, 3), s.pose(1, 3), s.pose(2, 3), q.w(),
        q.x(), q.y(), q.z(), sf.c_str());
  }
  for (const auto& w : cloud.warnings) std::printf("warning:     %s\n", w.c_str());
  return 0;
}

}  // namespace scan2bim::app
