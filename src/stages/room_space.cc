// Stage "rooms": the storeys and the empty space of the voxel grid (inside
// the building contour or under the storey's slabs, and seen empty when
// sensor origins are known).
#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

#include "internal/parallel_for.h"
#include "internal/rooms_footprint.h"
#include "internal/rooms_slab_zone.h"
#include "internal/rooms_space.h"

namespace scan2bim::stages::internal::rooms {
namespace {

// A floor plane belongs to a storey whose floor level is this close (metres).
constexpr double kSlabLevelTolM = 0.3;

// Plan cells (side v) holding points of a floor of storey st and of a
// ceiling above it, closed by one cell (sampling gaps far from the sensor).
std::vector<Cell2> SlabCoveredCells(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                                    const Storey& st, double v) {
  std::set<Cell2> floor, ceiling;
  auto at = [v](const Eigen::Vector3f& p) { return Cell2(CellOf(p.x(), v), CellOf(p.y(), v)); };
  for (const Plane& p : planes) {
    if (!SlabOfStorey(p, st.floor_z, st.ceiling_z, kSlabLevelTolM)) continue;
    for (int32_t i : p.inliers)
      (p.cls == PointClass::kFloor ? floor : ceiling).insert(at(cloud.points[i]));
  }
  std::set<Cell2> both;
  for (const Cell2& c : floor)
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj) {
        const Cell2 n(c.first + di, c.second + dj);
        if (ceiling.count(n) || ceiling.count(c)) both.insert(n);
      }
  return {both.begin(), both.end()};
}

// Plan cells inside the building on storey st: within the contour of its
// occupied columns (their bounding box when no contour closes) or covered by
// its slabs, and within the slab zone when the options ask for it.
std::vector<Cell2> StoreyCells(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                               const std::vector<Key>& occupied, const Storey& st,
                               const RoomOptions& o) {
  const double v = o.room_voxel_m;
  std::vector<Cell2> occ2;
  for (Key key : occupied) {
    int i, j, k;
    Unpack(key, &i, &j, &k);
    double zc = (k + 0.5) * v;  // floor and ceiling layers cover everything: skip them
    if (zc > st.floor_z + v && zc < st.ceiling_z - v) occ2.emplace_back(i, j);
  }
  std::sort(occ2.begin(), occ2.end());
  occ2.erase(std::unique(occ2.begin(), occ2.end()), occ2.end());
  auto cells = BuildingCells(occ2, v, o.room_contour_alpha_m, o.room_min_contour_area_m2);
  if (cells.empty() && !occ2.empty()) {  // no closed contour (cropped scan): its bounding box
    Cell2 lo = occ2.front(), hi = occ2.front();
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
  SlabZoneParams zone;
  zone.floor_z = st.floor_z;
  zone.ceiling_z = st.ceiling_z;
  zone.cell_m = v;
  zone.close_m = o.room_slab_close_m;
  zone.margin_m = o.room_slab_margin_m;
  const std::vector<Cell2> covered = SlabCoveredCells(cloud, planes, st, v);
  cells.insert(cells.end(), covered.begin(), covered.end());
  // Where the contour leaks through glazing, open sides or wide gaps
  // between sparse far wall samples, the slab planes' cover ends short of
  // the far slab samples: what lies under the storey's top and over its
  // floor level is inside too.
  const std::vector<Cell2> under = UnderTopOverFloor(cloud, planes, zone);
  cells.insert(cells.end(), under.begin(), under.end());
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  if (!o.room_bound_by_slabs) return cells;
  return KeepInSlabZone(cloud, planes, zone, std::move(cells));
}

// Marks the empty voxels on the line of sight from origin oi to point i seen
// (from several threads: the grid is only read, the mark is an atomic or).
void CarveRay(const WorkingCloud& cloud, size_t i, int32_t oi, double v, VoxelGrid* g,
              VoxelGrid::Cursor* cursor) {
  if (oi < 0 || oi >= int32_t(cloud.sensor_origins.size())) return;
  const Eigen::Vector3d a = cloud.sensor_origins[oi].cast<double>();
  const Eigen::Vector3d d = cloud.points[i].cast<double>() - a;
  const double len = d.norm();
  // CellOf without std::floor (emulated in several instructions without
  // SSE4.1, on every step): truncation, one less below zero off the integers;
  // the same cells.
  auto cell = [v](double x) {
    const double r = x / v;
    const int f = static_cast<int>(r);
    return f - (r < f);
  };
  int last[3] = {0, 0, 0};
  bool any = false;
  for (double t = 0; t < len - 0.5 * v; t += 0.5 * v) {
    Eigen::Vector3d q = a + (t / len) * d;
    const int c[3] = {cell(q.x()), cell(q.y()), cell(q.z())};
    // Steps are half a voxel: most repeat the last voxel.
    if (any && c[0] == last[0] && c[1] == last[1] && c[2] == last[2]) continue;
    std::copy(c, c + 3, last);
    any = true;
    Voxel* w = g->Find(c[0], c[1], c[2], cursor);
    // Most voxels near a viewpoint are crossed by many rays: read before the
    // (cache-line contended) write.
    if (w && w->state == kEmpty && !(__atomic_load_n(&w->mask, __ATOMIC_RELAXED) & kSeen))
      __atomic_fetch_or(&w->mask, uint8_t(kSeen), __ATOMIC_RELAXED);
  }
}

}  // namespace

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
    std::optional<double> ceiling;
    for (const Plane* c : ceilings) {
      // A sloped ceiling (roof underside) bounds its storey at its top.
      const double z = c->sloped ? c->max.z() : c->centroid.z();
      if (z > storeys[s].floor_z + o.room_voxel_m && z < top)
        ceiling = std::max(ceiling.value_or(z), z);
    }
    if (!ceiling) {  // no ceiling plane: the highest point of the storey
      for (const auto& p : cloud.points) {
        const double z = p.z();
        if (z > storeys[s].floor_z && z < top) ceiling = std::max(ceiling.value_or(z), z);
      }
    }
    storeys[s].ceiling_z = ceiling.value_or(top);
  }
  // The voxel layers whose centres lie strictly between floor and ceiling.
  const double v = o.room_voxel_m;
  for (Storey& st : storeys) {
    const int f = CellOf(st.floor_z, v), c = CellOf(st.ceiling_z, v);
    st.band_lo = f + (((f + 0.5) * v > st.floor_z) ? 0 : 1);
    st.band_hi = c - (((c + 0.5) * v < st.ceiling_z) ? 0 : 1);
  }
  return storeys;
}

