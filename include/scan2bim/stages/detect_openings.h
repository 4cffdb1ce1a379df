// Stage "openings": doors and windows in the wall planes (paper 000 §4):
// holes and border notches of each wall's alpha shape, told from occlusion
// shadows by the sensor rays, fitted with rectangles and checked against the
// paper's size and position rules.
#pragma once

#include <vector>

#include "scan2bim/core/building_model.h"
#include "scan2bim/core/option_range.h"
#include "scan2bim/stages/working_cloud.h"

namespace scan2bim {

struct OpeningOptions {
  double opening_cell_m = 0.05;
  double opening_alpha_radius_m = 0.10;
  double opening_border_m = 0.10;
  double opening_behind_min_m = 0.01;
  double opening_face_tol_m = 0.02;
  double opening_range_noise_per_m2 = -1;
  double opening_max_incidence_deg = 80;
  double opening_occluder_min_m = 0.05;
  double opening_depth_max_m = 0.30;
  double opening_max_fill_ratio = 0.15;
  double opening_min_seen_ratio = 0.1;
  double opening_through_min_ratio = 0.1;
  double opening_enclosed_ratio = 0.5;
  double opening_parallel_tol_deg = 10;
  double opening_merge_m = 0.35;
  double opening_corner_reach_m = 1.3;
  double opening_corner_contact_m = 0.10;
  double door_min_height_m = 1.8;
  double door_max_height_m = 2.3;
  double door_min_width_m = 0.6;
  double door_max_width_m = 2.0;
  double door_floor_contact_m = 0.10;
  double door_leaf_min_offset_m = 0.01;
  double door_leaf_max_offset_m = 0.15;
  double door_leaf_hinge_m = 0.15;
  double door_leaf_cell_m = 0.10;
  double door_leaf_slack_m = 0.10;
  double door_leaf_height_slack_m = 0.3;
  double door_leaf_min_length_m = 0.3;
  double door_leaf_max_length_m = 1.2;
  double door_leaf_min_seen_ratio = 0.5;
  double door_closed_min_ratio = 0.5;
  double door_trim_min_m = 0.008;
  double door_trim_max_m = 0.05;
  double window_min_width_m = 0.3;
  double window_min_height_m = 0.3;
  double window_min_top_m = 1.5;
  double window_bar_min_ratio = 0.6;
  double window_mullion_max_m = 0.2;
  double window_pane_tol_m = 0.1;

