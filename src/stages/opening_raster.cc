// The raster of one wall for the openings stage: ray evidence through and
// in front of the face, leaf, frame and edge points, on the raster of the
// wall's own points and gaps (opening_raster_face.cc).
#include <algorithm>
#include <cmath>

#include "internal/openings_corners.h"
#include "internal/openings_raster.h"
#include "internal/openings_raster_face.h"
#include "internal/openings_shapes.h"
#include "scan2bim/core/math.h"

namespace scan2bim::stages::internal {
namespace {

// A scanner with returns this far is no depth camera (those end at 4-5 m, and
// their frames' edges anywhere): where its rays returned nothing, they went out.
constexpr double kSkyMinRangeM = 8.0;

// Furniture that could hide a wall stands within this of it (its depth).
constexpr double kNearM = 1.0;

// The body of a wall reaching the ceiling begins this close behind its face
// (the thinnest, a stud partition, is 7-10 cm thick): ceiling points this
// close to the face on both sides pass over the wall, so it stops short of
// the ceiling (both: the side of virtual viewpoints may be wrong).
constexpr double kWallBodyM = 0.05;

// Auto range noise of depth cameras, the planes stage's value (Kinect v1 disparity steps).
constexpr double kDepthCameraNoisePerM2 = 0.003;

Eigen::Vector3d D(const Eigen::Vector3f& p) { return p.cast<double>(); }

// Walls cast no shadow: the other face of this wall (seen from the next
// room) and the walls meeting it, behind which its part lies in another
// room. Shadows are furniture, clutter and leaves, which may hide openings.
std::vector<char> NoShadowPlanes(const Plane& w, const std::vector<Plane>& planes,
                                 const OpeningOptions& o) {
  std::vector<char> no_shadow(planes.size(), 0);
  for (size_t k = 0; k < planes.size(); ++k)
    no_shadow[k] =
        planes[k].cls == PointClass::kWall ||
        (std::abs(planes[k].normal.dot(w.normal)) > std::cos(o.opening_parallel_tol_deg * kDeg) &&
         std::abs(w.Distance(planes[k].centroid)) <= o.opening_depth_max_m);
  return no_shadow;
}

// Points just behind the face (reveals, frames) and just in front of it (an
// open leaf's foot, furniture), in columns finer than the raster.
struct FineColumns {
  static constexpr int kPerCell = 5;
  explicit FineColumns(const WallRaster& r)
      : u0(r.u0),
        cell(r.cell / kPerCell),
        nu(r.nu * kPerCell),
        behind(static_cast<size_t>(nu) * r.nv, 0),
        front(behind.size(), 0) {}
  int Column(double u) const { return std::min(nu - 1, static_cast<int>((u - u0) / cell)); }
  size_t Index(int iv, int f) const { return static_cast<size_t>(iv) * nu + f; }
  double u0, cell;
  int nu;
  std::vector<int32_t> behind, front;
};

// The ray from origin oi to point p (index i): seen through the face (the
// point lies behind it) or shadowed (something stands in front of it). dp:
// p's distance to the face, positive on the origin's side; d_o: the
// origin's distance; range2: squared ray length.
struct RayVoter {
  const WorkingCloud& cloud;
  const Plane& w;
  const std::vector<int>& plane_of;
  const std::vector<char>& no_shadow;
  const OpeningOptions& o;
  double noise_per_m2, cos_incidence;
  WallRaster* r;

