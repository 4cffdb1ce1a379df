#include "scan2bim/pipeline/convert.h"

#include <cmath>
#include <filesystem>
#include <optional>

#include "internal/views.h"
#include "scan2bim/core/atomic_file.h"
#include "scan2bim/core/checksum.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/log.h"
#include "scan2bim/formats/read_cloud.h"
#include "scan2bim/formats/write_ifc.h"
#include "scan2bim/formats/write_las.h"
#include "scan2bim/formats/write_model.h"
#include "scan2bim/formats/write_plan.h"
#include "scan2bim/formats/write_ply.h"
#include "scan2bim/pipeline/elements.h"

namespace scan2bim {
namespace {

// The plane an input point q (merged into working point w) lies on: the one
// w joined when q is close to it, else the nearest plane, within tolerance, of
// w's neighbours. A voxel at a corner or beside a column mixes surfaces, and
// its centroid joins one of them or none (wall points at the ceiling line and
// beside columns of a coarse scan came out `other`). -1 if none fits.
int32_t NearestPlaneAround(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                           const std::vector<int32_t>& plane_of, int32_t w,
                           const Eigen::Vector3d& q, double tolerance, double k_sigma) {
  auto distance = [&](int32_t pid) -> std::optional<double> {
    const Plane& p = planes[pid];
    const double tol = std::max(tolerance, k_sigma * p.noise_sigma_m + cloud.voxel_size_m);
    const double d = std::abs(p.Distance(q));
    if (d > tol) return std::nullopt;
    return d;
  };
  if (plane_of[w] >= 0 && distance(plane_of[w])) return plane_of[w];
  int32_t best = -1;
  double best_d = 0;
  if (cloud.neighbor_offsets.size() != cloud.size() + 1) return best;
  for (uint32_t k = cloud.neighbor_offsets[w]; k < cloud.neighbor_offsets[w + 1]; ++k) {
    const int32_t pid = plane_of[cloud.neighbors[k]];
    if (pid < 0) continue;
    const std::optional<double> d = distance(pid);
    if (d && (best < 0 || *d < best_d)) {
      best = pid;
      best_d = *d;
    }
  }
  return best;
}

// Labels every input point with the class of the plane its voxel joined, when
// the point itself lies close to that plane (a corner voxel mixes surfaces);
// door and window points and rooms come from their stages. A noisy plane
// (depth camera) widens the tolerance to k of its residual sigmas plus a voxel.
// A point whose voxel the outlier removal dropped is labelled as if in the
// kept voxel its neighbours lead to (WorkingCloud::near_of_removed), within
// the same distance to that voxel's planes: the far floor and ceiling of a
// depth camera's sweep are sampled too sparsely for the outlier test, not off
// their surface (0.9-4.4% of the floor and ceiling points of the quick IFC
// bench's Kinect sweeps were `other` so).
void LabelInputPoints(const PointCloud& input, const WorkingCloud& cloud,
                      const BuildingModel& model, const std::vector<int32_t>& working_room,
                      double tolerance, double k_sigma, ConvertResult* r) {
  const Frame& frame = model.frame;
  const std::vector<Plane>& planes = model.planes;
  const ElementIndex ix = IndexElements(model);
  std::vector<int32_t> plane_of(cloud.size(), -1);
  for (const Plane& p : planes) {
    for (int32_t i : p.inliers) plane_of[i] = p.id;
    for (int32_t i : p.band) plane_of[i] = p.id;
  }
  std::vector<int32_t> element_of_plane(planes.size(), -1);
  for (size_t w = 0; w < model.walls.size(); ++w)
    for (int p : model.walls[w].planes) element_of_plane[p] = ix.wall[w];
  for (size_t s = 0; s < model.slabs.size(); ++s)
    if (model.slabs[s].plane >= 0) element_of_plane[model.slabs[s].plane] = ix.slab[s];
  // Opening points override their plane's label.
  std::vector<int32_t> opening_of(cloud.size(), -1);
  for (size_t k = 0; k < model.openings.size(); ++k)
    for (int32_t i : model.openings[k].inliers) opening_of[i] = static_cast<int32_t>(k);

  const size_t n = input.size();
  r->point_class.assign(n, static_cast<int32_t>(PointClass::kOther));
  r->point_plane.assign(n, -1);
  r->point_element.assign(n, -1);
  r->point_room.assign(n, -1);
  for (size_t i = 0; i < n; ++i) {
    int32_t w = cloud.of_input[i];
    if (w < 0 && !cloud.near_of_removed.empty()) w = cloud.near_of_removed[i];
    if (w < 0) continue;
    if (!working_room.empty()) r->point_room[i] = working_room[w];
    if (opening_of[w] >= 0) {
      const Opening& o = model.openings[opening_of[w]];
      r->point_class[i] = static_cast<int32_t>(o.cls);
      r->point_element[i] = ix.opening[opening_of[w]];
      continue;
    }
    const Eigen::Vector3d q = frame.ToWorking(input.points[i].cast<double>() + input.offset);
    const int32_t pid = NearestPlaneAround(cloud, planes, plane_of, w, q, tolerance, k_sigma);
    if (pid < 0) continue;
    r->point_plane[i] = pid;
    r->point_class[i] = static_cast<int32_t>(planes[pid].cls);
    r->point_element[i] = element_of_plane[pid];
  }
}

// glTF vertices are the working frame, y-up; this records the way back to the
// input's coordinates (as report.json's frame).
nlohmann::json GltfFrame(const Frame& f) {
  auto vec = [](const Eigen::Vector3d& v) { return nlohmann::json{v.x(), v.y(), v.z()}; };
  nlohmann::json rot = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) rot.push_back({f.rotation(i, 0), f.rotation(i, 1), f.rotation(i, 2)});
  return {{"vertices",
           "working frame (x, z, -y): working = scale_to_m * rotation_to_working * "
           "input + translation_to_working_m"},
          {"units", f.units},
          {"scale_to_m", f.scale},
          {"rotation_to_working", rot},
          {"translation_to_working_m", vec(f.translation)},
          {"model_origin_m", vec(f.ModelOriginM())}};
}

}  // namespace