  template <class V>
  void Visit(V& v) {
    v("opening_cell_m", opening_cell_m, Gt(0).Lt(kInfinity),
      "raster cell of the opening search in the wall (metres)");
    v("opening_alpha_radius_m", opening_alpha_radius_m, Gt(0).Lt(kInfinity),
      "alpha-shape radius of the wall boundary; smaller gaps are filled (metres)");
    v("opening_border_m", opening_border_m, Ge(0),
      "strip along the floor and ceiling ignored by the gap search (metres)");
    v("opening_behind_min_m", opening_behind_min_m, Ge(0),
      "a point this far behind a wall proves the ray passed through it (metres)");
    v("opening_face_tol_m", opening_face_tol_m, Ge(0),
      "wall-plane inliers farther than this (or 3 robust sigmas) from the face are recessed "
      "frames or leaves merged into the plane, not wall (metres)");
    v("opening_range_noise_per_m2", opening_range_noise_per_m2,
      "the seen-through threshold grows by this times range^2 (m per m^2); <0 auto (0.003 "
      "for depth cameras, as planes, 0 for laser scans)");
    v("opening_max_incidence_deg", opening_max_incidence_deg, Gt(0).Le(90),
      "rays more oblique to the wall than this locate the crossing too poorly to be evidence "
      "(degrees from the normal)");
    v("opening_occluder_min_m", opening_occluder_min_m, Gt(0).Lt(kInfinity),
      "a point this far in front of a wall shadows it (the wall's own other face, within "
      "opening_depth_max_m, does not) (metres)");
    v("opening_depth_max_m", opening_depth_max_m, Gt(0),
      "door leaves, window frames and reveals lie within this depth behind the face (metres)");
    v("opening_max_fill_ratio", opening_max_fill_ratio, Gt(0).Le(1),
      "an opening rectangle holds wall points in less than this share of its cells");
    v("opening_min_seen_ratio", opening_min_seen_ratio, Gt(0).Le(1),
      "at least this share of an opening's cells is seen through (rays cross more than stop)");
    v("opening_through_min_ratio", opening_through_min_ratio, Gt(0).Le(1),
      "a cell is seen through when the rays crossing the face there are at least this share "
      "of those ending on it (depth-camera noise puts a few points behind any surface)");
    v("opening_enclosed_ratio", opening_enclosed_ratio, Gt(0).Le(1),
      "an opening grows over shadowed cells only up to a strip this much covered by wall");
    v("opening_parallel_tol_deg", opening_parallel_tol_deg, Gt(0).Lt(45),
      "planes within this angle are parallel (the wall's other face; no corner) (degrees)");
    v("opening_merge_m", opening_merge_m, Ge(0),
      "same-class openings closer than this merge (metres)");
    v("opening_corner_reach_m", opening_corner_reach_m, Ge(0),
      "a wall is extended to the corner with another wall up to this far (metres)");
    v("opening_corner_contact_m", opening_corner_contact_m, Ge(0),
      "... when the other wall comes this close to its line (metres)");
    v("door_min_height_m", door_min_height_m, Gt(0), "lowest doorway (metres)");
    v("door_max_height_m", door_max_height_m, Gt(0), "highest doorway (metres)");
    v("door_min_width_m", door_min_width_m, Gt(0), "narrowest doorway (metres)");
    v("door_max_width_m", door_max_width_m, Gt(0),
      "widest doorway (metres; the paper: 1.0, double doors reach 1.6-2 m)");
    v("door_floor_contact_m", door_floor_contact_m, Ge(0),
      "a doorway reaches the floor within this (metres)");
    v("door_leaf_min_offset_m", door_leaf_min_offset_m, Ge(0),
      "a closed leaf lies at least this far from the wall face (metres)");
    v("door_leaf_hinge_m", door_leaf_hinge_m, Ge(0),
      "an open door leaf (its own plane) has an edge within this of a jamb (metres)");
    v("door_leaf_max_offset_m", door_leaf_max_offset_m, Gt(0),
      "a closed leaf lies at most this far from the wall face (metres)");
    v("door_leaf_cell_m", door_leaf_cell_m, Gt(0).Lt(kInfinity),
      "cell of the median-offset test for leaves merged into the wall plane (metres)");
    v("door_leaf_slack_m", door_leaf_slack_m, Ge(0),
      "an open leaf's height and length may exceed the doorway's by this (metres)");
    v("door_leaf_height_slack_m", door_leaf_height_slack_m, Ge(0),
      "an open leaf's seen height may fall short of the lowest door by this (metres)");
    v("door_leaf_max_length_m", door_leaf_max_length_m, Gt(0),
      "vertical planes wider than this are no door leaf (metres)");
    v("door_leaf_min_length_m", door_leaf_min_length_m, Ge(0),
      "narrower vertical planes are no door leaf (metres)");
    v("door_leaf_min_seen_ratio", door_leaf_min_seen_ratio, Gt(0).Le(1),
      "a leaf seen only above what hid its foot covers at least this share of the lowest "
      "door's height");
    v("door_closed_min_ratio", door_closed_min_ratio, Gt(0).Le(1),
      "a doorway this much covered by a leaf is a closed door");
    v("door_trim_min_m", door_trim_min_m, Gt(0),
      "a closed door flush with the wall is found by its trim, standing at least this proud "
      "of the face (metres)");
    v("door_trim_max_m", door_trim_max_m, Ge(0),
      "... and at most this; 0 disables the trim search (metres)");
    v("window_min_width_m", window_min_width_m, Gt(0).Lt(kInfinity), "narrowest window (metres)");
    v("window_min_height_m", window_min_height_m, Gt(0).Lt(kInfinity), "lowest window (metres)");
    v("window_min_top_m", window_min_top_m, Gt(0).Lt(kInfinity),
      "a window's top reaches half the storey height or this far above its floor, whichever is "
      "lower: tall halls and gables under a sloped roof have windows at the usual height (metres)");
    v("window_mullion_max_m", window_mullion_max_m, Ge(0),
      "window panes side by side with a gap up to this, and no wall face between, are one "
      "window (metres)");
    v("window_pane_tol_m", window_pane_tol_m, Ge(0),
      "... when their sills and heights differ by at most this (metres)");
    v("window_bar_min_ratio", window_bar_min_ratio, Gt(0).Le(1),
      "a frame bar (mullion) covers this share of the window height");
  }
  void Check() const;
};

// Doors and windows of the wall planes (cls kWall); see Opening. Sorted by
// host plane, then along the wall; deterministic.
std::vector<Opening> DetectOpenings(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                                    const OpeningOptions& options);

}  // namespace scan2bim