  void operator()(size_t i, const Eigen::Vector3d& p, int32_t oi, double dp, double d_o,
                  double range2) const {
    const Eigen::Vector3d org = D(cloud.sensor_origins[oi]);
    if (std::abs(w.normal.dot(p - org)) < cos_incidence * std::sqrt(range2)) return;
    // Seen through: beyond two depth steps of a depth camera (its points on a
    // flat wall fall in layers one step apart, noise * range^2).
    const bool behind = dp <= -o.opening_behind_min_m - 2 * noise_per_m2 * range2;
    const bool front =
        dp >= o.opening_occluder_min_m && dp < d_o && !(plane_of[i] >= 0 && no_shadow[plane_of[i]]);
    if (!behind && !front) return;
    // Where the ray from the origin through p meets the face.
    const Eigen::Vector3d x = org + (d_o / (d_o - dp)) * (p - org);
    int iu, iv;
    if (!r->Cell(r->t.dot(x.head<2>()), x.z(), &iu, &iv)) return;
    ++(behind ? r->through : r->shadow)[r->Index(iu, iv)];
    (behind ? r->through_by : r->shadow_by)[r->Index(iu, iv)] |= 1u << (oi % 32);
    if (!behind) return;
    r->through_uv.emplace_back(r->t.dot(x.head<2>()), x.z());
    const double su = r->t.dot(org.head<2>()) - r->U(iu), sv = org.z() - r->V(iv);
    r->through_from[r->Index(iu, iv)] |=
        (su < 0 ? WallRaster::kFromLeft : 0) | (su > 0 ? WallRaster::kFromRight : 0) |
        (sv < 0 ? WallRaster::kFromBelow : 0) | (sv > 0 ? WallRaster::kFromAbove : 0) |
        (dp >= -o.opening_depth_max_m ? WallRaster::kReveal : 0);
  }
};

// Counts a point of the wall's raster area by its offset dp from the face:
// leaf, frame, fine columns, and the band of points within the wall's depth
// (not the floor running through a doorway: it stays floor).
void CountNearFace(size_t i, const Eigen::Vector2d& uv, double dp, int iu, int iv, bool slab,
                   const OpeningOptions& o, FineColumns* fine, WallRaster* r,
                   std::vector<BandPoint>* band) {
  const double a = std::abs(dp);
  if (a >= o.door_leaf_min_offset_m && a <= o.door_leaf_max_offset_m) ++r->leaf[r->Index(iu, iv)];
  const size_t f = fine->Index(iv, fine->Column(uv.x()));
  if (dp <= -o.opening_behind_min_m && dp >= -o.opening_depth_max_m) {
    ++r->frame[r->Index(iu, iv)];
    ++fine->behind[f];
  }
  if (dp >= o.opening_behind_min_m && dp <= o.opening_depth_max_m) ++fine->front[f];
  if (a >= o.opening_behind_min_m && dp >= -o.opening_depth_max_m &&
      dp <= o.door_leaf_max_offset_m && !slab)
    band->push_back(
        {static_cast<int32_t>(i), static_cast<float>(uv.x()), static_cast<float>(uv.y())});
}

// One pass over the points (those of `points` that can touch the raster, in
// index order): counts near the face, face and edge points, and the vote of
// each point's measured (or nearest virtual) ray.
void ScanPoints(const WorkingCloud& cloud, const Plane& w, const std::vector<Plane>& planes,
                const std::vector<int>& plane_of, const OpeningOptions& o, const RayVoter& vote,
                const std::vector<int32_t>& points, FineColumns* fine, WallRaster* r,
                std::vector<BandPoint>* band) {
  int own = -1;  // this wall's index in planes
  for (size_t k = 0; k < planes.size(); ++k)
    if (&planes[k] == &w) own = static_cast<int>(k);
  auto slab = [&](size_t i) {
    const int k = plane_of[i];
    return k >= 0 && (planes[k].cls == PointClass::kFloor || planes[k].cls == PointClass::kCeiling);
  };
  for (const int32_t index : points) {
    const size_t i = static_cast<size_t>(index);
    const Eigen::Vector3d p = D(cloud.points[i]);
    const int32_t oi = cloud.origin_index.empty() ? -1 : cloud.origin_index[i];
    double side = 1;  // the face's normal points to the sensor when no origin is known
    double d_o = 0;
    if (oi >= 0) {
      d_o = w.Distance(D(cloud.sensor_origins[oi]));
      if (std::abs(d_o) < o.opening_occluder_min_m) continue;
      side = d_o > 0 ? 1 : -1;
      d_o = std::abs(d_o);
    }
    const double dp = side * w.Distance(p);
    int iu, iv;
    const Eigen::Vector2d uv(r->t.dot(p.head<2>()), p.z());
    if (r->Cell(uv.x(), uv.y(), &iu, &iv)) {
      CountNearFace(i, uv, dp, iu, iv, slab(i), o, fine, r, band);
      const double a = std::abs(dp);
      if (a >= o.opening_occluder_min_m && a <= kNearM && !slab(i) && plane_of[i] != own)
        ++r->near[r->Index(iu, iv)];
    }
    const double range2 = oi < 0 ? 0.0 : (p - D(cloud.sensor_origins[oi])).squaredNorm();
    // Unassigned points on the face mark edges too: next to an opening the
    // normals tilt towards the reveal and region growing leaves the last
    // centimetres out, which would widen every opening by that much. Only
    // those on the face or behind it (the reveal): an open leaf standing on
    // the face in front of it is no jamb.
    const double face_band = o.opening_behind_min_m + vote.noise_per_m2 * range2;
    if (std::abs(dp) < face_band && r->Cell(uv.x(), uv.y(), &iu, &iv)) {
      ++r->face[r->Index(iu, iv)];
      if (plane_of[i] < 0 && dp <= 0.25 * face_band) r->edge_uv.push_back(uv);
    }
    const int k = plane_of[i];
    if (k >= 0 && planes[k].cls == PointClass::kCeiling && std::abs(dp) >= face_band &&
        std::abs(dp) <= kWallBodyM && uv.x() >= r->u0 && uv.x() <= r->U(r->nu))
      (dp > 0 ? r->ceiling_front_uv : r->ceiling_behind_uv).push_back(uv);
    // Something mounted on the face (a panel, a dispenser, a blind) hides it.
    if (dp >= face_band && dp <= o.opening_depth_max_m && !slab(i) && plane_of[i] != own &&
        r->Cell(uv.x(), uv.y(), &iu, &iv))
      ++r->cover[r->Index(iu, iv)];
    if (oi >= 0) vote(i, p, oi, dp, d_o, range2);
  }
}

// Virtual viewpoints: every other viewpoint that sees a point votes too
// (the nearest one is often in the point's own room, the others see it
// through the openings between). `slots`: the views (indices into
// cloud.views, ascending) whose ray can cross the raster.
void VoteOtherViews(const WorkingCloud& cloud, const Plane& w, const OpeningOptions& o,
                    const RayVoter& vote, const std::vector<uint32_t>& slots) {
  for (const uint32_t k : slots) {
    const size_t i = static_cast<size_t>(
        std::upper_bound(cloud.view_offsets.begin(), cloud.view_offsets.end(), k) -
        cloud.view_offsets.begin() - 1);
    const Eigen::Vector3d p = D(cloud.points[i]);
    const int32_t oi = cloud.views[k];
    const Eigen::Vector3d org = D(cloud.sensor_origins[oi]);
    const double d_o = w.Distance(org);
    if (std::abs(d_o) < o.opening_occluder_min_m) continue;
    vote(i, p, oi, (d_o > 0 ? 1 : -1) * w.Distance(p), std::abs(d_o), (p - org).squaredNorm());
  }
}

// The edge points stay edges unless the surface there stands in front of
// the face (an open leaf hinged at the jamb): more points in front than
// behind at that column.
void KeepEdgesNotInFront(const FineColumns& fine, WallRaster* r) {
  std::vector<Eigen::Vector2d> edge;
  for (const Eigen::Vector2d& uv : r->edge_uv) {
    int iu, iv;
    r->Cell(uv.x(), uv.y(), &iu, &iv);
    const int f = fine.Column(uv.x());
    int32_t front = 0, behind = 0;
    for (int k = std::max(0, f - 1); k <= std::min(fine.nu - 1, f + 1); ++k) {
      front += fine.front[fine.Index(iv, k)];
      behind += fine.behind[fine.Index(iv, k)];
    }
    if (front > behind) continue;
    edge.push_back(uv);
    ++r->edge[r->Index(iu, iv)];
  }
  r->edge_uv.swap(edge);
}

}  // namespace

// Builds the raster of one wall: alpha-shape gaps, ray evidence, leaf and
// frame points. `band` gets the points within the wall depth (for inliers).
WallRaster BuildRaster(const WorkingCloud& cloud, const RasterPointIndex& index, const Plane& w,
                       const std::vector<Plane>& planes, const std::vector<int>& plane_of,
                       const OpeningOptions& o, std::vector<BandPoint>* band) {
  WallRaster r = EmptyRaster(cloud, w, planes, o);
  r.sky_rays = !cloud.depth_camera && index.max_range2() >= kSkyMinRangeM * kSkyMinRangeM;
  r.virtual_views = cloud.virtual_origins;
  AddWallPoints(cloud, w, MergedLeafPoints(cloud, w, r, o), o, &r);
  const double noise = o.opening_range_noise_per_m2 >= 0 ? o.opening_range_noise_per_m2
                       : cloud.depth_camera              ? kDepthCameraNoisePerM2
                                                         : 0.0;
  const std::vector<char> no_shadow = NoShadowPlanes(w, planes, o);
  const RayVoter vote{
      cloud, w, plane_of, no_shadow, o, noise, std::cos(o.opening_max_incidence_deg * kDeg), &r};
  FineColumns fine(r);
  // Only the points that can touch the raster (the index's candidates): the
  // farthest from the face that counts there is the deepest of CountNearFace,
  // the near band and the face band (grows with range squared).
  const FaceRect face{r.n, r.t, r.u0, r.U(r.nu), r.floor_z, r.V(r.nv)};
  const double depth = std::max({o.door_leaf_max_offset_m, o.opening_depth_max_m, kNearM,
                                 o.opening_behind_min_m + noise * index.max_range2()});
  std::vector<int32_t> points;
  index.OwnCandidates(w, face, depth, o.opening_occluder_min_m, &points);
  ScanPoints(cloud, w, planes, plane_of, o, vote, points, &fine, &r, band);
  std::vector<uint32_t> slots;
  index.ViewCandidates(w, face, o.opening_occluder_min_m, &slots);
  VoteOtherViews(cloud, w, o, vote, slots);
  KeepEdgesNotInFront(fine, &r);
  const double v_lo = r.floor_z + o.opening_border_m, v_hi = r.ceiling_z - o.opening_border_m;
  const auto rings = WallGapRings(r.wall_uv, o.opening_alpha_radius_m,
                                  o.opening_alpha_radius_m * o.opening_alpha_radius_m,
                                  Eigen::Vector2d(r.u0, v_lo), Eigen::Vector2d(r.U(r.nu), v_hi));
  RasterizeGaps(rings, v_lo, v_hi, &r);
  CloseJunctions(&r);
  return r;
}

}  // namespace scan2bim::stages::internal
