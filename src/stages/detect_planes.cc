#include "scan2bim/stages/detect_planes.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "internal/plane_fit.h"
#include "internal/plane_noise.h"
#include "internal/region_growing.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/log.h"
#include "scan2bim/core/math.h"
#include "scan2bim/core/options.h"

namespace scan2bim {

void PlaneOptions::Check() const {
  CheckOptionRanges("planes", *this);
  if (!(noise_max_sigma_m >= noise_min_sigma_m))
    throw Error("planes", "", "noise_max_sigma_m must be >= noise_min_sigma_m");
}

namespace stages::internal {

constexpr double kAreaCellM = 0.1;  // cell of Plane::area_m2

void PlaneAxes(const Eigen::Vector3d& normal, Eigen::Vector3d* u, Eigen::Vector3d* v) {
  Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d h = z - normal * normal.dot(z);
  if (h.norm() < 1e-3) {  // horizontal plane: u = x, v = y
    *u = (Eigen::Vector3d::UnitX() - normal * normal.x()).normalized();
    *v = normal.cross(*u).normalized();
    return;
  }
  *v = h.normalized();
  *u = v->cross(normal).normalized();
}

void FitPlane(const std::vector<Eigen::Vector3f>& points,
              const std::vector<Eigen::Vector3f>& normals, double voxel_size, Plane* plane) {
  const auto& in = plane->inliers;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int32_t i : in) c += points[i].cast<double>();
  c /= static_cast<double>(in.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  Eigen::Vector3d mn = Eigen::Vector3d::Constant(kInf), mx = -mn;
  double vote = 0;
  for (int32_t i : in) {
    Eigen::Vector3d d = points[i].cast<double>() - c;
    cov += d * d.transpose();
    mn = mn.cwiseMin(points[i].cast<double>());
    mx = mx.cwiseMax(points[i].cast<double>());
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  Eigen::Vector3d n = es.eigenvectors().col(0).normalized();
  for (int32_t i : in) vote += n.dot(normals[i].cast<double>());
  if (vote < 0) n = -n;
  plane->normal = n;
  plane->centroid = c;
  plane->offset = n.dot(c);
  plane->min = mn;
  plane->max = mx;
  plane->rms_m = std::sqrt(std::max(0.0, es.eigenvalues()(0)) / static_cast<double>(in.size()));
  // Area covered: 10 cm cells of the plane holding inliers. Counting voxels
  // instead would undercount scans sampled sparsely across their scan lines.
  Eigen::Vector3d u, v;
  PlaneAxes(n, &u, &v);
  const double cell = std::max(voxel_size, kAreaCellM);
  std::vector<int64_t> cells;
  cells.reserve(in.size());
  for (int32_t i : in) {
    Eigen::Vector3d q = points[i].cast<double>();
    int64_t a = static_cast<int64_t>(std::floor(u.dot(q) / cell)) + (1 << 24);
    int64_t b = static_cast<int64_t>(std::floor(v.dot(q) / cell)) + (1 << 24);
    cells.push_back((a << 26) | b);
  }
  std::sort(cells.begin(), cells.end());
  size_t occupied = std::unique(cells.begin(), cells.end()) - cells.begin();
  plane->area_m2 = static_cast<double>(occupied) * cell * cell;
}

}  // namespace stages::internal

namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int Find(int a) { return parent[a] == a ? a : parent[a] = Find(parent[a]); }
  void Unite(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// Gap between the in-plane bounding rectangles of two (nearly coplanar) planes.
double InPlaneGap(const Plane& a, const Plane& b, const std::vector<Eigen::Vector3f>& points) {
  Eigen::Vector3d u, v;
  stages::internal::PlaneAxes(a.normal, &u, &v);
  auto range = [&](const Plane& p, Eigen::Vector4d* r) {
    *r << kInf, -kInf, kInf, -kInf;
    for (int32_t i : p.inliers) {
      Eigen::Vector3d q = points[i].cast<double>();
      double x = u.dot(q), y = v.dot(q);
      (*r)(0) = std::min((*r)(0), x);
      (*r)(1) = std::max((*r)(1), x);
      (*r)(2) = std::min((*r)(2), y);
      (*r)(3) = std::max((*r)(3), y);
    }
  };
  Eigen::Vector4d ra, rb;
  range(a, &ra);
  range(b, &rb);
  double gx = std::max(0.0, std::max(ra(0) - rb(1), rb(0) - ra(1)));
  double gy = std::max(0.0, std::max(ra(2) - rb(3), rb(2) - ra(3)));
  return std::hypot(gx, gy);
}

// Range-dependent tolerance of depth cameras (zero for laser scans).
double RangeNoise(const WorkingCloud& cloud, const PlaneOptions& o) {
  return o.range_noise_per_m2 >= 0 ? o.range_noise_per_m2 : (cloud.depth_camera ? 0.003 : 0.0);
}

double RangeSq(const WorkingCloud& cloud, const Eigen::Vector3d& p) {
  double best = -1;
  for (const auto& o : cloud.sensor_origins) {
    double d = (p - o.cast<double>()).squaredNorm();
    if (best < 0 || d < best) best = d;
  }
  return std::max(0.0, best);
}

std::vector<Plane> GrowPlanes(const WorkingCloud& cloud, const PlaneOptions& options) {
  stages::internal::RegionGrowingParams rg;
  rg.max_distance = options.max_distance_m;
  rg.max_angle_deg = options.max_angle_deg;
  rg.min_points = options.min_points;
  const double noise = RangeNoise(cloud, options);
  std::vector<float> tolerance;
  if (noise > 0 && !cloud.sensor_origins.empty()) {
    tolerance.resize(cloud.size());
    for (size_t i = 0; i < cloud.size(); ++i)
      tolerance[i] = static_cast<float>(noise * RangeSq(cloud, cloud.points[i].cast<double>()));
  }
  auto regions =
      stages::internal::GrowPlaneRegions(cloud.points, cloud.normals, cloud.curvature,
                                         cloud.neighbor_offsets, cloud.neighbors, tolerance, rg);
  LogVerbose("planes: region growing found " + std::to_string(regions.size()) + " regions");
  std::vector<Plane> planes(regions.size());
  for (size_t i = 0; i < regions.size(); ++i) {
    planes[i].inliers = std::move(regions[i]);
    stages::internal::FitPlane(cloud.points, cloud.normals, cloud.voxel_size_m, &planes[i]);
  }
  return planes;
}

// Median radius of the normal estimate's neighbourhoods (over a sample).
double NormalRadius(const WorkingCloud& cloud) {
  std::vector<float> r;
  const size_t step = std::max<size_t>(1, cloud.size() / 5000);
  for (size_t i = 0; i + 1 < cloud.neighbor_offsets.size() && i < cloud.size(); i += step) {
    float m = 0;
    for (uint32_t e = cloud.neighbor_offsets[i]; e < cloud.neighbor_offsets[i + 1]; ++e)
      m = std::max(m, (cloud.points[cloud.neighbors[e]] - cloud.points[i]).norm());
    r.push_back(m);
  }
  if (r.empty()) return 2.0 * cloud.voxel_size_m;
  std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
  return std::max<double>(r[r.size() / 2], cloud.voxel_size_m);
}

stages::internal::NoiseParams MakeNoiseParams(const WorkingCloud& cloud, const PlaneOptions& o) {
  stages::internal::NoiseParams np;
  np.k_sigma = o.label_k_sigma;
  np.tile_m = o.noise_tile_m;
  np.min_sigma_m = o.noise_min_sigma_m;
  np.max_sigma_m = o.noise_max_sigma_m;
  np.base_angle_deg = o.max_angle_deg;
  np.max_angle_deg = std::max(o.noise_max_angle_deg, o.max_angle_deg);
  np.normal_radius_m = NormalRadius(cloud);
  return np;
}

// Coplanar planes (walls split by doorways or clutter, depth steps): normals
// within merge_angle_deg and offsets within the larger of merge_distance_m and
// merge_k_sigma times the smaller of their sigmas (a fragment whose band
// caught two surfaces has a large one), or, where the larger one's band is
// wider than merge_distance_m, the smaller one inside it; in-plane gap up to
// merge_gap_m.
std::vector<Plane> MergeCoplanar(const WorkingCloud& cloud, const PlaneOptions& options,
                                 const std::vector<stages::internal::PlaneScale>& scales,
                                 const stages::internal::NoiseParams& np,
                                 std::vector<Plane> planes) {
  const double noise = RangeNoise(cloud, options);
  const double cos_merge = std::cos(options.merge_angle_deg * M_PI / 180.0);
  const double cos_band = std::cos(options.merge_band_angle_deg * M_PI / 180.0);
  const bool by_scale = options.merge_k_sigma > 0 && !scales.empty();
  stages::internal::NoiseParams merge_np = np;
  merge_np.k_sigma = options.merge_k_sigma;
  UnionFind uf(planes.size());
  // Band rule: each plane joins at most one larger host (the one holding the
  // largest share of it), so a mixed fragment cannot chain two surfaces.
  std::vector<int> host(planes.size(), -1);
  std::vector<double> host_share(planes.size(), 0.0);
  for (size_t a = 0; a < planes.size(); ++a) {
    for (size_t b = a + 1; b < planes.size(); ++b) {
      const Plane &pa = planes[a], &pb = planes[b];
      const double cos_ab = pa.normal.dot(pb.normal);
      if (cos_ab < std::min(cos_merge, by_scale ? cos_band : 1.0)) continue;
      double merge_dist =
          std::max(options.merge_distance_m,
                   noise * std::min(RangeSq(cloud, pa.centroid), RangeSq(cloud, pb.centroid)));
      if (by_scale)
        merge_dist =
            std::max(merge_dist, options.merge_k_sigma *
                                     std::min(scales[a].plane_sigma(), scales[b].plane_sigma()));
      // Cheap bounding-box rejection before the exact tests.
      Eigen::Vector3d gap = (pa.min - pb.max).cwiseMax(pb.min - pa.max).cwiseMax(0.0);
      if (gap.norm() > options.merge_gap_m + merge_dist) continue;
      const bool coplanar = cos_ab >= cos_merge &&
                            std::abs(pa.Distance(pb.centroid)) <= merge_dist &&
                            std::abs(pb.Distance(pa.centroid)) <= merge_dist;
      if (coplanar) {
        if (InPlaneGap(pa, pb, cloud.points) <= options.merge_gap_m)
          uf.Unite(static_cast<int>(a), static_cast<int>(b));
        continue;
      }
      if (!by_scale) continue;
      const size_t big = pa.inliers.size() >= pb.inliers.size() ? a : b, small = a + b - big;
      // Only a host noisier than the fixed merge distance widens the merge.
      if (options.merge_k_sigma * scales[big].plane_sigma() <= options.merge_distance_m) continue;
      const double share =
          stages::internal::ShareInBand(cloud, planes[big], scales[big], planes[small], merge_np);
      if (share < options.merge_band_share || share <= host_share[small]) continue;
      if (InPlaneGap(pa, pb, cloud.points) > options.merge_gap_m) continue;
      host[small] = static_cast<int>(big);
      host_share[small] = share;
    }
  }
  for (size_t b = 0; b < planes.size(); ++b)
    if (host[b] >= 0) uf.Unite(static_cast<int>(b), host[b]);
  std::vector<Plane> merged;
  std::vector<int> slot(planes.size(), -1);
  for (size_t i = 0; i < planes.size(); ++i) {
    int r = uf.Find(static_cast<int>(i));
    if (slot[r] < 0) {
      slot[r] = static_cast<int>(merged.size());
      merged.push_back(Plane());
    }
    auto& dst = merged[slot[r]].inliers;
    dst.insert(dst.end(), planes[i].inliers.begin(), planes[i].inliers.end());
  }
  for (Plane& p : merged) {
    std::sort(p.inliers.begin(), p.inliers.end());
    stages::internal::FitPlane(cloud.points, cloud.normals, cloud.voxel_size_m, &p);
  }
  return merged;
}

}  // namespace

std::vector<Plane> DetectPlanes(const WorkingCloud& cloud, const PlaneOptions& options) {
  options.Check();
  if (cloud.size() < static_cast<size_t>(options.min_points))
    throw Error("planes", "",
                "too few points for plane detection (" + std::to_string(cloud.size()) + ")");
  std::vector<Plane> planes = GrowPlanes(cloud, options);
  const stages::internal::NoiseParams np = MakeNoiseParams(cloud, options);
  std::vector<stages::internal::PlaneScale> scales;
  if (options.merge_k_sigma > 0) scales = stages::internal::EstimatePlaneScales(cloud, planes, np);
  std::vector<Plane> merged = MergeCoplanar(cloud, options, scales, np, std::move(planes));
  if (options.label_k_sigma > 0) {
    scales = stages::internal::EstimatePlaneScales(cloud, merged, np);
    size_t n = stages::internal::AssignByScale(cloud, scales, np, &merged);
    LogVerbose("planes: " + std::to_string(n) + " points joined a plane within " +
               std::to_string(options.label_k_sigma) + " sigma");
    for (size_t i = 0; i < merged.size(); ++i) merged[i].noise_sigma_m = scales[i].max_sigma();
  }
  std::stable_sort(merged.begin(), merged.end(), [](const Plane& a, const Plane& b) {
    return a.inliers.size() > b.inliers.size();
  });
  for (size_t i = 0; i < merged.size(); ++i) merged[i].id = static_cast<int>(i);
  LogVerbose("planes: " + std::to_string(merged.size()) + " planes after merging");
  return merged;
}

}  // namespace scan2bim
