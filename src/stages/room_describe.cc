// Stage "rooms": footprints, heights and adjacency of the rooms kept.
#include <cmath>
#include <cstdio>
#include <string>

#include "internal/rooms_cells.h"
#include "internal/rooms_describe.h"
#include "internal/rooms_footprint.h"
#include "scan2bim/core/log.h"
#include "scan2bim/core/math.h"

namespace scan2bim::stages::internal::rooms {
namespace {

// Heights of the floor and ceiling plane points of each room.
struct SlabHeights {
  std::vector<std::vector<double>> floor_z, ceiling_z;
};

SlabHeights RoomSlabHeights(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                            const std::vector<int32_t>& point_room, int rooms_n) {
  std::vector<PointClass> cls_of(cloud.size(), PointClass::kOther);
  for (const Plane& p : planes)
    if (p.cls == PointClass::kFloor || p.cls == PointClass::kCeiling)
      for (int32_t i : p.inliers) cls_of[i] = p.cls;
  SlabHeights h;
  h.floor_z.resize(rooms_n);
  h.ceiling_z.resize(rooms_n);
  for (size_t i = 0; i < cloud.size(); ++i) {
    int rm = point_room[i];
    if (rm < 0) continue;
    if (cls_of[i] == PointClass::kFloor) h.floor_z[rm].push_back(cloud.points[i].z());
    if (cls_of[i] == PointClass::kCeiling) h.ceiling_z[rm].push_back(cloud.points[i].z());
  }
  return h;
}

}  // namespace

// Footprint cells, storey by storey: each room's observed cells, the
// unobserved space it encloses added, the cells inside its storey's walls
// (faces spanning the storey's mid-height) removed.
void CompleteFootprintCells(const std::vector<Key>& inside, const std::vector<Key>& occupied,
                            const std::vector<Storey>& storeys, const std::vector<Plane>& planes,
                            const std::vector<Opening>& doors,
                            const stages::internal::rooms::WallTest& walls, const RoomOptions& o,
                            Groups* groups) {
  const double v = o.room_voxel_m;
  const double cos_parallel = std::cos(o.room_snap_angle_deg * kDeg);
  const std::vector<Cell2> doorways =
      stages::internal::rooms::DoorwayCells(planes, doors, 0.5 * (o.room_wall_gap_m + v), v);
  size_t filled = 0, dropped = 0;
  for (size_t s = 0; s < storeys.size(); ++s) {
    const double mid = 0.5 * (storeys[s].floor_z + storeys[s].ceiling_z);
    std::vector<stages::internal::rooms::WallLine> faces;
    for (const stages::internal::rooms::WallLine& w : walls.walls)
      if (w.z_lo <= mid && w.z_hi >= mid) faces.push_back(w);
    const std::vector<double> thickness =
        stages::internal::rooms::FaceThickness(faces, o.room_wall_gap_m, cos_parallel);
    std::vector<std::set<Cell2>*> cells;
    std::vector<char> kept;
    for (size_t l = 0; l < groups->cells.size(); ++l)
      if (groups->storey_of[l] == int(s)) {
        cells.push_back(&groups->cells[l]);
        kept.push_back(groups->room_of[l] >= 0);
      }
    std::vector<Cell2> barrier =
        stages::internal::rooms::StoreyPlanCells(occupied, storeys[s], true, v);
    const std::vector<Cell2> face_cells = stages::internal::rooms::FaceCells(faces, v);
    barrier.insert(barrier.end(), face_cells.begin(), face_cells.end());
    barrier.insert(barrier.end(), doorways.begin(), doorways.end());
    filled += stages::internal::rooms::FillShadows(
        stages::internal::rooms::StoreyPlanCells(inside, storeys[s], false, v), barrier, faces,
        thickness, walls.cos_angle, v, kept, cells);
    for (size_t l = 0; l < cells.size(); ++l)
      if (kept[l])
        dropped += stages::internal::rooms::DropWallCells(faces, thickness, v, v, cells[l]);
  }
  LogVerbose("rooms: footprints: " + std::to_string(filled) + " unobserved cells enclosed, " +
             std::to_string(dropped) + " cells inside walls removed");
}

// Rooms: footprint from the room's columns, heights from its floor and
// ceiling points (storey band when a plane is missing).
std::vector<Room> DescribeRooms(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                                const std::vector<int32_t>& point_room,
                                const std::vector<Storey>& storeys, const Groups& groups,
                                const stages::internal::rooms::WallTest& walls,
                                const RoomOptions& o) {
  const double v = o.room_voxel_m;
  const SlabHeights heights = RoomSlabHeights(cloud, planes, point_room, groups.rooms);
  const double cos_snap = std::cos(o.room_snap_angle_deg * kDeg);
  std::vector<Room> out(groups.rooms);
  for (size_t l = 0; l < groups.room_of.size(); ++l) {
    const int rm = groups.room_of[l];
    if (rm < 0) continue;
    Room& room = out[rm];
    char name[32];
    std::snprintf(name, sizeof(name), "room_%02d", rm);
    room.name = name;
    auto outline = stages::internal::rooms::OutlineOfCells(
        {groups.cells[l].begin(), groups.cells[l].end()}, v);
    outline = stages::internal::rooms::SimplifyClosed(outline, o.room_simplify_m);
    auto snapped = stages::internal::rooms::SnapEdges(outline, walls.walls, o.room_snap_m, cos_snap,
                                                      o.room_wall_margin_m, 0.5 * v);
    // Snapping may fold a polygon with short edges: keep the cell outline then.
    if (stages::internal::rooms::SignedArea(snapped) >
        0.5 * stages::internal::rooms::SignedArea(outline))
      outline = snapped;
    room.footprint = stages::internal::rooms::CleanPolygon(outline);
    room.area_m2 = stages::internal::rooms::SignedArea(outline);
    const Storey& st = storeys[groups.storey_of[l]];
    room.floor_z = Median(heights.floor_z[rm]).value_or(st.floor_z);
    room.ceiling_z = Median(heights.ceiling_z[rm]).value_or(st.ceiling_z);
    room.volume_m3 = room.area_m2 * (room.ceiling_z - room.floor_z);
  }
  return out;
}

// Adjacency: through the doors when known, else through open passages.
std::vector<RoomAdjacency> Adjacency(const VoxelGrid& g, const std::vector<Key>& inside,
                                     const stages::internal::rooms::WallTest& walls,
                                     const std::vector<Plane>& planes,
                                     const std::vector<Opening>& doors, const RoomOptions& o,
                                     std::vector<Room>* rooms_out) {
  const double v = o.room_voxel_m;
  if (!doors.empty()) {
    std::vector<int> identity(rooms_out->size());
    for (size_t i = 0; i < identity.size(); ++i) identity[i] = int(i);
    return stages::internal::rooms::DoorAdjacency(g, v, identity, doors, planes,
                                                  o.room_door_probe_m, rooms_out);
  }
  std::vector<RoomAdjacency> out;
  for (const auto& f : stages::internal::rooms::FindInterfaces(g, inside, v, walls)) {
    if (f.faces * v * v < o.room_merge_min_interface_m2) continue;
    RoomAdjacency e;
    e.a = f.a;
    e.b = f.b;
    out.push_back(e);
  }
  return out;
}

}  // namespace scan2bim::stages::internal::rooms
