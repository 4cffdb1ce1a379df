// The raster of one wall before the rays: its frame and storey, its extent
// to the corners, its own points and the leaves merged into it, and the
// alpha-shape gaps marked in it (BuildRaster, opening_raster.cc, adds the
// ray evidence).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "internal/openings_corners.h"
#include "internal/openings_raster_face.h"
#include "scan2bim/core/math.h"

namespace scan2bim::stages::internal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::Vector3d D(const Eigen::Vector3f& p) { return p.cast<double>(); }
// Whether slab s reaches wall w in plan (the slab ends at the wall's face:
// margin bridges the wall's depth).
bool Beside(const Plane& s, const Plane& w, double margin) {
  return s.max.x() >= w.min.x() - margin && s.min.x() <= w.max.x() + margin &&
         s.max.y() >= w.min.y() - margin && s.min.y() <= w.max.y() + margin;
}

// Floor and ceiling under the wall: the nearest horizontal slabs whose extent
// reaches the wall's (as classify does), else the wall's own extent.
// The highest floor below mid and the lowest ceiling above it among the
// planes `use` accepts, if any.
struct Levels {
  std::optional<double> floor_z, ceiling_z;
};
template <typename Use>
Levels NearestLevels(const std::vector<Plane>& planes, double mid, Use use) {
  Levels l;
  for (const Plane& s : planes) {
    if (!use(s)) continue;
    const double z = s.centroid.z();
    if (s.cls == PointClass::kFloor && z < mid) l.floor_z = std::max(l.floor_z.value_or(z), z);
    if (s.cls == PointClass::kCeiling && z > mid)
      l.ceiling_z = std::min(l.ceiling_z.value_or(z), z);
  }
  return l;
}

void StoreyOf(const Plane& w, const std::vector<Plane>& planes, double margin, double* floor_z,
              double* ceiling_z) {
  const double mid = 0.5 * (w.min.z() + w.max.z());
  const Levels over = NearestLevels(planes, mid, [&](const Plane& s) {
    return (s.cls == PointClass::kFloor || s.cls == PointClass::kCeiling) && Beside(s, w, margin);
  });
  // No slab over the wall (seen beside it only): the nearest levels of the
  // whole scan below and above its middle, else the wall's own extent.
  const Levels any = NearestLevels(planes, mid, [](const Plane&) { return true; });
  *floor_z = over.floor_z ? *over.floor_z : any.floor_z.value_or(w.min.z());
  *ceiling_z = over.ceiling_z ? *over.ceiling_z : any.ceiling_z.value_or(w.max.z());
}

}  // namespace

// Leaves merged into the wall plane (a closed door recessed by a few cm is
// within the coplanar-merge distance): cells whose median offset is a leaf
// offset, in components large enough to be a leaf, are not wall.
std::vector<char> MergedLeafPoints(const WorkingCloud& cloud, const Plane& w, const WallRaster& r,
                                   const OpeningOptions& o) {
  const double c = o.door_leaf_cell_m;
  const int nu = static_cast<int>(std::ceil(r.nu * r.cell / c)) + 1;
  const int nv = static_cast<int>(std::ceil(r.nv * r.cell / c)) + 1;
  std::vector<std::vector<float>> dist(static_cast<size_t>(nu) * nv);
  std::vector<int> cell_of(w.inliers.size(), -1);
  for (size_t k = 0; k < w.inliers.size(); ++k) {
    const Eigen::Vector3d p = D(cloud.points[w.inliers[k]]);
    const int iu = static_cast<int>(std::floor((r.t.dot(p.head<2>()) - r.u0) / c));
    const int iv = static_cast<int>(std::floor((p.z() - r.floor_z) / c));
    if (iu < 0 || iu >= nu || iv < 0 || iv >= nv) continue;
    cell_of[k] = iv * nu + iu;
    dist[cell_of[k]].push_back(static_cast<float>(w.Distance(p)));
  }
  std::vector<char> off(dist.size(), 0);
  for (size_t i = 0; i < dist.size(); ++i) {
    auto& d = dist[i];
    if (d.empty()) continue;
    std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
    const double m = std::abs(d[d.size() / 2]);
    off[i] = m >= o.door_leaf_min_offset_m && m <= o.door_leaf_max_offset_m;
  }
  // Keep components of at least a leaf's share of the smallest door.
  const double min_cells =
      o.door_closed_min_ratio * o.door_min_width_m * o.door_min_height_m / (c * c);
  std::vector<int> comp(off.size(), -1), stack;
  for (size_t s = 0; s < off.size(); ++s) {
    if (!off[s] || comp[s] >= 0) continue;
    std::vector<int> members;
    stack = {static_cast<int>(s)};
    comp[s] = static_cast<int>(s);
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      members.push_back(i);
      const int iu = i % nu, iv = i / nu;
      const int nb[4][2] = {{iu - 1, iv}, {iu + 1, iv}, {iu, iv - 1}, {iu, iv + 1}};
      for (const auto& b : nb) {
        if (b[0] < 0 || b[0] >= nu || b[1] < 0 || b[1] >= nv) continue;
        const int j = b[1] * nu + b[0];
        if (off[j] && comp[j] < 0) comp[j] = static_cast<int>(s), stack.push_back(j);
      }
    }
    if (members.size() < min_cells)
      for (int i : members) off[i] = 0;
  }
  // In a leaf cell the wall points beside the leaf (at the face) stay wall.
  std::vector<char> leaf(w.inliers.size(), 0);
  for (size_t k = 0; k < w.inliers.size(); ++k)
    leaf[k] = cell_of[k] >= 0 && off[cell_of[k]] &&
              std::abs(w.Distance(D(cloud.points[w.inliers[k]]))) >= o.door_leaf_min_offset_m;
  return leaf;
}

