// Corners and T junctions of a wall's raster (openings stage).
#include <algorithm>
#include <cmath>

#include "internal/openings_corners.h"
#include "scan2bim/core/math.h"

namespace scan2bim::stages::internal {

std::vector<MeetingWall> MeetingWalls(const WorkingCloud& cloud, const Plane& w,
                                      const std::vector<Plane>& planes, const OpeningOptions& o,
                                      const WallRaster& r) {
  std::vector<MeetingWall> out;
  for (const Plane& q : planes) {
    if (q.cls != PointClass::kWall || q.id == w.id) continue;
    Eigen::Vector2d nq(q.normal.x(), q.normal.y());
    nq.normalize();
    if (std::abs(nq.dot(r.n)) > std::cos(o.opening_parallel_tol_deg * kDeg)) continue;
    // q must end at this wall's line from the room side (a corner), not cross it.
    double lo = kInf;
    for (int32_t i : q.inliers) {
      Eigen::Vector2d xy(cloud.points[i].x(), cloud.points[i].y());
      lo = std::min(lo, r.n.dot(xy) - r.offset_h);
    }
    if (std::abs(lo) > o.opening_corner_contact_m) continue;
    const double oq = nq.dot(Eigen::Vector2d(q.centroid.x(), q.centroid.y()));
    out.push_back({(oq - r.offset_h * nq.dot(r.n)) / nq.dot(r.t), q.min.z(), q.max.z()});
  }
  return out;
}

void ExtendToCorners(const std::vector<MeetingWall>& meeting, const OpeningOptions& o,
                     WallRaster* r, double* u1) {
  for (const MeetingWall& m : meeting) {
    if (m.u < r->u0 && r->u0 - m.u <= o.opening_corner_reach_m) r->u0 = m.u;
    if (m.u > *u1 && m.u - *u1 <= o.opening_corner_reach_m) *u1 = m.u;
  }
}

void CloseJunctions(WallRaster* r) {
  for (const MeetingWall& m : r->meeting) {
    const int iu = static_cast<int>(std::floor((m.u - r->u0) / r->cell));
    if (iu <= 0 || iu >= r->nu - 1) continue;  // a corner: the raster's end
    for (int iv = 0; iv < r->nv; ++iv) {
      const double v = r->V(iv) + 0.5 * r->cell;
      if (v >= m.z0 && v <= m.z1) r->gap[r->Index(iu, iv)] = 0;
    }
  }
}

}  // namespace scan2bim::stages::internal
