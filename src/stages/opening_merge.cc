// Merging the openings of a wall's two faces and joining window panes.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "internal/openings_merge.h"
#include "internal/plane_lookup.h"
#include "scan2bim/core/math.h"

namespace scan2bim::stages::internal {
namespace {

// Rows of the pier test between two windows (a few raster cells).
constexpr double kPierRowM = 0.1;

// The points of `from` added to opening a's inliers, less those of plane
// `face` outside a's rectangle (along t, between its bottom and top): a
// face's band reaches the other face's points beside the opening where the
// face saw the opening wider than the merged rectangle; those are wall.
void AddInliersOffFace(const WorkingCloud& cloud, const std::vector<int32_t>& from,
                       const Plane& face, const Eigen::Vector2d& t, Opening* a) {
  std::vector<int32_t> on_face = face.inliers;
  std::sort(on_face.begin(), on_face.end());
  const double u = t.dot(a->center.head<2>());
  const double bot = a->center.z() - 0.5 * a->height_m, top = bot + a->height_m;
  std::vector<int32_t> kept;
  for (const int32_t i : from) {
    const Eigen::Vector3d p = cloud.points[static_cast<size_t>(i)].cast<double>();
    const bool inside =
        std::abs(t.dot(p.head<2>()) - u) <= 0.5 * a->width_m && p.z() >= bot && p.z() <= top;
    if (inside || !std::binary_search(on_face.begin(), on_face.end(), i)) kept.push_back(i);
  }
  AddInliers(kept, a);
}

// Both faces of a wall see the same opening, often one much better (the other
// at grazing incidence, or hidden by the open leaf): each edge is taken from
// the face that saw it best; its inliers are both faces' bands, less each
// face's own points outside the merged rectangle.
void MergeFaces(const WorkingCloud& cloud, const std::vector<Plane>& planes, const Found& f,
                Found* g) {
  Opening& a = g->opening;
  const Opening& b = f.opening;
  const bool flip = f.t.dot(g->t) < 0;
  const double ua = g->t.dot(a.center.head<2>()), ub = g->t.dot(b.center.head<2>());
  double lo = ua - 0.5 * a.width_m, hi = ua + 0.5 * a.width_m;
  const double b_lo = ub - 0.5 * b.width_m, b_hi = ub + 0.5 * b.width_m;
  const double s_lo = flip ? f.sigma[1] : f.sigma[0], s_hi = flip ? f.sigma[0] : f.sigma[1];
  if (s_lo < g->sigma[0]) lo = b_lo, g->sigma[0] = s_lo;
  if (s_hi < g->sigma[1]) hi = b_hi, g->sigma[1] = s_hi;
  const double floor_z = a.center.z() - 0.5 * a.height_m - a.bottom_m;
  double bot = a.center.z() - 0.5 * a.height_m, top = a.center.z() + 0.5 * a.height_m;
  if (f.sigma[2] < g->sigma[2]) bot = b.center.z() - 0.5 * b.height_m, g->sigma[2] = f.sigma[2];
  if (f.sigma[3] < g->sigma[3]) top = b.center.z() + 0.5 * b.height_m, g->sigma[3] = f.sigma[3];
  if (!(hi > lo && top > bot)) return;
  a.center.head<2>() += g->t * (0.5 * (lo + hi) - ua);
  a.center.z() = 0.5 * (bot + top);
  a.width_m = hi - lo;
  a.height_m = top - bot;
  a.bottom_m = bot - floor_z;
  const Plane* a_face = PlaneWithId(planes, a.host_plane);
  const Plane* b_face = PlaneWithId(planes, b.host_plane);
  if (!a_face || !b_face) return AddInliers(b.inliers, &a);
  std::vector<int32_t> own;
  own.swap(a.inliers);
  AddInliersOffFace(cloud, own, *b_face, g->t, &a);
  AddInliersOffFace(cloud, b.inliers, *a_face, g->t, &a);
}

// Wall face between two windows side by side (a pier, in line with the wall)
// keeps them apart; a mullion is window frame, set back in the reveal. Pier:
// face points of the host plane in at least opening_enclosed_ratio of the
// 10 cm rows of the strip between the panes.
bool PierBetween(const WorkingCloud& cloud, const std::vector<Plane>& planes, const Opening& a,
                 const Opening& b, const OpeningOptions& o) {
  const Plane* host = PlaneWithId(planes, a.host_plane);
  if (!host) return false;
  Eigen::Vector2d dir = (b.center - a.center).head<2>();
  const double dist = dir.norm();
  dir /= dist;
  const double u0 = dir.dot(a.center.head<2>()) + 0.5 * a.width_m;
  const double u1 = dir.dot(a.center.head<2>()) + dist - 0.5 * b.width_m;
  const double z0 = std::max(a.center.z() - 0.5 * a.height_m, b.center.z() - 0.5 * b.height_m);
  const double z1 = std::min(a.center.z() + 0.5 * a.height_m, b.center.z() + 0.5 * b.height_m);
  if (!(u1 > u0) || !(z1 > z0)) return false;
  const int rows = std::max(1, static_cast<int>(std::floor((z1 - z0) / kPierRowM)));
  std::vector<char> hit(rows, 0);
  for (int32_t i : host->inliers) {
    const Eigen::Vector3d p = cloud.points[i].cast<double>();
    const double u = dir.dot(p.head<2>());
    if (u < u0 || u > u1 || p.z() < z0 || p.z() >= z1) continue;
    if (std::abs(host->Distance(p)) > o.opening_face_tol_m) continue;
    hit[std::min(rows - 1, static_cast<int>((p.z() - z0) / kPierRowM))] = 1;
  }
  return std::count(hit.begin(), hit.end(), 1) >= o.opening_enclosed_ratio * rows;
}

}  // namespace

// Adds the points of `from` to an opening's inliers (sorted, each once).
void AddInliers(const std::vector<int32_t>& from, Opening* to) {
  to->inliers.insert(to->inliers.end(), from.begin(), from.end());
  std::sort(to->inliers.begin(), to->inliers.end());
  to->inliers.erase(std::unique(to->inliers.begin(), to->inliers.end()), to->inliers.end());
}

// Duplicates (both faces of a wall, pieces of one opening): the best
// supported one stays, merged with its twin on the other face; the rest by
// host plane, then along it.
std::vector<Found*> KeepBest(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                             std::vector<Found>* found, const OpeningOptions& options) {
  std::vector<size_t> order(found->size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return (*found)[a].support > (*found)[b].support; });
  std::vector<Found*> kept;
  const double cos_parallel = std::cos(options.opening_parallel_tol_deg * kDeg);
  for (size_t k : order) {
    Found& f = (*found)[k];
    Found* dup = nullptr;
    for (Found* g : kept)
      if (!dup && g->opening.cls == f.opening.cls &&
          (g->opening.center - f.opening.center).norm() < options.opening_merge_m)
        dup = g;
    if (!dup) {
      kept.push_back(&f);
    } else if (dup->opening.host_plane != f.opening.host_plane &&
               std::abs(dup->t.dot(f.t)) > cos_parallel) {
      MergeFaces(cloud, planes, f, dup);
    }
  }
  std::stable_sort(kept.begin(), kept.end(), [](const Found* a, const Found* b) {
    if (a->opening.host_plane != b->opening.host_plane)
      return a->opening.host_plane < b->opening.host_plane;
    return a->u < b->u;
  });
  return kept;
}

