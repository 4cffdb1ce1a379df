// `scan2bim merge`: the convert results of split parts -> one building.
// Each part's report.json is read back into a BuildingModel in one working
// frame (the first part's); walls cut at part borders are re-joined,
// duplicates from the overlaps removed, rooms and slabs cut by a border
// united, the room graph joined; meshes are rebuilt and the usual writers run.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scan2bim/core/building_model.h"
#include "scan2bim/core/option_range.h"

namespace scan2bim {

struct MergeOptions {
  double wall_angle_deg = 5.0;
  double wall_offset_m = 0.1;
  double wall_thickness_tol_m = 0.05;
  double wall_gap_m = 0.3;
  double level_tol_m = 0.3;
  double opening_dup_m = 0.3;
  double overlap_share = 0.2;
  template <class V>
  void Visit(V& v) {
    v("wall_angle_deg", wall_angle_deg, Ge(0), "wall pieces of two parts: max angle between them");
    v("wall_offset_m", wall_offset_m, Ge(0), "wall pieces: max distance between their axis lines");
    v("wall_thickness_tol_m", wall_thickness_tol_m, Ge(0), "wall pieces: max thickness difference");
    v("wall_gap_m", wall_gap_m, Ge(0), "wall pieces: max gap along the axis between them");
    v("level_tol_m", level_tol_m, Ge(0), "elements of one storey: floor / foot levels this close");
    v("opening_dup_m", opening_dup_m, Ge(0),
      "doors / windows of two parts with centres this close are one");
    v("overlap_share", overlap_share, Ge(0),
      "rooms / slabs of two parts overlapping by this share of the smaller are one");
  }
  void Check() const;
};

// One part's model as read back from its report.json, in the common frame.
struct PartModel {
  std::string dir;
  BuildingModel model;  // walls, openings (host_wall set), rooms, slabs, room_links
  nlohmann::json report;
  bool has_core = false;  // core bounds from the split manifest (split's working frame)
  Eigen::Vector3d core_min, core_max;
  Frame split_frame, common_frame;
  // True when a common-frame point lies in the part's core (always without a manifest).
  bool InCore(const Eigen::Vector3d& q) const;
};

// Reads DIR/report.json; `common` (if given) is the frame to map into,
// else the part's own frame becomes it.
PartModel ReadPartModel(const std::string& dir, const Frame* common);

// Joins the parts into one model (meshes not built).
BuildingModel MergeModels(const std::vector<PartModel>& parts, const MergeOptions& options,
                          nlohmann::json* summary);

// Reads the parts, merges them, builds the meshes and writes OUT (report.json,
// model.obj/.glb/.gltf/.om/.ifc, plans). Returns the merge summary.
nlohmann::json MergeParts(const std::vector<std::string>& part_dirs, const std::string& out_dir,
                          const MergeOptions& options);

}  // namespace scan2bim
