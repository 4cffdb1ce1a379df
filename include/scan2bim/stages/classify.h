// Stage "classify": floors, ceilings, walls and clutter (paper 000 §3.3-3.4,
// generalised to several rooms, levels and non-Manhattan walls).
#pragma once

#include <vector>

#include "scan2bim/core/building_model.h"
#include "scan2bim/core/option_range.h"
#include "scan2bim/stages/working_cloud.h"

namespace scan2bim {

struct ClassifyOptions {
  double horizontal_tol_deg = 10.0;
  double vertical_tol_deg = 10.0;
  double max_ceiling_slope_deg = 60.0;
  double min_sloped_ceiling_height_m = 0.9;
  double min_slab_area_m2 = 1.0;
  double column_cell_m = 0.25;
  double min_room_height_m = 1.8;
  double max_floor_step_m = 0.3;
  double contact_m = 0.10;
  double min_wall_height_ratio = 0.6;
  double min_wall_area_m2 = 1.0;
  double min_wall_length_m = 0.3;
  double wall_max_slab_distance_m = 1.5;
  double missing_wall_min_area_m2 = 0.5;
  double inline_wall_max_gap_m = 2.5;
  double inline_wall_max_offset_m = 0.02;
  template <class V>
  void Visit(V& v) {
    v("horizontal_tol_deg", horizontal_tol_deg, Gt(0).Lt(45),
      "max tilt of floors and ceilings (degrees)");
    v("vertical_tol_deg", vertical_tol_deg, Gt(0).Lt(45),
      "max tilt of walls from vertical (degrees)");
    v("max_ceiling_slope_deg", max_ceiling_slope_deg, Gt(0).Lt(80),
      "down-facing planes tilted up to this from horizontal can be sloped ceilings (degrees)");
    v("min_sloped_ceiling_height_m", min_sloped_ceiling_height_m, Ge(0),
      "a sloped ceiling's lowest point lies at least this far above its floor (metres)");
    v("min_slab_area_m2", min_slab_area_m2, Ge(0), "smallest floor or ceiling plane (m2)");
    v("column_cell_m", column_cell_m, Gt(0), "cell of the vertical column test (metres)");
    v("min_room_height_m", min_room_height_m, Gt(0), "min floor-to-ceiling height (metres)");
    v("max_floor_step_m", max_floor_step_m, Ge(0),
      "highest step between floor levels over one footprint; higher slabs below a storey "
      "height are furniture (metres)");
    v("contact_m", contact_m, Ge(0), "wall-to-floor/ceiling contact tolerance (metres)");
    v("min_wall_height_ratio", min_wall_height_ratio, Gt(0).Le(1),
      "walls reaching the ceiling but not the floor must span this share of the storey");
    v("min_wall_area_m2", min_wall_area_m2, Ge(0), "... and cover this area (m2)");
    v("min_wall_length_m", min_wall_length_m, Ge(0), "narrowest wall plane (metres)");
    v("wall_max_slab_distance_m", wall_max_slab_distance_m, Ge(0),
      "walls lie within this xy distance of some floor or ceiling (metres)");
    v("missing_wall_min_area_m2", missing_wall_min_area_m2, Ge(0),
      "missing-wall rule: smallest vertical plane promoted to wall on an empty side (m2)");
    v("inline_wall_max_gap_m", inline_wall_max_gap_m, Ge(0),
      "a vertical plane in line with a wall face, spanning min_wall_height_ratio of the "
      "storey, within this gap of it along the face is wall (metres)");
    v("inline_wall_max_offset_m", inline_wall_max_offset_m, Ge(0),
      "... when it lies this close to the face's plane (metres)");
  }
  void Check() const;
};

// Sets Plane::cls and Plane::reason of every plane.
void ClassifyPlanes(const WorkingCloud& cloud, const ClassifyOptions& options,
                    std::vector<Plane>* planes);

}  // namespace scan2bim
