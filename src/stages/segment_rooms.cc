// Stage "rooms" (paper 002): voxelise, keep the empty voxels inside the
// building contour and a storey band, erode with a door-wide cube, label the
// cores, grow them back, merge fragments not separated by a wall, then label
// the points and build footprints and the door graph.
#include "scan2bim/stages/segment_rooms.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>

#include "internal/rooms_cells.h"
#include "internal/rooms_describe.h"
#include "internal/rooms_footprint.h"
#include "internal/rooms_graph.h"
#include "internal/rooms_grid.h"
#include "internal/rooms_space.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/log.h"
#include "scan2bim/core/math.h"
#include "scan2bim/core/options.h"

namespace scan2bim {

void RoomOptions::Check() const { CheckOptionRanges("rooms", *this); }

namespace {

using stages::internal::rooms::Cell2;
using stages::internal::rooms::CellOf;
using stages::internal::rooms::Groups;
using stages::internal::rooms::Key;
using stages::internal::rooms::Pack;
using stages::internal::rooms::Storey;
using stages::internal::rooms::Unpack;
using stages::internal::rooms::VoxelGrid;

// Columns either side of a plan cell searched for a storey's top: a far
// ceiling is sampled at decimetres.
constexpr int kCoverSearchCells = 1;

// Whether something lies above q up to a voxel over its storey's band (a
// ceiling, lights, ducts): outside an exterior door there is sky.
bool UnderCover(const VoxelGrid& g, const std::vector<Storey>& storeys, const Eigen::Vector3d& q,
                double v) {
  const int i = CellOf(q.x(), v), j = CellOf(q.y(), v), k = CellOf(q.z(), v);
  for (const Storey& st : storeys) {
    if (k < st.band_lo || k > st.band_hi) continue;
    for (int di = -kCoverSearchCells; di <= kCoverSearchCells; ++di)
      for (int dj = -kCoverSearchCells; dj <= kCoverSearchCells; ++dj)
        for (int kk = k; kk <= st.band_hi + 1; ++kk) {
          const stages::internal::rooms::Voxel* w = g.Find(i + di, j + dj, kk);
          if (w && w->state == stages::internal::rooms::kOccupied) return true;
        }
  }
  return false;
}

// Structuring element: as wide as the widest interior door (both sides
// inside the building and under its top), else the widest door with both
// sides inside, else the widest door, else the default door width. An
// exterior double door opening onto ground at the floor's level has free
// space inside the contour on both sides; a cube that wide erodes away
// the cores of the small rooms.
double StructuringElementM(const VoxelGrid& g, const std::vector<Storey>& storeys,
                           const std::vector<Plane>& planes, const std::vector<Opening>& doors,
                           const RoomOptions& o) {
  double se = o.room_se_m, covered = 0, widest_any = 0;
  if (se > 0) return se;
  const double v = o.room_voxel_m;
  auto inside_at = [&](const Eigen::Vector3d& q) {
    const stages::internal::rooms::Voxel* w =
        g.Find(CellOf(q.x(), v), CellOf(q.y(), v), CellOf(q.z(), v));
    return w && w->state != stages::internal::rooms::kOutside;
  };
  std::map<int, const Plane*> plane_by_id;
  for (const Plane& p : planes) plane_by_id[p.id] = &p;
  for (const Opening& d : doors) {
    widest_any = std::max(widest_any, d.width_m);
    auto it = plane_by_id.find(d.host_plane);
    if (it == plane_by_id.end()) continue;
    Eigen::Vector3d n(it->second->normal.x(), it->second->normal.y(), 0);
    if (n.norm() == 0) continue;
    n.normalize();
    const Eigen::Vector3d a = d.center + o.room_door_probe_m * n;
    const Eigen::Vector3d b = d.center - o.room_door_probe_m * n;
    if (!inside_at(a) || !inside_at(b)) continue;
    se = std::max(se, d.width_m);
    if (UnderCover(g, storeys, a, v) && UnderCover(g, storeys, b, v))
      covered = std::max(covered, d.width_m);
  }
  if (covered > 0) return covered;
  if (se <= 0) se = widest_any > 0 ? widest_any : o.room_default_door_width_m;
  return se;
}

// Half side r (voxels) of the erosion cube that closes a doorway se wide: the
// doorway holds up to floor(se / v) whole free voxels side by side, and a cube
// of 2r + 1 voxels removes a run of n only when 2r + 1 > n. (r = floor(se / 2v)
// left a one-voxel thread through a door whose width is an odd number of
// voxels, e.g. 0.98 m at 0.1 m, which joined the rooms on both sides.)
int ErosionHalfSide(double se, double v) {
  const int n = int(std::floor(se / v + 1e-9));
  return std::max(1, (n + 1) / 2);
}

struct CoreLabels {
  int first_pass = 0;  // labels of the door-wide cube's cores: [0, first_pass)
  int count = 0;       // then the small rooms' cores: [first_pass, count)
};

// Unlabels the small-room cores [first_pass, labels) that, grown back by r2,
// would span less than room_min_height_ratio of their storey's height.
void DropLowCores(const std::vector<Key>& inside, const std::vector<Storey>& storeys,
                  const CoreLabels& labels, int r2, const RoomOptions& o, VoxelGrid* g) {
  const int first_pass = labels.first_pass, n = labels.count;
  std::vector<int> zlo(n, 1 << 30), zhi(n, -(1 << 30));
  for (Key key : inside) {
    int i, j, k;
    Unpack(key, &i, &j, &k);
    int l = g->Find(i, j, k)->label;
    if (l >= first_pass) zlo[l] = std::min(zlo[l], k), zhi[l] = std::max(zhi[l], k);
  }
  std::vector<char> low(n, 0);
  for (int l = first_pass; l < n; ++l)
    for (const Storey& st : storeys)
      if (zlo[l] >= st.band_lo && zlo[l] <= st.band_hi)
        low[l] =
            zhi[l] - zlo[l] + 1 + 2 * r2 < o.room_min_height_ratio * (st.band_hi - st.band_lo + 1);
  for (Key key : inside) {
    int i, j, k;
    Unpack(key, &i, &j, &k);
    stages::internal::rooms::Voxel* w = g->Find(i, j, k);
    if (w->label >= first_pass && low[w->label]) w->label = -1;
  }
}

// Erosion by a cube of half side r, cores, growth back (paper 002 §3.3-3.5).
// Small rooms: the erosion may leave no core in a small cluttered room; a
// smaller cube (r2) finds it in what is left, if it spans most of the storey.
CoreLabels LabelCores(const std::vector<Key>& inside, const std::vector<Storey>& storeys, int r,
                      int r2, const RoomOptions& o, VoxelGrid* g) {
  const int conn = o.room_connectivity;
  CoreLabels labels;
  stages::internal::rooms::Erode(g, inside, stages::internal::rooms::kInside,
                                 stages::internal::rooms::kCore, r);
  labels.first_pass =
      stages::internal::rooms::LabelComponents(g, inside, stages::internal::rooms::kCore, conn, 0);
  stages::internal::rooms::Grow(g, inside, stages::internal::rooms::kInside, conn, r);
  for (Key key : inside) {
    int i, j, k;
    Unpack(key, &i, &j, &k);
    stages::internal::rooms::Voxel* w = g->Find(i, j, k);
    if (w->label < 0) w->mask |= stages::internal::rooms::kLeft;
  }
  stages::internal::rooms::Erode(g, inside, stages::internal::rooms::kLeft,
                                 stages::internal::rooms::kCore2, r2);
  labels.count = stages::internal::rooms::LabelComponents(
      g, inside, stages::internal::rooms::kCore2, conn, labels.first_pass);
  DropLowCores(inside, storeys, labels, r2, o, g);
  stages::internal::rooms::Grow(g, inside, stages::internal::rooms::kLeft, conn, r2);
  return labels;
}

// The wall planes as plan lines, with the tolerances of the rooms options.
stages::internal::rooms::WallTest WallLines(const std::vector<Plane>& planes,
                                            const RoomOptions& o) {
  stages::internal::rooms::WallTest walls;
  walls.gap_m = o.room_wall_gap_m;
  walls.margin_m = o.room_wall_margin_m;
  walls.cos_angle = std::cos(o.room_wall_angle_deg * kDeg);
  for (const Plane& p : planes) {
    if (p.cls != PointClass::kWall) continue;
    Eigen::Vector2d n(p.normal.x(), p.normal.y());
    if (n.norm() < 1e-6) continue;
    stages::internal::rooms::WallLine w;
    w.n = n / n.norm();
    w.d = (p.offset - p.normal.z() * p.centroid.z()) / n.norm();
    w.lo = p.min.head<2>();
    w.hi = p.max.head<2>();
    w.z_lo = p.min.z();
    w.z_hi = p.max.z();
    walls.walls.push_back(w);
  }
  return walls;
}

// What is left fills from the nearest label, first without crossing a
// wall's thickness, so that a room does not flood its neighbour's corners
// through a doorway; the doorways last.
void FillFromNearest(const stages::internal::rooms::WallTest& walls, const std::vector<Key>& inside,
                     const RoomOptions& o, VoxelGrid* g) {
  const double v = o.room_voxel_m;
  for (Key key : inside) {
    int i, j, k;
    Unpack(key, &i, &j, &k);
    const Eigen::Vector2d c((i + 0.5) * v, (j + 0.5) * v);
    stages::internal::rooms::Voxel* w = g->Find(i, j, k);
    for (const stages::internal::rooms::WallLine& wall : walls.walls) {
      const double ahead = wall.n.dot(c) - wall.d;  // > 0 on the room side of the face
      if (ahead > 0.5 * v || ahead < -o.room_wall_gap_m) continue;
      Eigen::Vector2d lo = wall.lo.array() - o.room_wall_margin_m;
      Eigen::Vector2d hi = wall.hi.array() + o.room_wall_margin_m;
      if ((c.array() < lo.array()).any() || (c.array() > hi.array()).any()) continue;
      w->mask |= stages::internal::rooms::kTemp1;
      break;
    }
  }
  stages::internal::rooms::Grow(g, inside, stages::internal::rooms::kInside, o.room_connectivity,
                                -1, stages::internal::rooms::kTemp1);
  stages::internal::rooms::Grow(g, inside, stages::internal::rooms::kInside, o.room_connectivity,
                                -1);
}

// Merges the fragments touching over a wide interface that is not a
// doorway, relabelling the voxels by group; returns the number of groups.
int MergeTouching(const stages::internal::rooms::WallTest& walls, const std::vector<Key>& inside,
                  const std::vector<Storey>& storeys, const CoreLabels& labels,
                  const RoomOptions& o, VoxelGrid* g) {
  const double v = o.room_voxel_m;
  auto interfaces = stages::internal::rooms::FindInterfaces(*g, inside, v, walls);
  std::vector<int> merged = stages::internal::rooms::MergeFragments(
      labels.first_pass, labels.count, interfaces,
      stages::internal::rooms::LabelsThroughWalls(*g, inside, storeys, walls, labels.first_pass,
                                                  labels.count, o),
      v, o.room_merge_min_interface_m2, o.room_merge_max_wall_ratio, o.room_merge_free_area_m2);
  for (const auto& f : interfaces)
    LogVerbose("rooms: labels " + std::to_string(f.a) + "-" + std::to_string(f.b) + ": " +
               std::to_string(f.faces) + " faces, " + std::to_string(f.wall_faces) +
               " in walls -> " + (merged[f.a] == merged[f.b] ? "merged" : "kept"));
  LogVerbose("rooms: " + std::to_string(labels.first_pass) + " cores, " +
             std::to_string(labels.count - labels.first_pass) + " small-room cores, " +
             std::to_string(inside.size()) + " inside voxels, " +
             std::to_string(walls.walls.size()) + " walls");
  int groups = 0;
  for (int m : merged) groups = std::max(groups, m + 1);
  for (Key key : inside) {
    int i, j, k;
    Unpack(key, &i, &j, &k);
    stages::internal::rooms::Voxel* w = g->Find(i, j, k);
    if (w->label >= 0) w->label = merged[w->label];
  }
  return groups;
}

// Keeps the groups that were seen (points face them) and are large enough,
// relabelling the voxels by room.
Groups KeepRooms(const WorkingCloud& cloud, const std::vector<Key>& inside,
                 const std::vector<Storey>& storeys, int groups, const RoomOptions& o,
                 VoxelGrid* g) {
  const double v = o.room_voxel_m;
  std::vector<char> by_probe;
  std::vector<int32_t> point_label =
      stages::internal::rooms::LabelPoints(cloud, *g, v, o.room_probe_m, &by_probe);
  std::vector<int> support(groups, 0);
  for (size_t i = 0; i < cloud.size(); ++i)
    if (by_probe[i] && point_label[i] >= 0) ++support[point_label[i]];
  Groups out;
  out.cells.resize(groups);
  out.storey_of.assign(groups, 0);
  for (Key key : inside) {
    int i, j, k;
    Unpack(key, &i, &j, &k);
    const stages::internal::rooms::Voxel* w = g->Find(i, j, k);
    const int l = w->label;
    if (l < 0) continue;
    if (!(w->mask & stages::internal::rooms::kUnseen))
      out.cells[l].insert({i, j});  // footprints: observed space
    for (size_t s = 0; s < storeys.size(); ++s)
      if (k >= storeys[s].band_lo && k <= storeys[s].band_hi) out.storey_of[l] = int(s);
  }
  out.room_of.assign(groups, -1);
  for (int l = 0; l < groups; ++l)
    if (support[l] >= o.room_min_points && out.cells[l].size() * v * v >= o.room_min_area_m2)
      out.room_of[l] = out.rooms++;
  for (Key key : inside) {
    int i, j, k;
    Unpack(key, &i, &j, &k);
    stages::internal::rooms::Voxel* w = g->Find(i, j, k);
    if (w->label >= 0) w->label = out.room_of[w->label];
  }
  return out;
}

}  // namespace

RoomResult SegmentRooms(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                        const std::vector<Opening>& doors, const RoomOptions& o) {
  o.Check();
  RoomResult result;
  result.point_room.assign(cloud.size(), -1);
  if (cloud.size() == 0) return result;
  const double v = o.room_voxel_m;
  const std::vector<Storey> storeys = stages::internal::rooms::FindStoreys(cloud, planes, o);
  result.storeys = int(storeys.size());

  VoxelGrid g;
  const std::vector<Key> occupied = stages::internal::rooms::MarkOccupied(cloud, v, &g);
  std::vector<Key> inside =
      stages::internal::rooms::MarkInside(cloud, planes, storeys, occupied, o, &g);
  std::vector<Key> unseen;
  if (stages::internal::rooms::HasOrigins(cloud)) {
    unseen = stages::internal::rooms::SplitUnseen(cloud, v, &g, &inside);
    const size_t restored =
        stages::internal::rooms::RestoreEnclosedUnseen(&g, o.room_connectivity, &inside, &unseen);
    LogVerbose("rooms: " + std::to_string(unseen.size() + restored) + " unseen voxels, " +
               std::to_string(restored) + " of them in parts touching no observed space");
  }

  const double se = StructuringElementM(g, storeys, planes, doors, o);
  result.se_m = se;
  const int r = ErosionHalfSide(se, v);
  const int r2 = std::max(1, int(std::floor(r * o.room_small_se_ratio)));
  const CoreLabels labels = LabelCores(inside, storeys, r, r2, o, &g);
  const stages::internal::rooms::WallTest walls = WallLines(planes, o);
  FillFromNearest(walls, inside, o, &g);
  const int groups = MergeTouching(walls, inside, storeys, labels, o, &g);

  // Unseen space joins the room next to it only now, so that it neither
  // erodes nor links rooms through unobserved wall segments. It joins all
  // the way: a sweep that looked into a room through its door saw a cone of
  // it, and the points beyond the cone face the unseen rest (footprints
  // keep to the observed cells).
  if (!unseen.empty()) {
    inside.insert(inside.end(), unseen.begin(), unseen.end());
    stages::internal::rooms::Grow(&g, inside, stages::internal::rooms::kUnseen, o.room_connectivity,
                                  -1);
  }

  Groups kept = KeepRooms(cloud, inside, storeys, groups, o, &g);
  CompleteFootprintCells(inside, occupied, storeys, planes, doors, walls, o, &kept);
  std::vector<char> by_probe;
  result.point_room = stages::internal::rooms::LabelPoints(cloud, g, v, o.room_probe_m, &by_probe);
  result.rooms = DescribeRooms(cloud, planes, result.point_room, storeys, kept, walls, o);
  result.adjacency = Adjacency(g, inside, walls, planes, doors, o, &result.rooms);
  LogVerbose("rooms: " + std::to_string(kept.rooms) + " rooms in " +
             std::to_string(storeys.size()) + " storeys, cube " + std::to_string(se) + " m, grid " +
             std::to_string(g.bytes() >> 20) + " MB");
  return result;
}

}  // namespace scan2bim