// A window divided by a mullion wider than the joining rule allows comes as
// two panes side by side: same sill and height, a bar-wide gap. Joins b into
// a when so.
bool JoinPane(const WorkingCloud& cloud, const std::vector<Plane>& planes, const Opening& b,
              const OpeningOptions& options, Opening* a) {
  if (b.cls != PointClass::kWindow || a->cls != PointClass::kWindow ||
      a->host_plane != b.host_plane)
    return false;
  Eigen::Vector2d dir = (b.center - a->center).head<2>();
  const double dist = dir.norm();
  const double gap = dist - 0.5 * (a->width_m + b.width_m);
  if (!(dist > 0 && gap <= options.window_mullion_max_m &&
        std::abs((a->center.z() - 0.5 * a->height_m) - (b.center.z() - 0.5 * b.height_m)) <=
            options.window_pane_tol_m &&
        std::abs(a->height_m - b.height_m) <= options.window_pane_tol_m &&
        !PierBetween(cloud, planes, *a, b, options)))
    return false;
  dir /= dist;
  const double lo = -0.5 * a->width_m, hi = dist + 0.5 * b.width_m;
  a->center.head<2>() += dir * (0.5 * (lo + hi));
  a->width_m = hi - lo;
  a->parts += b.parts;
  AddInliers(b.inliers, a);
  return true;
}

}  // namespace scan2bim::stages::internal