// Marks the voxels holding points occupied; their keys, sorted.
std::vector<Key> MarkOccupied(const WorkingCloud& cloud, double v, VoxelGrid* g) {
  std::vector<Key> occupied;
  for (const auto& p : cloud.points) {
    const int i = CellOf(p.x(), v), j = CellOf(p.y(), v), k = CellOf(p.z(), v);
    Voxel& w = g->At(i, j, k);
    if (w.state == kOccupied) continue;
    w.state = kOccupied;
    occupied.push_back(Pack(i, j, k));
  }
  std::sort(occupied.begin(), occupied.end());
  return occupied;
}

// Marks the empty voxels of each storey's band over its inside cells; their keys.
std::vector<Key> MarkInside(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                            const std::vector<Storey>& storeys, const std::vector<Key>& occupied,
                            const RoomOptions& o, VoxelGrid* g) {
  std::vector<Key> inside;
  for (const Storey& st : storeys)
    for (const auto& c : StoreyCells(cloud, planes, occupied, st, o))
      for (int k = st.band_lo; k <= st.band_hi; ++k) {
        Voxel& w = g->At(c.first, c.second, k);
        if (w.state != kOutside) continue;
        w.state = kEmpty;
        w.mask = kInside;
        inside.push_back(Pack(c.first, c.second, k));
      }
  return inside;
}

