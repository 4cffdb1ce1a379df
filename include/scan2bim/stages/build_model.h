// Stage "model": wall solids with thickness, joined at corners and cut by
// their openings; floor and ceiling slabs; room volumes; door leaves and
// window frames. Fills BuildingModel::walls, slabs and every element's mesh
// from the classified planes, the openings and the rooms already in it.
#pragma once

#include "scan2bim/core/building_model.h"
#include "scan2bim/core/option_range.h"
#include "scan2bim/stages/working_cloud.h"

namespace scan2bim {

struct ModelOptions {
  double default_wall_thickness_m = 0.15;
  double min_wall_thickness_m = 0.05;
  double max_wall_thickness_m = 0.6;
  double pair_angle_deg = 10.0;
  double pair_min_overlap_ratio = 0.5;
  double join_distance_m = 0.6;
  double corner_gap_m = 2.0;
  double wall_side_band_m = 0.6;
  double slab_cell_m = 0.05;
  double slab_close_m = 0.5;
  double slab_room_margin_m = 0.3;
  double slab_wall_extension_m = 5.0;
  double slab_thickness_m = 0.2;
  double door_leaf_thickness_m = 0.04;
  double frame_width_m = 0.05;
  double glass_thickness_m = 0.01;
  template <class V>
  void Visit(V& v) {
    v("default_wall_thickness_m", default_wall_thickness_m, Gt(0),
      "thickness of walls seen from one side only (metres)");
    v("min_wall_thickness_m", min_wall_thickness_m, Gt(0),
      "thinnest wall between two opposite faces");
    v("max_wall_thickness_m", max_wall_thickness_m, Gt(0),
      "thickest wall between two opposite faces");
    v("pair_angle_deg", pair_angle_deg, Ge(0).Lt(45),
      "opposite wall faces: max deviation from antiparallel");
    v("pair_min_overlap_ratio", pair_min_overlap_ratio, Ge(0).Le(1),
      "opposite wall faces: min overlap along the wall, share of the shorter face");
    v("join_distance_m", join_distance_m, Ge(0),
      "join wall ends within this distance of another wall");
    v("corner_gap_m", corner_gap_m, Ge(0),
      "extend walls over a corner gap up to this long (metres) unless points are seen through it");
    v("wall_side_band_m", wall_side_band_m, Gt(0),
      "walls seen from one side, no sensor origins: width of the strips either side of the face "
      "whose points tell the room side (metres)");
    v("slab_cell_m", slab_cell_m, Gt(0),
      "cell of the raster the slab outlines are traced on (metres)");
    v("slab_close_m", slab_close_m, Ge(0),
      "slab outlines: gaps in the slab's points up to twice this wide are closed (metres)");
    v("slab_room_margin_m", slab_room_margin_m, Ge(0),
      "a room's floor and ceiling slab stay within its footprint grown by this (metres)");
    v("slab_wall_extension_m", slab_wall_extension_m, Ge(0),
      "slab outlines: a wall end joined to no wall still bounds the slab along the wall's line, "
      "while that runs over the slab's points, up to this far and the wall's length (metres)");
    v("slab_thickness_m", slab_thickness_m, Gt(0), "floor and ceiling slab thickness (metres)");
    v("door_leaf_thickness_m", door_leaf_thickness_m, Gt(0),
      "thickness of a modelled closed door leaf");
    v("frame_width_m", frame_width_m, Gt(0), "width of modelled door and window frame bars");
    v("glass_thickness_m", glass_thickness_m, Gt(0), "thickness of a modelled window pane");
  }
  void Check() const;
};

// Walls and slab outlines from the planes (and rooms), then BuildMeshes.
void BuildModel(const WorkingCloud& cloud, const ModelOptions& options, BuildingModel* model);

// Hosts the openings on their walls and (re)builds every mesh from the walls,
// openings, rooms and slabs already in the model.
void BuildMeshes(const ModelOptions& options, BuildingModel* model);

}  // namespace scan2bim
