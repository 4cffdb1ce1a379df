// Slab zone of the rooms stage: floor and ceiling coverage closed and grown
// on a plan raster (see internal/rooms_slab_zone.h).
#include <algorithm>
#include <cmath>

#include "internal/rooms_slab_zone.h"
#include "internal/slab_raster.h"

namespace scan2bim::stages::internal::rooms {

namespace {

using internal::Dilate;
using internal::Grid;
using internal::Mask;
using internal::Not;

constexpr double kLevelCos = 0.99;      // a plane this horizontal has one level
constexpr double kSlabNormalCos = 0.8;  // sparse slab points: normals rough, but near vertical
constexpr double kHighShare = 0.6;      // points above this share of the storey height are "above"

// Raster over the cells and the slab points, padded so that the closing's
// erosion sees empty space beyond the data, not the raster edge.
Grid RasterOver(const std::vector<Cell2>& cells, const std::vector<Cell2>& slab, int pad,
                double cell_m) {
  int lo_i = 1 << 30, lo_j = 1 << 30, hi_i = -(1 << 30), hi_j = -(1 << 30);
  for (const auto* v : {&cells, &slab})
    for (const Cell2& c : *v) {
      lo_i = std::min(lo_i, c.first), hi_i = std::max(hi_i, c.first);
      lo_j = std::min(lo_j, c.second), hi_j = std::max(hi_j, c.second);
    }
  Grid g;
  g.cell = cell_m;
  g.i0 = lo_i - pad;
  g.j0 = lo_j - pad;
  g.w = hi_i - lo_i + 1 + 2 * pad;
  g.h = hi_j - lo_j + 1 + 2 * pad;
  return g;
}

// Cells of the storey's floor level and of its top: floor planes and
// horizontal points at a floor level; ceiling planes and any point high in
// the storey that is not on a wall. Far from the sensor, at grazing
// incidence, slab points are too sparse to join a plane, but above a room
// there is always something (ceiling, lights, ducts); outside, where rays
// escaped through an opening, there is sky.
struct SlabCover {
  std::vector<Cell2> floor, high;
};

SlabCover SlabCells(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                    const SlabZoneParams& p) {
  SlabCover out;
  std::vector<float> floors;
  std::vector<char> on_wall(cloud.size(), 0);
  auto at = [&](const Eigen::Vector3f& q) {
    return Cell2(int(std::floor(q.x() / p.cell_m)), int(std::floor(q.y() / p.cell_m)));
  };
  bool any = false;
  for (const Plane& pl : planes) {
    if (pl.cls == PointClass::kWall)
      for (int32_t i : pl.inliers) on_wall[i] = 1;
    if (!SlabOfStorey(pl, p.floor_z, p.ceiling_z, p.level_tol_m)) continue;
    any = true;
    std::vector<Cell2>& to = pl.cls == PointClass::kFloor ? out.floor : out.high;
    for (int32_t i : pl.inliers) to.push_back(at(cloud.points[i]));
    if (pl.cls == PointClass::kFloor && std::abs(pl.normal.z()) > kLevelCos)
      floors.push_back(pl.centroid.z());
  }
  if (!any) return out;
  std::sort(floors.begin(), floors.end());
  const double high = p.floor_z + kHighShare * (p.ceiling_z - p.floor_z);
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& q = cloud.points[i];
    if (on_wall[i]) continue;
    if (q.z() > high && q.z() < p.ceiling_z + p.level_tol_m) {
      out.high.push_back(at(q));
      continue;
    }
    // Wall feet lie at the floor level too: only horizontal points there.
    if (i < cloud.normals.size() && std::abs(cloud.normals[i].z()) < kSlabNormalCos) continue;
    auto it = std::lower_bound(floors.begin(), floors.end(), q.z() - p.point_tol_m);
    if (it != floors.end() && *it <= q.z() + p.point_tol_m) out.floor.push_back(at(q));
  }
  return out;
}

// Morphological closing of the cells marked in m by r cells.
Mask Close(const Grid& g, const Mask& m, int r) { return Not(Dilate(g, Not(Dilate(g, m, r)), r)); }

Mask Marked(const Grid& g, const std::vector<Cell2>& cells) {
  Mask m(g.size(), 0);
  for (const Cell2& c : cells) m[g.Index(c.first, c.second)] = 1;
  return m;
}

}  // namespace

bool SlabOfStorey(const Plane& pl, double floor_z, double ceiling_z, double tol_m) {
  if (pl.cls == PointClass::kFloor) return std::abs(pl.centroid.z() - floor_z) < tol_m;
  if (pl.cls == PointClass::kCeiling)
    return pl.centroid.z() > floor_z && pl.min.z() < ceiling_z + tol_m;
  return false;
}

std::vector<Cell2> KeepInSlabZone(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                                  const SlabZoneParams& p, std::vector<Cell2> cells) {
  SlabCover cover = SlabCells(cloud, planes, p);
  std::vector<Cell2> slab = std::move(cover.floor);
  slab.insert(slab.end(), cover.high.begin(), cover.high.end());
  if (slab.empty() || cells.empty()) return cells;
  const int close = std::max(0, int(std::lround(p.close_m / p.cell_m)));
  const int margin = std::max(0, int(std::lround(p.margin_m / p.cell_m)));
  const Grid g = RasterOver(cells, slab, close + margin + 1, p.cell_m);
  const Mask zone = Dilate(g, Close(g, Marked(g, slab), close), margin);
  cells.erase(std::remove_if(cells.begin(), cells.end(),
                             [&](const Cell2& c) { return !zone[g.Index(c.first, c.second)]; }),
              cells.end());
  return cells;
}

std::vector<Cell2> UnderTopOverFloor(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                                     const SlabZoneParams& p) {
  const SlabCover cover = SlabCells(cloud, planes, p);
  if (cover.floor.empty() || cover.high.empty()) return {};
  const int close = std::max(0, int(std::lround(p.close_m / p.cell_m)));
  const Grid g = RasterOver(cover.floor, cover.high, close + 1, p.cell_m);
  const Mask floor = Close(g, Marked(g, cover.floor), close);
  const Mask high = Close(g, Marked(g, cover.high), close);
  std::vector<Cell2> out;
  for (size_t k = 0; k < g.size(); ++k)
    if (floor[k] && high[k]) out.emplace_back(g.i0 + int(k % g.w), g.j0 + int(k / g.w));
  return out;
}

}  // namespace scan2bim::stages::internal::rooms