// Marks the raster cells inside the gap rings (even-odd rule, per row).
void RasterizeGaps(const std::vector<Ring2>& rings, double v_lo, double v_hi, WallRaster* r) {
  std::vector<double> xs;
  for (int iv = 0; iv < r->nv; ++iv) {
    const double v = r->V(iv) + 0.5 * r->cell;
    if (v < v_lo || v > v_hi) continue;
    xs.clear();
    for (const auto& ring : rings)
      for (size_t k = 0; k < ring.size(); ++k) {
        const Eigen::Vector2d& a = ring[k];
        const Eigen::Vector2d& b = ring[(k + 1) % ring.size()];
        if ((a.y() > v) == (b.y() > v)) continue;
        xs.push_back(a.x() + (v - a.y()) * (b.x() - a.x()) / (b.y() - a.y()));
      }
    std::sort(xs.begin(), xs.end());
    for (size_t k = 0; k + 1 < xs.size(); k += 2)
      for (int iu = 0; iu < r->nu; ++iu) {
        const double u = r->U(iu) + 0.5 * r->cell;
        if (u >= xs[k] && u <= xs[k + 1]) r->gap[r->Index(iu, iv)] = 1;
      }
  }
}

// The wall's frame (u along the face, v = z), its storey levels, its extent
// to the corners, and the raster's layers sized and zeroed.
WallRaster EmptyRaster(const WorkingCloud& cloud, const Plane& w, const std::vector<Plane>& planes,
                       const OpeningOptions& o) {
  WallRaster r;
  r.cell = o.opening_cell_m;
  r.n = Eigen::Vector2d(w.normal.x(), w.normal.y()).normalized();
  r.t = Eigen::Vector2d(-r.n.y(), r.n.x());
  r.offset_h = r.n.dot(w.centroid.head<2>());
  StoreyOf(w, planes, o.opening_depth_max_m, &r.floor_z, &r.ceiling_z);
  // A wall through several storeys (an outer wall): every level it passes.
  for (const Plane& s : planes) {
    if (s.cls != PointClass::kFloor && s.cls != PointClass::kCeiling) continue;
    const double z = s.centroid.z();
    if (z <= r.floor_z || z >= r.ceiling_z || !Beside(s, w, o.opening_depth_max_m)) continue;
    (s.cls == PointClass::kFloor ? r.floors : r.ceilings).push_back(z);
  }
  r.floors.push_back(r.floor_z);
  r.ceilings.push_back(r.ceiling_z);
  double u1 = -kInf;
  r.u0 = kInf;
  for (int32_t i : w.inliers) {
    const double u = r.t.dot(D(cloud.points[i]).head<2>());
    r.u0 = std::min(r.u0, u);
    u1 = std::max(u1, u);
  }
  r.meeting = MeetingWalls(cloud, w, planes, o, r);
  ExtendToCorners(r.meeting, o, &r, &u1);
  r.nu = std::max(1, static_cast<int>(std::ceil((u1 - r.u0) / r.cell)));
  r.nv = std::max(1, static_cast<int>(std::ceil((r.ceiling_z - r.floor_z) / r.cell)));
  const size_t cells = static_cast<size_t>(r.nu) * r.nv;
  for (auto* v :
       {&r.wall, &r.edge, &r.face, &r.through, &r.shadow, &r.leaf, &r.frame, &r.near, &r.cover})
    v->assign(cells, 0);
  r.through_by.assign(cells, 0);
  r.shadow_by.assign(cells, 0);
  r.through_from.assign(cells, 0);
  r.gap.assign(cells, 0);
  return r;
}

// The wall's own points (wall_uv, wall counts). Window frames and reveals a
// few cm behind the face can be merged into the wall plane (coplanar merge):
// inliers off the face by more than the tolerance or 3 robust sigmas of the
// face's own spread are not wall, nor are leaves merged into it.
void AddWallPoints(const WorkingCloud& cloud, const Plane& w, const std::vector<char>& merged_leaf,
                   const OpeningOptions& o, WallRaster* r) {
  std::vector<double> d;
  for (size_t k = 0; k < w.inliers.size(); ++k)
    if (!merged_leaf[k]) d.push_back(w.Distance(D(cloud.points[w.inliers[k]])));
  double face = 0, tol = o.opening_face_tol_m;
  if (!d.empty()) {
    face = NthSmallest(&d, d.size() / 2);
    for (double& x : d) x = std::abs(x - face);
    tol = std::max(tol, 3 * 1.4826 * NthSmallest(&d, d.size() / 2));
  }
  for (size_t k = 0; k < w.inliers.size(); ++k) {
    if (merged_leaf[k]) continue;
    const Eigen::Vector3d p = D(cloud.points[w.inliers[k]]);
    if (std::abs(w.Distance(p) - face) > tol) continue;
    const Eigen::Vector2d uv(r->t.dot(p.head<2>()), p.z());
    r->wall_uv.push_back(uv);
    int iu, iv;
    if (r->Cell(uv.x(), uv.y(), &iu, &iv)) ++r->wall[r->Index(iu, iv)];
  }
}

}  // namespace scan2bim::stages::internal
