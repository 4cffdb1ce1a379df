// report.json: input summary, frame, planes, class counts, options, timings.
#include <array>
#include <map>

#include "scan2bim/pipeline/convert.h"
#include "scan2bim/pipeline/elements.h"
#include "scan2bim/version.h"

namespace scan2bim {
namespace {

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// "input": what was read, and which sensor origins were kept.
nlohmann::json InputJson(const PointCloud& input, const ConvertResult& r) {
  using nlohmann::json;
  json in;
  in["path"] = input.source_path;
  in["format"] = input.format;
  if (!r.input_checksum.empty()) in["checksum"] = r.input_checksum;
  in["points"] = input.size();
  in["dropped_nonfinite"] = input.dropped_nonfinite;
  in["fields"] = input.fields;
  if (input.organized()) in["organized"] = {input.organized_width, input.organized_height};
  json origins = json::array();
  for (const auto& o : input.sensor_origins)
    origins.push_back(Vec(o.cast<double>() + input.offset));
  in["sensor_origins"] = origins;
  if (!r.origins.hidden_ratio.empty()) {
    json kept = json::array(), hidden = json::array();
    for (size_t k = 0; k < r.origins.keep.size(); ++k) {
      kept.push_back(r.origins.keep[k] != 0);
      hidden.push_back(r.origins.hidden_ratio[k]);
    }
    in["sensor_origins_kept"] = kept;
    in["sensor_origins_hidden_ratio"] = hidden;
    if (!r.origins.reason.empty()) in["sensor_origins_reason"] = r.origins.reason;
  }
  in["warnings"] = input.warnings;
  return in;
}

// "frame": units, up axis and the map to the working frame.
nlohmann::json FrameJson(const ConvertResult& r) {
  using nlohmann::json;
  const Frame& f = r.model.frame;
  json fr;
  fr["units"] = f.units;
  fr["units_reason"] = r.frame.units_reason;
  fr["up_axis"] = f.up_axis;
  fr["up_reason"] = r.frame.up_reason;
  fr["up"] = Vec(f.up_in_file);
  fr["scale_to_m"] = f.scale;
  json rot = json::array();
  for (int i = 0; i < 3; ++i) rot.push_back({f.rotation(i, 0), f.rotation(i, 1), f.rotation(i, 2)});
  fr["rotation_to_working"] = rot;
  fr["translation_to_working_m"] = Vec(f.translation);  // non-zero for georeferenced input
  fr["model_origin_m"] = Vec(f.ModelOriginM());         // model.obj vertex + this = input position
  fr["manhattan_found"] = f.manhattan_found;
  if (f.manhattan_found) fr["manhattan_deg"] = f.manhattan_deg;
  fr["median_spacing"] = r.frame.median_spacing;
  return fr;
}

// "planes" in the input frame and units (n . p = offset), plus working-frame
// extents, and "plane_counts" / "point_counts" per class.
void AddPlanes(const ConvertResult& r, nlohmann::json* report) {
  using nlohmann::json;
  const Frame& f = r.model.frame;
  json planes = json::array();
  std::array<size_t, kNumPointClasses> plane_counts{};
  for (const Plane& p : r.model.planes) {
    json jp;
    jp["id"] = p.id;
    jp["class"] = PointClassName(p.cls);
    jp["reason"] = p.reason;
    Eigen::Vector3d n = f.DirToFile(p.normal);
    Eigen::Vector3d c = f.FromWorking(p.centroid);
    jp["normal"] = Vec(n);
    jp["offset"] = n.dot(c);
    jp["centroid"] = Vec(c);
    jp["working"] = {
        {"normal", Vec(p.normal)}, {"offset", p.offset}, {"min", Vec(p.min)}, {"max", Vec(p.max)}};
    jp["area_m2"] = p.area_m2;
    jp["rms_m"] = p.rms_m;
    jp["noise_sigma_m"] = p.noise_sigma_m;
    jp["voxels"] = p.inliers.size();
    jp["band_voxels"] = p.band.size();
    planes.push_back(jp);
    ++plane_counts[static_cast<int>(p.cls)];
  }
  (*report)["planes"] = planes;
  std::array<size_t, kNumPointClasses> point_counts{};
  for (int32_t c : r.point_class) ++point_counts[c];
  json counts, pcounts;
  for (int c = 0; c < kNumPointClasses; ++c) {
    counts[PointClassName(static_cast<PointClass>(c))] = plane_counts[c];
    pcounts[PointClassName(static_cast<PointClass>(c))] = point_counts[c];
  }
  (*report)["plane_counts"] = counts;
  (*report)["point_counts"] = pcounts;
}

// "elements" with identity, host and dimensions (meshes go to OBJ/glTF),
// "element_counts" and the "room_graph".
void AddElements(const BuildingModel& model, nlohmann::json* report) {
  nlohmann::json elements = nlohmann::json::array();
  std::map<std::string, size_t> element_counts;
  for (const Element& e : ListElements(model)) {
    nlohmann::json je = e.props;
    je["id"] = e.id;
    je["index"] = e.index;
    je["class"] = e.cls;
    if (!e.host.empty()) je["host"] = e.host;
    je["rooms"] = e.rooms;
    je["storey"] = e.storey;
    elements.push_back(je);
    ++element_counts[e.cls];
  }
  (*report)["elements"] = elements;
  (*report)["room_graph"] = RoomGraph(model);
  (*report)["element_counts"] = element_counts;
}

// "timings_s": seconds per stage and their total.
nlohmann::json TimingsJson(const ConvertResult& r, const std::vector<StageTiming>& extra) {
  nlohmann::json timings = nlohmann::json::object();
  double total = 0;
  for (const auto* list : {&r.timings, &extra})
    for (const StageTiming& t : *list) {
      timings[t.stage] = t.seconds;
      total += t.seconds;
    }
  timings["total"] = total;
  return timings;
}

}  // namespace

nlohmann::json MakeReport(const PointCloud& input, const ConvertResult& r,
                          const ConvertOptions& options, const std::vector<StageTiming>& extra) {
  nlohmann::json report;
  report["scan2bim_version"] = SCAN2BIM_VERSION;
  report["input"] = InputJson(input, r);
  report["frame"] = FrameJson(r);
  report["working_points"] = r.working_points;
  nlohmann::json views = nlohmann::json::array();
  for (const auto& v : r.virtual_viewpoints) views.push_back(Vec(v));
  report["virtual_viewpoints"] = views;
  AddPlanes(r, &report);
  AddElements(r.model, &report);
  report["options"] = options.ToJson();
  report["timings_s"] = TimingsJson(r, extra);
  return report;
}

}  // namespace scan2bim