ConvertResult Convert(const PointCloud& input, const ConvertOptions& options) {
  options.Check();
  if (input.empty()) throw Error("convert", input.source_path, "the cloud has no points");
  ConvertResult r;
  auto timed = [&](const char* stage, auto&& f) {
    Timer t;
    LogVerbose(std::string("stage ") + stage);
    try {
      f();
    } catch (const Error& e) {
      if (!e.file().empty() || input.source_path.empty()) throw;
      throw Error(e.stage(), input.source_path, e.cause());
    }
    r.timings.push_back({stage, t.Seconds()});
  };
  WorkingCloud cloud;
  // Origins that did not see these points (a default viewpoint of a merged
  // cloud) are dropped before anything uses them; only then is the cloud copied.
  const PointCloud* seen = &input;
  PointCloud without;
  timed("origins", [&] {
    r.origins = CheckSensorOrigins(input, options.origins);
    if (r.origins.reason.empty()) return;
    LogInfo(input.source_path + ": " + r.origins.reason);
    without = DropSensorOrigins(input, r.origins);
    seen = &without;
  });
  timed("frame", [&] { r.frame = DetectFrame(*seen, options.frame); });
  r.model.frame = r.frame.frame;
  timed("preprocess", [&] { cloud = Preprocess(*seen, r.model.frame, options.preprocess); });
  without = PointCloud();
  r.working_points = cloud.size();
  if (cloud.virtual_origins)
    for (const auto& o : cloud.sensor_origins)
      r.virtual_viewpoints.push_back(r.model.frame.FromWorking(o.cast<double>()));
  timed("planes", [&] { r.model.planes = DetectPlanes(cloud, options.planes); });
  timed("classify", [&] { ClassifyPlanes(cloud, options.classify, &r.model.planes); });
  timed("openings",
        [&] { r.model.openings = DetectOpenings(cloud, r.model.planes, options.openings); });
  std::vector<int32_t> working_room;
  timed("rooms", [&] {
    // The rooms stage sees the doors only; its door indices map back to openings.
    std::vector<Opening> doors;
    std::vector<int> door_opening;
    for (size_t k = 0; k < r.model.openings.size(); ++k)
      if (r.model.openings[k].cls == PointClass::kDoor) {
        doors.push_back(r.model.openings[k]);
        door_opening.push_back(static_cast<int>(k));
      }
    RoomResult rooms = SegmentRooms(cloud, r.model.planes, doors, options.rooms);
    auto to_opening = [&](int d) { return d >= 0 ? door_opening[d] : -1; };
    for (Room& room : rooms.rooms)
      for (int& d : room.doors) d = to_opening(d);
    r.model.rooms = std::move(rooms.rooms);
    for (const RoomAdjacency& a : rooms.adjacency)
      r.model.room_links.push_back({a.a, a.b, to_opening(a.door)});
    working_room = std::move(rooms.point_room);
  });
  timed("model", [&] { BuildModel(cloud, options.model, &r.model); });
  timed("label", [&] {
    double tol = std::max(2.0 * options.planes.max_distance_m, cloud.voxel_size_m);
    LabelInputPoints(input, cloud, r.model, working_room, tol, options.planes.label_k_sigma, &r);
  });
  return r;
}

