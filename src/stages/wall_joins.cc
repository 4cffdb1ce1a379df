// Wall ends joined at corners and T-junctions, also over corner gaps that
// clutter hid.
#include <algorithm>
#include <cmath>
#include <limits>

#include "internal/model_walls.h"
#include "scan2bim/core/math.h"

namespace scan2bim::stages::internal {
namespace {

// Walls closer than this to parallel meet in no corner.
constexpr double kMinCornerAngleDeg = 30.0;
// A corner gap is an opening when at least this many points per metre of gap
// (and kMinSeen) were seen through it: with sensor origins, points whose ray
// crosses the gap and ends behind the wall; without, points behind the gap,
// also kDenserBehind times as many per metre as behind the wall's seen part
// (a room scanned on the other side shows behind both).
constexpr double kSeenPerMetre = 10.0;
constexpr int kMinSeen = 10;
constexpr double kDenserBehind = 3.0;
// Behind means this far beyond the wall's back face, and up to kBehindTo
// for the points without origins.
constexpr double kBehindFrom = 0.05;
constexpr double kBehindTo = 2.0;
// The part of the gap this close to the other wall is left out (that wall's
// own points, a T-junction's continuation).
constexpr double kCornerClearance = 0.3;

// Intersection of the lines a + s da and b + r db; false when parallel.
bool Intersect(const Eigen::Vector2d& a, const Eigen::Vector2d& da, const Eigen::Vector2d& b,
               const Eigen::Vector2d& db, Eigen::Vector2d* x) {
  double den = da.x() * db.y() - da.y() * db.x();
  if (std::abs(den) < 1e-9) return false;
  Eigen::Vector2d w = b - a;
  double s = (w.x() * db.y() - w.y() * db.x()) / den;
  *x = a + s * da;
  return true;
}

// Points behind wall w's back face, over [s0, s1] along dir from e.
int PointsBehind(const WallContext& ctx, const Wall& w, const Eigen::Vector2d& e,
                 const Eigen::Vector2d& dir, double s0, double s1) {
  const Eigen::Vector2d n = w.normal;
  const double back = n.dot(e) - 0.5 * w.thickness_m;  // back face: n . p = back
  Eigen::Vector2d lo = e + s0 * dir, hi = lo;
  for (double s : {s0, s1})
    for (double r : {kBehindFrom, kBehindTo}) {
      const Eigen::Vector2d q = e + s * dir + (back - n.dot(e) - r) * n;
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
  const double z0 = w.bottom_z + 0.1, z1 = w.top_z - 0.1;
  int behind = 0;
  ctx.grid.ForEachIn(lo, hi, [&](int32_t i) {
    const Eigen::Vector3d p = ctx.cloud.points[i].cast<double>();
    if (p.z() < z0 || p.z() > z1) return;
    const double s = dir.dot(p.head<2>() - e), r = back - n.dot(p.head<2>());
    if (s >= s0 && s <= s1 && r >= kBehindFrom && r <= kBehindTo) ++behind;
  });
  return behind;
}

// Rays from the sensor origins through the gap of `len` metres from e along
// dir on the face of w, ending behind the wall.
int RaysThrough(const WallContext& ctx, const Wall& w, const Eigen::Vector2d& e,
                const Eigen::Vector2d& dir, double len) {
  const WorkingCloud& c = ctx.cloud;
  const Eigen::Vector2d n = w.normal;
  const double face = n.dot(e) + 0.5 * w.thickness_m, back = face - w.thickness_m;
  int rays = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    const int32_t oi = c.origin_index[i];
    if (oi < 0 || oi >= int32_t(c.sensor_origins.size())) continue;
    const Eigen::Vector3d p = c.points[i].cast<double>(), o = c.sensor_origins[oi].cast<double>();
    const double rp = n.dot(p.head<2>()), ro = n.dot(o.head<2>());
    if (ro <= face || rp >= back - kBehindFrom) continue;
    const Eigen::Vector3d x = o + (ro - face) / (ro - rp) * (p - o);
    const double s = dir.dot(x.head<2>() - e);
    if (s >= 0 && s <= len && x.z() >= w.bottom_z && x.z() <= w.top_z) ++rays;
  }
  return rays;
}

// Was anything seen through the stretch of wall w's line from its end e over
// `gap` metres outwards (dir)? Clutter in front of a hidden corner lets no
// ray through; a doorway does.
bool SeenThrough(const WallContext& ctx, const Wall& w, const Eigen::Vector2d& e,
                 const Eigen::Vector2d& dir, double gap) {
  const double len = gap - kCornerClearance;
  if (len <= 0) return false;
  const double need = std::max<double>(kMinSeen, kSeenPerMetre * len);
  if (ctx.has_origins) return RaysThrough(ctx, w, e, dir, len) >= need;
  const double in_gap = PointsBehind(ctx, w, e, dir, 0.0, len);
  const double wall_len = w.length();
  const double behind_wall = PointsBehind(ctx, w, e, -dir, 0.0, wall_len);
  return in_gap >= need && in_gap / len >= kDenserBehind * behind_wall / std::max(wall_len, 1e-6);
}

bool ShareStorey(const Wall& a, const Wall& b) {
  const double overlap = std::min(a.top_z, b.top_z) - std::max(a.bottom_z, b.bottom_z);
  return overlap >= 0.5 * std::min(a.top_z - a.bottom_z, b.top_z - b.bottom_z);
}

}  // namespace

void JoinWalls(const WallContext& ctx, const ModelOptions& o, std::vector<Wall>* walls_io) {
  std::vector<Wall>& walls = *walls_io;
  // Targets from the ends as found, so the order of the walls does not matter.
  std::vector<Eigen::Vector2d> target;
  for (const Wall& w : walls) target.insert(target.end(), {w.start, w.end});
  const double cos_corner = std::cos(kMinCornerAngleDeg * kDeg);
  for (size_t i = 0; i < walls.size(); ++i) {
    const Wall& wi = walls[i];
    const Eigen::Vector2d di = (wi.end - wi.start).normalized();
    for (int end = 0; end < 2; ++end) {
      const Eigen::Vector2d e = end ? wi.end : wi.start;
      const Eigen::Vector2d out = end ? di : Eigen::Vector2d(-di);
      double best = std::numeric_limits<double>::infinity();
      for (size_t j = 0; j < walls.size(); ++j) {
        const Wall& wj = walls[j];
        if (j == i || !ShareStorey(wi, wj)) continue;
        const Eigen::Vector2d dj = (wj.end - wj.start).normalized();
        Eigen::Vector2d x;
        if (std::abs(di.dot(dj)) > cos_corner || !Intersect(wi.start, di, wj.start, dj, &x))
          continue;
        const double reach = (x - e).dot(out);  // > 0: x lies beyond the end
        const double along = (x - wj.start).dot(dj);
        const double beyond_j = std::max(0.0, std::max(-along, along - wj.length()));
        const bool near = std::abs(reach) <= o.join_distance_m && beyond_j <= o.join_distance_m;
        // Over a corner gap: both walls stop short of their corner (or of the
        // other wall) by at most corner_gap_m, and nothing is seen through.
        const bool gap = !near && reach > 0 && reach <= o.corner_gap_m &&
                         beyond_j <= o.corner_gap_m && !SeenThrough(ctx, wi, e, out, reach);
        if ((near || gap) && std::abs(reach) < best) {
          best = std::abs(reach);
          target[2 * i + end] = x;
        }
      }
    }
  }
  for (size_t i = 0; i < walls.size(); ++i) {
    // Trimmed at both ends past each other: a stub between two walls, kept as found.
    const Eigen::Vector2d d = walls[i].end - walls[i].start;
    if ((target[2 * i + 1] - target[2 * i]).dot(d) <= 0) continue;
    walls[i].start = target[2 * i];
    walls[i].end = target[2 * i + 1];
  }
}

}  // namespace scan2bim::stages::internal
