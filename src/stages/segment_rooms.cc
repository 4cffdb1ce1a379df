// Stage "rooms" (paper 002): voxelise, keep the empty voxels inside the
// building contour and a storey band, erode with a door-wide cube, label the
// cores, grow them back, merge fragments not separated by a wall, then label
// the points and build footprints and the door graph.
#include "scan2bim/stages/segment_rooms.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "internal/rooms_footprint.h"
#include "internal/rooms_graph.h"
#include "internal/rooms_grid.h"
#include "internal/rooms_slab_zone.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/log.h"

namespace scan2bim {

void RoomOptions::Check() const {
  auto fail = [](const std::string& cause) { throw Error("rooms", "", cause); };
  if (!(room_voxel_m > 0)) fail("room_voxel_m must be > 0");
  if (!(room_se_m >= 0)) fail("room_se_m must be >= 0 (0 = auto)");
  if (!(room_default_door_width_m > 0)) fail("room_default_door_width_m must be > 0");
  if (!(room_small_se_ratio > 0 && room_small_se_ratio <= 1))
    fail("room_small_se_ratio must be in (0, 1]");
  if (room_connectivity != 6 && room_connectivity != 18 && room_connectivity != 26)
    fail("room_connectivity must be 6, 18 or 26");
  if (!(room_contour_alpha_m > 0)) fail("room_contour_alpha_m must be > 0");
  if (!(room_min_storey_height_m > 0)) fail("room_min_storey_height_m must be > 0");
  if (!(room_min_height_ratio >= 0 && room_min_height_ratio <= 1))
    fail("room_min_height_ratio must be in [0, 1]");
  if (!(room_merge_max_wall_ratio >= 0 && room_merge_max_wall_ratio <= 1))
    fail("room_merge_max_wall_ratio must be in [0, 1]");
  if (!(room_wall_angle_deg >= 0 && room_wall_angle_deg <= 90) ||
      !(room_snap_angle_deg >= 0 && room_snap_angle_deg <= 90))
    fail("angles must be in [0, 90] degrees");
  if (!(room_min_contour_area_m2 >= 0) || !(room_min_area_m2 >= 0) || room_min_points < 0 ||
      !(room_merge_min_interface_m2 >= 0) || !(room_merge_free_area_m2 >= 0) ||
      !(room_wall_gap_m >= 0) || !(room_wall_margin_m >= 0) || !(room_probe_m >= 0) ||
      !(room_door_probe_m >= 0) || !(room_slab_close_m >= 0) || !(room_slab_margin_m >= 0) ||
      !(room_simplify_m >= 0) || !(room_snap_m >= 0))
    fail("thresholds must be >= 0");
}

namespace {

using rooms::Key;
using rooms::Pack;
using rooms::Unpack;
using rooms::VoxelGrid;
constexpr double kDeg = M_PI / 180.0;

struct Storey {
  double floor_z = 0, ceiling_z = 0;
};

// A floor plane belongs to a storey whose floor level is this close (metres).
constexpr double kSlabLevelTolM = 0.3;

// Storeys from the floor planes (a new storey starts a storey height above
// the last), each up to its highest ceiling below the next floor; the cloud's
// z extent stands in for missing floors and ceilings (cropped scans).
std::vector<Storey> FindStoreys(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                                const RoomOptions& o) {
  std::vector<const Plane*> floors, ceilings;
  for (const Plane& p : planes) {
    if (p.cls == PointClass::kFloor) floors.push_back(&p);
    if (p.cls == PointClass::kCeiling) ceilings.push_back(&p);
  }
  std::sort(floors.begin(), floors.end(),
            [](const Plane* a, const Plane* b) { return a->centroid.z() < b->centroid.z(); });
  double zmin = cloud.points[0].z(), zmax = zmin;
  for (const auto& p : cloud.points)
    zmin = std::min<double>(zmin, p.z()), zmax = std::max<double>(zmax, p.z());
  std::vector<Storey> storeys;
  std::vector<double> group_area;
  double group_start = 0;
  for (const Plane* f : floors) {
    const double z = f->centroid.z();
    if (storeys.empty() || z > group_start + o.room_min_storey_height_m) {
      storeys.push_back({z, zmax});
      group_area.push_back(f->area_m2);
      group_start = z;
    } else if (f->area_m2 > group_area.back()) {  // the main floor level of the storey
      storeys.back().floor_z = z;
      group_area.back() = f->area_m2;
    }
  }
  if (storeys.empty()) storeys.push_back({zmin, zmax});
  for (size_t s = 0; s < storeys.size(); ++s) {
    const double top = s + 1 < storeys.size() ? storeys[s + 1].floor_z : zmax + o.room_voxel_m;
    double ceiling = -1e300;
    for (const Plane* c : ceilings) {
      // A sloped ceiling (roof underside) bounds its storey at its top.
      const double z = c->sloped ? c->max.z() : c->centroid.z();
      if (z > storeys[s].floor_z + o.room_voxel_m && z < top) ceiling = std::max(ceiling, z);
    }
    if (ceiling == -1e300) {  // no ceiling plane: the highest point of the storey
      for (const auto& p : cloud.points)
        if (p.z() > storeys[s].floor_z && p.z() < top) ceiling = std::max<double>(ceiling, p.z());
    }
    storeys[s].ceiling_z = ceiling == -1e300 ? top : ceiling;
  }
  return storeys;
}

// Plan cells (side v) holding points of a floor of storey st and of a
// ceiling above it, closed by one cell (sampling gaps far from the sensor).
std::vector<rooms::Cell2> SlabCoveredCells(const WorkingCloud& cloud,
                                           const std::vector<Plane>& planes, const Storey& st,
                                           double v) {
  std::set<rooms::Cell2> floor, ceiling;
  auto at = [v](const Eigen::Vector3f& p) {
    return rooms::Cell2(int(std::floor(p.x() / v)), int(std::floor(p.y() / v)));
  };
  for (const Plane& p : planes) {
    if (!rooms::SlabOfStorey(p, st.floor_z, st.ceiling_z, kSlabLevelTolM)) continue;
    for (int32_t i : p.inliers)
      (p.cls == PointClass::kFloor ? floor : ceiling).insert(at(cloud.points[i]));
  }
  std::set<rooms::Cell2> both;
  for (const rooms::Cell2& c : floor)
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj) {
        const rooms::Cell2 n(c.first + di, c.second + dj);
        if (ceiling.count(n) || ceiling.count(c)) both.insert(n);
      }
  return {both.begin(), both.end()};
}

double Median(std::vector<double> z) {
  if (z.empty()) return std::nan("");
  std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
  return z[z.size() / 2];
}

}  // namespace

