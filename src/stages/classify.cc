#include "scan2bim/stages/classify.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <optional>
#include <unordered_map>

#include "internal/classify_cut_tops.h"
#include "internal/classify_enclosure.h"
#include "internal/classify_floors.h"
#include "internal/classify_walls.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/log.h"
#include "scan2bim/core/math.h"
#include "scan2bim/core/options.h"

namespace scan2bim {

using stages::internal::Levels;

void ClassifyOptions::Check() const {
  CheckOptionRanges("classify", *this);
  if (!(max_ceiling_slope_deg >= horizontal_tol_deg))
    throw Error("classify", "", "max_ceiling_slope_deg must be >= horizontal_tol_deg");
}

namespace {

// Inliers sampled per plane by the facing test: enough for a vote, bounded
// cost on million-point planes.
constexpr size_t kFacingSamples = 500;
// Without origins a slab is seen from the side holding more points between
// these heights from it: beyond furniture-top noise, within a storey.
constexpr double kFacingMinDzM = 0.2;
constexpr double kFacingMaxDzM = 1.5;
// Height quantiles that ignore stray points: the lowest point for sloped
// ceilings (0.5%), the storey levels when no floor/ceiling plane (1%, 99%).
constexpr double kLowestQuantile = 0.005;
constexpr double kLevelQuantile = 0.01;
// Slab planes smaller than this leave no mark in the columns (lamps, sills).
constexpr double kMinColumnAreaM2 = 0.05;
// Surfaces closer than this in z count as one level in a column.
constexpr double kLevelStepM = 0.1;
// A furniture top lies within a larger floor's bounding box grown by this.
constexpr double kFootprintMarginM = 0.2;
// A raised "floor" is beside a lower one when this share of its column cells
// has one of the lower floor's cells within this many cells (0.5 m).
constexpr double kBesideShare = 0.25;
constexpr int64_t kBesideCells = 2;
// Two horizontal planes this far apart over one footprint are a slab's faces.
constexpr double kSlabMinM = 0.1, kSlabMaxM = 0.6;

// Plan cells (side `cell`) of a plane's inliers as sorted unique keys
// (i << kCellShift) | j, so that neighbour cells differ by di * 2^kCellShift + dj.
constexpr int kCellShift = 22;
std::vector<int64_t> PlanCells(const WorkingCloud& cloud, const Plane& p, double cell) {
  std::vector<int64_t> cells;
  cells.reserve(p.inliers.size());
  for (int32_t k : p.inliers) {
    const int64_t i = static_cast<int64_t>(std::floor(cloud.points[k].x() / cell)) + (1 << 20);
    const int64_t j = static_cast<int64_t>(std::floor(cloud.points[k].y() / cell)) + (1 << 20);
    cells.push_back((i << kCellShift) | j);
  }
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  return cells;
}

// The two faces of a slab between storeys: a horizontal plane with another
// one 0.1-0.6 m above it over most of its footprint is the slab's underside
// (-1), the other its top (+1); 0 for the rest. Without sensor origins the
// point counts of FacingOf cannot tell them, both sides being rooms.
std::vector<int> SlabFaces(const std::vector<Plane>& planes, const WorkingCloud& cloud,
                           double cos_h, double cell, double min_area) {
  std::vector<std::vector<int64_t>> cells(planes.size());
  for (size_t k = 0; k < planes.size(); ++k) {
    const Plane& p = planes[k];
    if (std::abs(p.normal.z()) < cos_h || p.area_m2 < min_area) continue;
    cells[k] = PlanCells(cloud, p, cell);
  }
  std::vector<int> face(planes.size(), 0);
  for (size_t lo = 0; lo < planes.size(); ++lo)
    for (size_t hi = 0; hi < planes.size(); ++hi) {
      if (cells[lo].empty() || cells[hi].empty()) continue;
      const double dz = planes[hi].centroid.z() - planes[lo].centroid.z();
      if (dz < kSlabMinM || dz > kSlabMaxM) continue;
      std::vector<int64_t> both;
      std::set_intersection(cells[lo].begin(), cells[lo].end(), cells[hi].begin(), cells[hi].end(),
                            std::back_inserter(both));
      if (2 * both.size() >= cells[lo].size()) face[lo] = -1;
      if (2 * both.size() >= cells[hi].size()) face[hi] = 1;
    }
  return face;
}

// Which side a horizontal plane is seen from: +1 from above (floor-like), -1
// from below. Uses the sensor origins when known, else the side holding more
// of the scan within the plane's footprint (the sensor stood in the room).
int FacingOf(const Plane& p, const WorkingCloud& cloud) {
  double vote = 0;
  size_t step = std::max<size_t>(1, p.inliers.size() / kFacingSamples);
  bool known = false;
  for (size_t k = 0; k < p.inliers.size(); k += step) {
    int32_t o = cloud.origin_index[p.inliers[k]];
    if (o < 0) continue;
    known = true;
    vote += cloud.sensor_origins[o].z() - cloud.points[p.inliers[k]].z() > 0 ? 1 : -1;
  }
  if (known) return vote >= 0 ? 1 : -1;
  size_t above = 0, below = 0;
  const double z = p.centroid.z();
  for (const auto& q : cloud.points) {
    if (q.x() < p.min.x() || q.x() > p.max.x() || q.y() < p.min.y() || q.y() > p.max.y()) continue;
    double dz = q.z() - z;
    if (dz > kFacingMinDzM && dz < kFacingMaxDzM) ++above;
    if (dz < -kFacingMinDzM && dz > -kFacingMaxDzM) ++below;
  }
  return above >= below ? 1 : -1;
}

// Slab candidates face their viewer: horizontal planes get +1 (seen from
// above) or -1 (from below), their normal turned towards that side; sloped
// planes (roofs) only when seen from below. 0 for the others.
std::vector<int> OrientSlabs(const WorkingCloud& cloud, const ClassifyOptions& o,
                             std::vector<Plane>* planes) {
  const double cos_h = std::cos(o.horizontal_tol_deg * kDeg);
  const double cos_slope = std::cos(o.max_ceiling_slope_deg * kDeg);
  std::vector<int> facing(planes->size(), 0);
  bool any_origin = false;
  for (int32_t oi : cloud.origin_index) any_origin |= oi >= 0;
  const std::vector<int> slab_face =
      any_origin ? std::vector<int>(planes->size(), 0)
                 : SlabFaces(*planes, cloud, cos_h, o.column_cell_m, o.min_slab_area_m2);
  for (Plane& p : *planes) {
    p.cls = PointClass::kOther;
    p.reason = "clutter";
    p.sloped = false;
    const double nz = std::abs(p.normal.z());
    if (nz >= cos_h) {
      facing[p.id] = slab_face[p.id] != 0 ? slab_face[p.id] : FacingOf(p, cloud);
      if (facing[p.id] * p.normal.z() < 0) {  // make the normal face the viewer
        p.normal = -p.normal;
        p.offset = -p.offset;
      }
    } else if (nz >= cos_slope && p.area_m2 >= o.min_slab_area_m2 && FacingOf(p, cloud) < 0) {
      facing[p.id] = -1;  // a roof underside; up-facing slopes (ramps, seats) stay clutter
      p.sloped = true;
      if (p.normal.z() > 0) {
        p.normal = -p.normal;
        p.offset = -p.offset;
      }
    }
  }
  return facing;
}

// A slab candidate over a column cell.
struct Surface {
  int plane;
  double z;
  int facing;  // +1 up-facing, -1 down-facing
};

// Vertical columns: which slab candidates lie above each xy cell.
struct Columns {
  std::unordered_map<int64_t, std::vector<Surface>> cells;
  std::vector<std::vector<int64_t>> of_plane;
};

Columns BuildColumns(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                     const std::vector<int>& facing, double cell) {
  Columns c;
  c.of_plane.resize(planes.size());
  for (const Plane& p : planes) {
    if (!facing[p.id] || p.area_m2 < kMinColumnAreaM2) continue;
    c.of_plane[p.id] = PlanCells(cloud, p, cell);
    for (int64_t k : c.of_plane[p.id]) c.cells[k].push_back({p.id, p.centroid.z(), facing[p.id]});
  }
  for (auto& [k, v] : c.cells)
    std::sort(v.begin(), v.end(), [](const Surface& a, const Surface& b) { return a.z < b.z; });
  return c;
}

// Floors: up-facing level slabs with no up-facing surface right below them
// in most cells; then those over a larger floor's footprint, higher than a
// step but lower than a storey, are furniture whose underside hid the floor.
void ClassifyFloors(const Columns& columns, const std::vector<int>& facing,
                    const ClassifyOptions& o, std::vector<Plane>* planes_ptr) {
  std::vector<Plane>& planes = *planes_ptr;
  const double cos_h = std::cos(o.horizontal_tol_deg * kDeg);
  for (Plane& p : planes) {
    if (facing[p.id] != 1 || std::abs(p.normal.z()) < cos_h || p.area_m2 < o.min_slab_area_m2)
      continue;
    size_t ok = 0;
    for (int64_t c : columns.of_plane[p.id]) {
      const Surface* below = nullptr;
      for (const Surface& s : columns.cells.at(c))
        if (s.z < p.centroid.z() - kLevelStepM && s.plane != p.id) below = &s;
      if (!below || below->facing < 0) ++ok;
    }
    if (ok * 2 >= columns.of_plane[p.id].size()) {
      p.cls = PointClass::kFloor;
      p.reason = "lowest up-facing slab of its columns";
    }
  }
  // A "floor" over or beside a larger floor's footprint, higher than a step
  // but lower than a storey, is furniture whose underside hid the floor below
  // it. Beside: a bed or counter against walls hides the floor behind it, so
  // the floor's extent need not contain it (nor does it in a rotated frame).
  auto beside = [&](const Plane& p, const Plane& q) {
    const std::vector<int64_t>& qc = columns.of_plane[q.id];
    size_t near = 0;
    for (int64_t c : columns.of_plane[p.id]) {
      bool found = false;
      for (int64_t di = -kBesideCells; di <= kBesideCells && !found; ++di)
        for (int64_t dj = -kBesideCells; dj <= kBesideCells && !found; ++dj)
          found =
              std::binary_search(qc.begin(), qc.end(), c + di * (int64_t(1) << kCellShift) + dj);
      near += found;
    }
    return near >= kBesideShare * static_cast<double>(columns.of_plane[p.id].size());
  };
  for (Plane& p : planes) {
    if (p.cls != PointClass::kFloor) continue;
    for (const Plane& q : planes) {
      if (q.id == p.id || q.cls != PointClass::kFloor || q.area_m2 <= p.area_m2) continue;
      double rise = p.centroid.z() - q.centroid.z();
      if (rise <= o.max_floor_step_m || rise >= o.min_room_height_m) continue;
      const double m = kFootprintMarginM;
      bool inside = p.min.x() >= q.min.x() - m && p.max.x() <= q.max.x() + m &&
                    p.min.y() >= q.min.y() - m && p.max.y() <= q.max.y() + m;
      if (inside || beside(p, q)) {
        p.cls = PointClass::kOther;
        p.reason = "horizontal, a furniture height above a larger floor";
        break;
      }
    }
  }
}

// Ceilings: down-facing slabs a room height above the floor of their
// columns (or, where the floor was not seen, above the lowest points of the
// scan). Sloped ones (roof undersides) need that height only at their lowest
// point's share of a knee wall.
void ClassifyCeilings(const WorkingCloud& cloud, const Columns& columns,
                      const std::vector<int>& facing, const ClassifyOptions& o,
                      std::vector<Plane>* planes_ptr) {
  std::vector<Plane>& planes = *planes_ptr;
  const double cos_h = std::cos(o.horizontal_tol_deg * kDeg);
  std::vector<float> z(cloud.size());
  for (size_t i = 0; i < z.size(); ++i) z[i] = cloud.points[i].z();
  const double lowest = NthSmallest(&z, size_t(double(z.size()) * kLowestQuantile));
  for (Plane& p : planes) {
    if (facing[p.id] != -1 || p.area_m2 < o.min_slab_area_m2) continue;
    const bool level = std::abs(p.normal.z()) >= cos_h;
    size_t ok = 0;
    for (int64_t c : columns.of_plane[p.id]) {
      const Surface* floor = nullptr;
      for (const Surface& s : columns.cells.at(c))
        if (s.z < p.centroid.z() && planes[s.plane].cls == PointClass::kFloor) floor = &s;
      const double base = floor ? floor->z : lowest;
      if (p.centroid.z() - base >= o.min_room_height_m) ++ok;
    }
    if (ok * 2 < columns.of_plane[p.id].size()) continue;
    if (!level) {
      double floor_z = lowest;
      for (const Plane& f : planes)
        if (f.cls == PointClass::kFloor && f.centroid.z() < p.min.z())
          floor_z = std::max(floor_z, f.centroid.z());
      if (p.min.z() - floor_z < o.min_sloped_ceiling_height_m) continue;
    }
    p.cls = PointClass::kCeiling;
    p.reason = level ? "highest down-facing slab a room height above its floor"
                     : "sloped, down-facing, a room height above its floor (roof underside)";
  }
}

// The lowest floor and highest ceiling, else the 1% / 99% height quantiles.
Levels GlobalLevels(const WorkingCloud& cloud, const std::vector<Plane>& planes) {
  std::optional<double> floor, ceiling;
  for (const Plane& p : planes) {
    if (p.cls == PointClass::kFloor)
      floor = std::min(floor.value_or(p.centroid.z()), p.centroid.z());
    if (p.cls == PointClass::kCeiling)
      ceiling = std::max(ceiling.value_or(p.centroid.z()), p.centroid.z());
  }
  if (!floor || !ceiling) {
    std::vector<float> z(cloud.size());
    for (size_t i = 0; i < z.size(); ++i) z[i] = cloud.points[i].z();
    std::sort(z.begin(), z.end());
    const size_t k = size_t(double(z.size()) * kLevelQuantile);
    if (!floor) floor = z[k];
    if (!ceiling) ceiling = z[z.size() - 1 - k];
  }
  return {*floor, *ceiling};
}

}  // namespace

void ClassifyPlanes(const WorkingCloud& cloud, const ClassifyOptions& o,
                    std::vector<Plane>* planes_ptr) {
  o.Check();
  std::vector<Plane>& planes = *planes_ptr;
  const std::vector<int> facing = OrientSlabs(cloud, o, &planes);
  const Columns columns = BuildColumns(cloud, planes, facing, o.column_cell_m);
  ClassifyFloors(columns, facing, o, &planes);
  stages::internal::DemoteRaisedFloors(cloud, o, &planes);
  ClassifyCeilings(cloud, columns, facing, o, &planes);
  const Levels global = GlobalLevels(cloud, planes);
  std::vector<int> cut_candidates;
  std::vector<int> wall_ids = stages::internal::ClassifyWalls(o, global, &planes, &cut_candidates);
  stages::internal::PromoteCutTopWalls(cloud, o, cut_candidates, &planes, &wall_ids);
  stages::internal::ExtendWallLines(cloud, o, &planes, &wall_ids);
  stages::internal::PromoteMissingWalls(cloud, o, global.floor, global.ceiling, &planes, &wall_ids);
  stages::internal::DemoteUnenclosedSlabs(cloud, wall_ids, &planes);
  LogVerbose("classify: " + std::to_string(wall_ids.size()) + " wall planes");
}

}  // namespace scan2bim