void WriteOutputs(const std::string& out_dir, const PointCloud& input, const ConvertResult& result,
                  const ConvertOptions& options) {
  namespace fs = std::filesystem;
  Timer write_timer;
  MakeDirectories(out_dir, "write");
  RemoveStaleTemporaries(out_dir);  // a killed earlier run's
  // All outputs or none: an error or a stop signal leaves no partial result.
  AtomicFileGroup outputs;
  auto wants = [&](const std::string& f) {
    return ("," + options.output.formats + ",").find("," + f + ",") != std::string::npos;
  };
  auto target = [&](const std::string& name) {
    std::string path = (fs::path(out_dir) / name).string();
    if (!input.source_path.empty() && SameFile(path, input.source_path))
      throw Error("write", path, "refusing to overwrite the input file");
    return path;
  };
  if (wants("ply") || wants("las")) {
    const Positions pts(input.points, input.offset);
    if (wants("ply"))
      WriteLabelsPly(target("labels.ply"), pts,
                     {{"class", &result.point_class},
                      {"room", &result.point_room},
                      {"element", &result.point_element}});
    if (wants("las"))
      WriteLabelsLas(target("labels.las"), pts, result.point_class,
                     {{"room", &result.point_room}, {"element", &result.point_element}});
  }
  const bool mesh_out = wants("obj") || wants("glb") || wants("gltf") || wants("om") ||
                        wants("ifc") || wants("svg") || wants("html");
  std::vector<pipeline::internal::PlanFile> plans;
  if (mesh_out) {
    std::vector<Element> elements = ListElements(result.model);
    if (wants("svg") || wants("html"))
      plans = pipeline::internal::MakePlans(input, result, elements, options.output.plan_points);
    if (wants("svg"))
      for (const auto& p : plans) WriteTextFile(target(p.file_name), p.svg);
    // OBJ keeps the input's axes (in metres); glTF is y-up by its spec.
    const Eigen::Matrix3d to_input_axes = result.model.frame.rotation.transpose();
    Eigen::Matrix3d z_to_y;
    z_to_y << 1, 0, 0, 0, 0, 1, 0, -1, 0;
    const Frame& frame = result.model.frame;
    if (wants("obj")) WriteObj(target("model.obj"), elements, to_input_axes, frame.ModelOriginM());
    if (wants("om"))
      WriteOpenMesh(target("model.om"), elements, to_input_axes, frame.ModelOriginM());
    const nlohmann::json gltf_frame = GltfFrame(frame);
    if (wants("glb")) WriteGltf(target("model.glb"), elements, z_to_y, true, gltf_frame);
    if (wants("gltf")) WriteGltf(target("model.gltf"), elements, z_to_y, false, gltf_frame);
    if (wants("ifc")) {
      // GlobalIds follow the input's content (its path when converted in memory).
      IfcExportInfo info;
      info.checksum = result.input_checksum.empty() ? input.source_path : result.input_checksum;
      info.project_name = fs::path(input.source_path).stem().string();
      WriteIfc(target("model.ifc"), result.model, elements, info);
    }
  }
  if (wants("json") || wants("html")) {
    // report.json comes last (batch runs take it as the completion mark) and
    // records how long the other outputs took; report.html shows the same data.
    const nlohmann::json report =
        MakeReport(input, result, options, {{"write", write_timer.Seconds()}});
    if (wants("html"))
      WriteTextFile(target("report.html"),
                    ReportHtml(report, pipeline::internal::PlanPairs(plans)));
    if (wants("json")) WriteTextFile(target("report.json"), report.dump(2) + "\n");
  }
  outputs.Commit();
}

ConvertResult ConvertFile(const std::string& input_path, const std::string& out_dir,
                          const ConvertOptions& options) {
  options.Check();
  Timer t;
  PointCloud input = ReadPointCloud(input_path, options.read);
  double read_s = t.Seconds();
  LogInfo("read " + std::to_string(input.size()) + " points from " + input_path);
  ConvertResult r = Convert(input, options);
  r.input_checksum = FileChecksum(input_path);
  r.timings.insert(r.timings.begin(), {"read", read_s});
  Timer w;
  WriteOutputs(out_dir, input, r, options);
  r.timings.push_back({"write", w.Seconds()});
  return r;
}

}  // namespace scan2bim