RoomResult SegmentRooms(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                        const std::vector<Opening>& doors, const RoomOptions& o) {
  o.Check();
  RoomResult result;
  result.point_room.assign(cloud.size(), -1);
  if (cloud.size() == 0) return result;
  const double v = o.room_voxel_m;
  auto cell = [v](double x) { return int(std::floor(x / v)); };
  const std::vector<Storey> storeys = FindStoreys(cloud, planes, o);
  result.storeys = int(storeys.size());

  // Occupied voxels.
  VoxelGrid g;
  std::vector<Key> occupied;
  for (const auto& p : cloud.points) {
    rooms::Voxel& w = g.At(cell(p.x()), cell(p.y()), cell(p.z()));
    if (w.state == rooms::kOccupied) continue;
    w.state = rooms::kOccupied;
    occupied.push_back(Pack(cell(p.x()), cell(p.y()), cell(p.z())));
  }
  std::sort(occupied.begin(), occupied.end());

  // Empty voxels inside the building contour of each storey and its band.
  std::vector<Key> inside;
  std::vector<int> band_lo(storeys.size()), band_hi(storeys.size());
  for (size_t s = 0; s < storeys.size(); ++s) {
    const Storey& st = storeys[s];
    std::vector<rooms::Cell2> occ2;
    for (Key key : occupied) {
      int i, j, k;
      Unpack(key, &i, &j, &k);
      double zc = (k + 0.5) * v;  // floor and ceiling layers cover everything: skip them
      if (zc > st.floor_z + v && zc < st.ceiling_z - v) occ2.emplace_back(i, j);
    }
    std::sort(occ2.begin(), occ2.end());
    occ2.erase(std::unique(occ2.begin(), occ2.end()), occ2.end());
    auto cells = rooms::BuildingCells(occ2, v, o.room_contour_alpha_m, o.room_min_contour_area_m2);
    if (cells.empty() && !occ2.empty()) {  // no closed contour (cropped scan): its bounding box
      rooms::Cell2 lo = occ2.front(), hi = occ2.front();
      for (const auto& c : occ2) {
        lo = {std::min(lo.first, c.first), std::min(lo.second, c.second)};
        hi = {std::max(hi.first, c.first), std::max(hi.second, c.second)};
      }
      for (int i = lo.first; i <= hi.first; ++i)
        for (int j = lo.second; j <= hi.second; ++j) cells.emplace_back(i, j);
    }
    // A partial scan's rooms open onto unscanned space through their doors,
    // so the contour leaks: cells under a ceiling and over a floor of this
    // storey are inside whatever the contour says.
    const std::vector<rooms::Cell2> covered = SlabCoveredCells(cloud, planes, st, v);
    cells.insert(cells.end(), covered.begin(), covered.end());
    std::sort(cells.begin(), cells.end());
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
    rooms::SlabZoneParams zone;
    zone.floor_z = st.floor_z;
    zone.ceiling_z = st.ceiling_z;
    zone.cell_m = v;
    zone.close_m = o.room_slab_close_m;
    zone.margin_m = o.room_slab_margin_m;
    if (o.room_bound_by_slabs) cells = rooms::KeepInSlabZone(cloud, planes, zone, std::move(cells));
    band_lo[s] = cell(st.floor_z) + (((cell(st.floor_z) + 0.5) * v > st.floor_z) ? 0 : 1);
    band_hi[s] = cell(st.ceiling_z) - (((cell(st.ceiling_z) + 0.5) * v < st.ceiling_z) ? 0 : 1);
    for (const auto& c : cells)
      for (int k = band_lo[s]; k <= band_hi[s]; ++k) {
        rooms::Voxel& w = g.At(c.first, c.second, k);
        if (w.state != rooms::kOutside) continue;
        w.state = rooms::kEmpty;
        w.mask = rooms::kInside;
        inside.push_back(Pack(c.first, c.second, k));
      }
  }
  // With sensor origins, empty means observed empty: voxels no ray crossed
  // (shadows, walls hidden behind furniture or a door leaf) would otherwise
  // join rooms through unseen wall segments.
  std::vector<Key> unseen;
  bool origins = false;
  for (size_t i = 0; i < cloud.size() && !origins; ++i)
    origins = cloud.origin_index.size() == cloud.size() && cloud.origin_index[i] >= 0;
  if (origins) {
    auto carve = [&](size_t i, int32_t oi) {
      if (oi < 0 || oi >= int32_t(cloud.sensor_origins.size())) return;
      const Eigen::Vector3d a = cloud.sensor_origins[oi].cast<double>();
      const Eigen::Vector3d d = cloud.points[i].cast<double>() - a;
      const double len = d.norm();
      for (double t = 0; t < len - 0.5 * v; t += 0.5 * v) {
        Eigen::Vector3d q = a + (t / len) * d;
        rooms::Voxel* w = g.Find(cell(q.x()), cell(q.y()), cell(q.z()));
        if (w && w->state == rooms::kEmpty) w->mask |= rooms::kSeen;
      }
    };
    // Virtual viewpoints: each point carves the lines of sight of every
    // viewpoint that sees it (view_offsets), real origins the one ray measured.
    const bool all_views = !cloud.view_offsets.empty();
    for (size_t i = 0; i < cloud.size(); ++i) {
      if (!all_views) {
        carve(i, cloud.origin_index[i]);
        continue;
      }
      for (uint32_t k = cloud.view_offsets[i]; k < cloud.view_offsets[i + 1]; ++k)
        carve(i, cloud.views[k]);
    }
    size_t kept = 0;
    for (Key key : inside) {
      int i, j, k;
      Unpack(key, &i, &j, &k);
      rooms::Voxel* w = g.Find(i, j, k);
      if (w->mask & rooms::kSeen) {
        inside[kept++] = key;
      } else {
        w->mask = rooms::kUnseen;
        unseen.push_back(key);
      }
    }
    inside.resize(kept);
  }
  auto voxel_at = [&](const Eigen::Vector3d& q) {
    return g.Find(cell(q.x()), cell(q.y()), cell(q.z()));
  };

  // Structuring element: as wide as the widest interior door (both sides
  // inside the building), else the default door width.
  std::map<int, const Plane*> plane_by_id;
  for (const Plane& p : planes) plane_by_id[p.id] = &p;
  double se = o.room_se_m, widest_any = 0;
  if (se <= 0) {
    for (const Opening& d : doors) {
      widest_any = std::max(widest_any, d.width_m);
      auto it = plane_by_id.find(d.host_plane);
      if (it == plane_by_id.end()) continue;
      Eigen::Vector3d n(it->second->normal.x(), it->second->normal.y(), 0);
      if (n.norm() == 0) continue;
      n.normalize();
      const rooms::Voxel* a = voxel_at(d.center + o.room_door_probe_m * n);
      const rooms::Voxel* b = voxel_at(d.center - o.room_door_probe_m * n);
      bool in_a = a && a->state != rooms::kOutside, in_b = b && b->state != rooms::kOutside;
      if (in_a && in_b) se = std::max(se, d.width_m);
    }
    if (se <= 0) se = widest_any > 0 ? widest_any : o.room_default_door_width_m;
  }
  result.se_m = se;
  const int r = std::max(1, int(std::floor(se / (2 * v))));
  const int r2 = std::max(1, int(std::floor(r * o.room_small_se_ratio)));

  // Erosion, cores, growth back (paper 002 §3.3-3.5).
  const int conn = o.room_connectivity;
  rooms::Erode(&g, inside, rooms::kInside, rooms::kCore, r);
  int labels = rooms::LabelComponents(&g, inside, rooms::kCore, conn, 0);
  const int first_pass = labels;
  rooms::Grow(&g, inside, rooms::kInside, conn, r);
  // Small rooms: the erosion may leave no core in a small cluttered room; a
  // smaller cube finds it in what is left, if it spans most of the storey.
  for (Key key : inside) {
    int i, j, k;
    Unpack(key, &i, &j, &k);
    rooms::Voxel* w = g.Find(i, j, k);
    if (w->label < 0) w->mask |= rooms::kLeft;
  }
  rooms::Erode(&g, inside, rooms::kLeft, rooms::kCore2, r2);
  labels = rooms::LabelComponents(&g, inside, rooms::kCore2, conn, labels);
  {
    std::vector<int> zlo(labels, 1 << 30), zhi(labels, -(1 << 30));
    for (Key key : inside) {
      int i, j, k;
      Unpack(key, &i, &j, &k);
      int l = g.Find(i, j, k)->label;
      if (l >= first_pass) zlo[l] = std::min(zlo[l], k), zhi[l] = std::max(zhi[l], k);
    }
    std::vector<char> low(labels, 0);
    for (int l = first_pass; l < labels; ++l)
      for (size_t s = 0; s < storeys.size(); ++s)
        if (zlo[l] >= band_lo[s] && zlo[l] <= band_hi[s])
          low[l] = zhi[l] - zlo[l] + 1 + 2 * r2 <
                   o.room_min_height_ratio * (band_hi[s] - band_lo[s] + 1);
    for (Key key : inside) {
      int i, j, k;
      Unpack(key, &i, &j, &k);
      rooms::Voxel* w = g.Find(i, j, k);
      if (w->label >= first_pass && low[w->label]) w->label = -1;
    }
  }
  rooms::Grow(&g, inside, rooms::kLeft, conn, r2);

  // What is left fills from the nearest label, first without crossing a
  // wall's thickness, so that a room does not flood its neighbour's corners
  // through a doorway; the doorways last.
  rooms::WallTest walls;
  walls.gap_m = o.room_wall_gap_m;
  walls.margin_m = o.room_wall_margin_m;
  walls.cos_angle = std::cos(o.room_wall_angle_deg * kDeg);
  for (const Plane& p : planes) {
    if (p.cls != PointClass::kWall) continue;
    Eigen::Vector2d n(p.normal.x(), p.normal.y());
    if (n.norm() < 1e-6) continue;
    rooms::WallLine w;
    w.n = n / n.norm();
    w.d = (p.offset - p.normal.z() * p.centroid.z()) / n.norm();
    w.lo = p.min.head<2>();
    w.hi = p.max.head<2>();
    walls.walls.push_back(w);
  }
  for (Key key : inside) {
    int i, j, k;
    Unpack(key, &i, &j, &k);
    const Eigen::Vector2d c((i + 0.5) * v, (j + 0.5) * v);
    rooms::Voxel* w = g.Find(i, j, k);
    for (const rooms::WallLine& wall : walls.walls) {
      const double ahead = wall.n.dot(c) - wall.d;  // > 0 on the room side of the face
      if (ahead > 0.5 * v || ahead < -o.room_wall_gap_m) continue;
      Eigen::Vector2d lo = wall.lo.array() - o.room_wall_margin_m;
      Eigen::Vector2d hi = wall.hi.array() + o.room_wall_margin_m;
      if ((c.array() < lo.array()).any() || (c.array() > hi.array()).any()) continue;
      w->mask |= rooms::kTemp1;
      break;
    }
  }
  rooms::Grow(&g, inside, rooms::kInside, conn, -1, rooms::kTemp1);
  rooms::Grow(&g, inside, rooms::kInside, conn, -1);

  // Merge fragments touching over a wide interface that is not a doorway.
  auto interfaces = rooms::FindInterfaces(g, inside, v, walls);
  std::vector<int> merged =
      rooms::MergeFragments(labels, interfaces, v, o.room_merge_min_interface_m2,
                            o.room_merge_max_wall_ratio, o.room_merge_free_area_m2);
  for (const auto& f : interfaces)
    LogVerbose("rooms: labels " + std::to_string(f.a) + "-" + std::to_string(f.b) + ": " +
               std::to_string(f.faces) + " faces, " + std::to_string(f.wall_faces) +
               " in walls -> " + (merged[f.a] == merged[f.b] ? "merged" : "kept"));
  LogVerbose("rooms: " + std::to_string(first_pass) + " cores, " +
             std::to_string(labels - first_pass) + " small-room cores, " +
             std::to_string(inside.size()) + " inside voxels, " +
             std::to_string(walls.walls.size()) + " walls");
  int groups = 0;
  for (int m : merged) groups = std::max(groups, m + 1);
  for (Key key : inside) {
    int i, j, k;
    Unpack(key, &i, &j, &k);
    rooms::Voxel* w = g.Find(i, j, k);
    if (w->label >= 0) w->label = merged[w->label];
  }

  // Unseen space joins the room next to it only now, so that it neither
  // erodes nor links rooms through unobserved wall segments.
  if (!unseen.empty()) {
    std::vector<Key> all(inside);
    all.insert(all.end(), unseen.begin(), unseen.end());
    rooms::Grow(&g, all, rooms::kUnseen, conn, r);
    inside.swap(all);
  }

  // Keep the groups that were seen (points face them) and are large enough.
  std::vector<char> by_probe;
  std::vector<int32_t> point_label = rooms::LabelPoints(cloud, g, v, o.room_probe_m, &by_probe);
  std::vector<int> support(groups, 0);
  for (size_t i = 0; i < cloud.size(); ++i)
    if (by_probe[i] && point_label[i] >= 0) ++support[point_label[i]];
  std::vector<std::set<rooms::Cell2>> cells(groups);
  std::vector<int> storey_of(groups, 0);
  for (Key key : inside) {
    int i, j, k;
    Unpack(key, &i, &j, &k);
    const rooms::Voxel* w = g.Find(i, j, k);
    const int l = w->label;
    if (l < 0) continue;
    if (!(w->mask & rooms::kUnseen)) cells[l].insert({i, j});  // footprints: observed space
    for (size_t s = 0; s < storeys.size(); ++s)
      if (k >= band_lo[s] && k <= band_hi[s]) storey_of[l] = int(s);
  }
  std::vector<int> room_of(groups, -1);
  int rooms_n = 0;
  for (int l = 0; l < groups; ++l)
    if (support[l] >= o.room_min_points && cells[l].size() * v * v >= o.room_min_area_m2)
      room_of[l] = rooms_n++;
  for (Key key : inside) {
    int i, j, k;
    Unpack(key, &i, &j, &k);
    rooms::Voxel* w = g.Find(i, j, k);
    if (w->label >= 0) w->label = room_of[w->label];
  }
  result.point_room = rooms::LabelPoints(cloud, g, v, o.room_probe_m, &by_probe);

  // Rooms: footprint from the room's columns, heights from its floor and
  // ceiling points (storey band when a plane is missing).
  std::vector<PointClass> cls_of(cloud.size(), PointClass::kOther);
  for (const Plane& p : planes)
    if (p.cls == PointClass::kFloor || p.cls == PointClass::kCeiling)
      for (int32_t i : p.inliers) cls_of[i] = p.cls;
  std::vector<std::vector<double>> floor_z(rooms_n), ceiling_z(rooms_n);
  for (size_t i = 0; i < cloud.size(); ++i) {
    int rm = result.point_room[i];
    if (rm < 0) continue;
    if (cls_of[i] == PointClass::kFloor) floor_z[rm].push_back(cloud.points[i].z());
    if (cls_of[i] == PointClass::kCeiling) ceiling_z[rm].push_back(cloud.points[i].z());
  }
  const double cos_snap = std::cos(o.room_snap_angle_deg * kDeg);
  result.rooms.resize(rooms_n);
  for (int l = 0; l < groups; ++l) {
    const int rm = room_of[l];
    if (rm < 0) continue;
    Room& room = result.rooms[rm];
    char name[32];
    std::snprintf(name, sizeof(name), "room_%02d", rm);
    room.name = name;
    auto outline = rooms::OutlineOfCells({cells[l].begin(), cells[l].end()}, v);
    outline = rooms::SimplifyClosed(outline, o.room_simplify_m);
    auto snapped = rooms::SnapEdges(outline, walls.walls, o.room_snap_m, cos_snap,
                                    o.room_wall_margin_m, 0.5 * v);
    // Snapping may fold a polygon with short edges: keep the cell outline then.
    if (rooms::SignedArea(snapped) > 0.5 * rooms::SignedArea(outline)) outline = snapped;
    room.footprint = rooms::CleanPolygon(outline);
    room.area_m2 = rooms::SignedArea(outline);
    const Storey& st = storeys[storey_of[l]];
    double f = Median(floor_z[rm]), c = Median(ceiling_z[rm]);
    room.floor_z = std::isnan(f) ? st.floor_z : f;
    room.ceiling_z = std::isnan(c) ? st.ceiling_z : c;
    room.volume_m3 = room.area_m2 * (room.ceiling_z - room.floor_z);
  }

  // Adjacency: through the doors when known, else through open passages.
  std::vector<int> identity(rooms_n);
  for (int i = 0; i < rooms_n; ++i) identity[i] = i;
  if (!doors.empty()) {
    result.adjacency =
        rooms::DoorAdjacency(g, v, identity, doors, planes, o.room_door_probe_m, &result.rooms);
  } else {
    for (const auto& f : rooms::FindInterfaces(g, inside, v, walls)) {
      if (f.faces * v * v < o.room_merge_min_interface_m2) continue;
      RoomAdjacency e;
      e.a = f.a;
      e.b = f.b;
      result.adjacency.push_back(e);
    }
  }
  LogVerbose("rooms: " + std::to_string(rooms_n) + " rooms in " + std::to_string(storeys.size()) +
             " storeys, cube " + std::to_string(se) + " m, grid " +
             std::to_string(g.bytes() >> 20) + " MB");
  return result;
}

}  // namespace scan2bim