bool HasOrigins(const WorkingCloud& cloud) {
  bool origins = false;
  for (size_t i = 0; i < cloud.size() && !origins; ++i)
    origins = cloud.origin_index.size() == cloud.size() && cloud.origin_index[i] >= 0;
  return origins;
}

// With sensor origins, empty means observed empty: voxels no ray crossed
// (shadows, walls hidden behind furniture or a door leaf) would otherwise
// join rooms through unseen wall segments. Moves them from *inside to the
// returned list, marked unseen.
std::vector<Key> SplitUnseen(const WorkingCloud& cloud, double v, VoxelGrid* g,
                             std::vector<Key>* inside) {
  // Virtual viewpoints: each point carves the lines of sight of every
  // viewpoint that sees it (view_offsets), real origins the one ray measured.
  const bool all_views = !cloud.view_offsets.empty();
  internal::ParallelFor(cloud.size(), [&](size_t b, size_t e) {
    VoxelGrid::Cursor cursor;
    for (size_t i = b; i < e; ++i) {
      if (!all_views) {
        CarveRay(cloud, i, cloud.origin_index[i], v, g, &cursor);
        continue;
      }
      for (uint32_t k = cloud.view_offsets[i]; k < cloud.view_offsets[i + 1]; ++k)
        CarveRay(cloud, i, cloud.views[k], v, g, &cursor);
    }
  });
  std::vector<Key> unseen;
  size_t kept = 0;
  for (Key key : *inside) {
    int i, j, k;
    Unpack(key, &i, &j, &k);
    Voxel* w = g->Find(i, j, k);
    if (w->mask & kSeen) {
      (*inside)[kept++] = key;
    } else {
      w->mask = kUnseen;
      unseen.push_back(key);
    }
  }
  inside->resize(kept);
  return unseen;
}

// A part of unseen space touching observed space is the shadowed or
// out-of-range rest of that room (it joins it later); one touching none is
// bounded by scanned surfaces all round, so someone scanned it from inside.
size_t RestoreEnclosedUnseen(VoxelGrid* g, int connectivity, std::vector<Key>* inside,
                             std::vector<Key>* unseen) {
  const auto nb = Neighbourhood(connectivity);
  std::vector<Key> part, stack, kept_unseen;
  size_t moved = 0;
  for (Key seed : *unseen) {
    int i, j, k;
    Unpack(seed, &i, &j, &k);
    Voxel* s = g->Find(i, j, k);
    if (s->mask & kTemp1) continue;  // in a part already visited
    s->mask |= kTemp1;
    part.assign(1, seed);
    stack.assign(1, seed);
    bool touches_seen = false;
    while (!stack.empty()) {
      Unpack(stack.back(), &i, &j, &k);
      stack.pop_back();
      for (const auto& d : nb) {
        Voxel* w = g->Find(i + d[0], j + d[1], k + d[2]);
        if (!w || w->state != kEmpty) continue;
        if (w->mask & kInside) touches_seen = true;
        if (!(w->mask & kUnseen) || (w->mask & kTemp1)) continue;
        w->mask |= kTemp1;
        part.push_back(Pack(i + d[0], j + d[1], k + d[2]));
        stack.push_back(part.back());
      }
    }
    for (Key key : part) {
      Unpack(key, &i, &j, &k);
      Voxel* w = g->Find(i, j, k);
      if (touches_seen) {
        kept_unseen.push_back(key);
        continue;
      }
      w->mask = kInside | kTemp1;  // kTemp1: visited, cleared below
      inside->push_back(key);
      ++moved;
    }
  }
  for (Key key : *unseen) {
    int i, j, k;
    Unpack(key, &i, &j, &k);
    g->Find(i, j, k)->mask &= uint8_t(~kTemp1);
  }
  unseen->swap(kept_unseen);
  return moved;
}

}  // namespace scan2bim::stages::internal::rooms
