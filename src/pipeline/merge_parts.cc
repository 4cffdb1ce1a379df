// merge: read the parts, join them, rebuild the meshes, write the outputs.
#include <filesystem>

#include "scan2bim/core/atomic_file.h"
#include "scan2bim/core/error.h"
#include "scan2bim/pipeline/convert.h"
#include "scan2bim/pipeline/merge.h"

namespace scan2bim {
namespace {

// One plane per wall so that BuildMeshes hosts the openings on it and the IFC
// writer finds its face.
void WallPlanes(BuildingModel* m) {
  m->planes.clear();
  for (size_t w = 0; w < m->walls.size(); ++w) {
    Wall& wall = m->walls[w];
    Plane p;
    p.id = static_cast<int>(w);
    p.cls = PointClass::kWall;
    p.normal = {wall.normal.x(), wall.normal.y(), 0.0};
    const Eigen::Vector2d mid = 0.5 * (wall.start + wall.end);
    p.centroid = {mid.x(), mid.y(), 0.5 * (wall.bottom_z + wall.top_z)};
    p.offset = p.normal.dot(p.centroid);
    p.min = {std::min(wall.start.x(), wall.end.x()), std::min(wall.start.y(), wall.end.y()),
             wall.bottom_z};
    p.max = {std::max(wall.start.x(), wall.end.x()), std::max(wall.start.y(), wall.end.y()),
             wall.top_z};
    p.area_m2 = wall.length() * (wall.top_z - wall.bottom_z);
    p.reason = "merged wall";
    wall.face_plane = p.id;
    wall.other_plane = -1;
    wall.planes = {p.id};
    m->planes.push_back(p);
  }
  for (Opening& op : m->openings) op.host_plane = op.host_wall;
}

}  // namespace

nlohmann::json MergeParts(const std::vector<std::string>& dirs, const std::string& out_dir,
                          const MergeOptions& o) {
  if (dirs.empty()) throw Error("merge", "", "no part directories given");
  std::vector<PartModel> parts;
  parts.push_back(ReadPartModel(dirs[0], nullptr));
  for (size_t k = 1; k < dirs.size(); ++k)
    parts.push_back(ReadPartModel(dirs[k], &parts[0].model.frame));
  ConvertOptions options;
  options.FromJson(parts[0].report["options"], dirs[0] + "/report.json");
  nlohmann::json summary;
  ConvertResult r;
  r.model = MergeModels(parts, o, &summary);
  WallPlanes(&r.model);
  BuildMeshes(options.model, &r.model);
  r.frame.frame = r.model.frame;
  r.frame.up_reason = "merged: the first part's frame";
  r.frame.units_reason = r.frame.up_reason;
  nlohmann::json jparts = nlohmann::json::array();
  size_t points = 0;
  for (const PartModel& p : parts) {
    const nlohmann::json& in = p.report["input"];
    r.input_checksum += in.value("checksum", std::string());
    points += in.value("points", size_t{0});
    jparts.push_back({{"dir", p.dir},
                      {"input", in.value("path", std::string())},
                      {"points", in.value("points", size_t{0})},
                      {"element_counts", p.report["element_counts"]},
                      {"core_from_manifest", p.has_core}});
  }
  summary["part_dirs"] = jparts;
  summary["points"] = points;
  PointCloud none;
  none.source_path = (std::filesystem::path(out_dir) / "merged").string();
  ConvertOptions write = options;
  write.output.formats = "obj,glb,gltf,om,ifc,svg";
  // The model files (WriteOutputs' group) and report.json are published together.
  AtomicFileGroup outputs;
  WriteOutputs(out_dir, none, r, write);
  nlohmann::json report = MakeReport(none, r, options);
  report["merge"] = summary;
  WriteFileAtomically((std::filesystem::path(out_dir) / "report.json").string(), "merge",
                      [&](std::ostream& s) { s << report.dump(2) << "\n"; });
  outputs.Commit();
  return summary;
}

}  // namespace scan2bim
