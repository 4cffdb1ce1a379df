// Stage "rooms": room segmentation by 3D mathematical morphology of the empty
// space (paper 002), extended with door-sized structuring elements, storeys,
// fragment merging across free interfaces and small-room recovery.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "scan2bim/core/building_model.h"
#include "scan2bim/core/option_range.h"
#include "scan2bim/stages/working_cloud.h"

namespace scan2bim {

struct RoomOptions {
  double room_voxel_m = 0.1;
  double room_se_m = 0.0;
  double room_default_door_width_m = 0.9;
  double room_small_se_ratio = 0.5;
  int room_connectivity = 26;
  double room_contour_alpha_m = 0.75;
  double room_min_contour_area_m2 = 2.0;
  bool room_bound_by_slabs = true;
  double room_slab_close_m = 1.5;
  double room_slab_margin_m = 0.1;
  double room_min_storey_height_m = 1.8;
  double room_min_area_m2 = 1.0;
  int room_min_points = 50;
  double room_min_height_ratio = 0.5;
  double room_merge_min_interface_m2 = 0.3;
  double room_merge_max_wall_ratio = 0.3;
  double room_merge_free_area_m2 = 2.0;
  double room_wall_gap_m = 0.3;
  double room_wall_margin_m = 0.5;
  double room_wall_angle_deg = 60.0;
  double room_probe_m = 0.4;
  double room_door_probe_m = 0.6;
  double room_simplify_m = 0.15;
  double room_snap_m = 0.3;
  double room_snap_angle_deg = 15.0;
  template <class V>
  void Visit(V& v) {
    v("room_voxel_m", room_voxel_m, Gt(0),
      "voxel of the empty-space grid, thinner than the gaps in walls (metres)");
    v("room_se_m", room_se_m, Ge(0),
      "side of the erosion cube (metres); 0 = auto from the widest interior door");
    v("room_default_door_width_m", room_default_door_width_m, Gt(0),
      "erosion cube side when no doors are known (metres)");
    v("room_small_se_ratio", room_small_se_ratio, Gt(0).Le(1),
      "small-room pass: cube side as a share of the main cube");
    v("room_connectivity", room_connectivity, OneOf({6, 18, 26}),
      "voxel connectivity: 6, 18 or 26");
    v("room_contour_alpha_m", room_contour_alpha_m, Gt(0),
      "alpha radius of the building contour (metres)");
    v("room_min_contour_area_m2", room_min_contour_area_m2, Ge(0),
      "contour parts smaller than this are outside surfaces (m2)");
    v("room_bound_by_slabs", room_bound_by_slabs,
      "rooms lie under a ceiling or over a floor of their storey: rays through open sides and "
      "glazing do not make room outside the building");
    v("room_slab_close_m", room_slab_close_m, Ge(0),
      "slab bound: floor/ceiling coverage gaps up to twice this are closed (metres)");
    v("room_slab_margin_m", room_slab_margin_m, Ge(0),
      "slab bound: the covered area is grown by this (metres)");
    v("room_min_storey_height_m", room_min_storey_height_m, Gt(0),
      "floor planes closer than this in z belong to one storey (metres)");
    v("room_min_area_m2", room_min_area_m2, Ge(0), "smallest room footprint (m2)");
    v("room_min_points", room_min_points, Ge(0),
      "a room must be faced by at least this many points");
    v("room_min_height_ratio", room_min_height_ratio, Ge(0).Le(1),
      "small-room pass: a core must span this share of the storey height");
    v("room_merge_min_interface_m2", room_merge_min_interface_m2, Ge(0),
      "fragments merge when they touch over at least this free area (m2) ...");
    v("room_merge_max_wall_ratio", room_merge_max_wall_ratio, Ge(0).Le(1),
      "... of which at most this share lies in a wall (a doorway)");
    v("room_merge_free_area_m2", room_merge_free_area_m2, Ge(0),
      "fragments merge anyway when this much of their interface is off walls: wider than a "
      "doorway (m2)");
    v("room_wall_gap_m", room_wall_gap_m, Ge(0),
      "an interface this close to a wall face is a doorway in it (metres)");
    v("room_wall_margin_m", room_wall_margin_m, Ge(0),
      "wall extents grow by this when testing doorways (metres)");
    v("room_wall_angle_deg", room_wall_angle_deg, Ge(0).Le(90),
      "an interface lies in a wall when their normals are within this angle (degrees)");
    v("room_probe_m", room_probe_m, Ge(0),
      "points take the room found this far along their normal (metres)");
    v("room_door_probe_m", room_door_probe_m, Ge(0),
      "doors: rooms looked up this far in front of and behind them (metres)");
    v("room_simplify_m", room_simplify_m, Ge(0),
      "footprint simplification (Douglas-Peucker) tolerance (metres)");
    v("room_snap_m", room_snap_m, Ge(0), "footprint edges snap to wall faces this close (metres)");
    v("room_snap_angle_deg", room_snap_angle_deg, Ge(0).Le(90),
      "footprint edges snap to wall faces this parallel (degrees)");
  }
  void Check() const;
};

struct RoomAdjacency {
  int a = -1, b = -1;  // room indices, a < b
  int door = -1;       // index into the doors given; -1 = an open passage found in the grid
};

struct RoomResult {
  // name "room_00"..; footprint CCW and simplified; doors index the doors given.
  std::vector<Room> rooms;
  std::vector<int32_t> point_room;  // per working point; -1 = no room (outside, unseen)
  std::vector<RoomAdjacency> adjacency;
  int storeys = 0;
  double se_m = 0.0;  // erosion cube side used
};

// planes: classified (floors, ceilings, walls); doors: Opening with cls kDoor
// (may be empty).
RoomResult SegmentRooms(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                        const std::vector<Opening>& doors, const RoomOptions& options);

}  // namespace scan2bim
