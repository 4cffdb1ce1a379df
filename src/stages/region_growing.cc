// The CGAL region growing translation unit.
#include "internal/region_growing.h"

#include <CGAL/Shape_detection/Region_growing/Region_growing.h>
#include <CGAL/property_map.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "internal/parallel_for.h"

namespace scan2bim::stages::internal {
namespace {

// A RegionType for CGAL::Shape_detection::Region_growing that keeps running
// moments of the region, so each refit costs O(new points) instead of the
// O(region) refit of Least_squares_plane_fit_region (quadratic on big walls).
class IncrementalPlaneRegion {
 public:
  IncrementalPlaneRegion(const std::vector<Eigen::Vector3f>& points,
                         const std::vector<Eigen::Vector3f>& normals,
                         const std::vector<float>& tolerance, const RegionGrowingParams& params)
      : points_(points),
        normals_(normals),
        tolerance_(tolerance),
        max_distance_(params.max_distance),
        min_cos_(std::cos(params.max_angle_deg * M_PI / 180.0)),
        min_size_(static_cast<size_t>(std::max(1, params.min_points))) {}

  bool is_part_of_region(std::size_t, std::size_t query, const std::vector<std::size_t>&) const {
    Eigen::Vector3d p = points_[query].cast<double>();
    double tol =
        tolerance_.empty() ? max_distance_ : std::max<double>(max_distance_, tolerance_[query]);
    if (std::abs(normal_.dot(p) - offset_) > tol) return false;
    return std::abs(normal_.dot(normals_[query].cast<double>())) >= min_cos_;
  }

  bool is_valid_region(const std::vector<std::size_t>& region) const {
    return region.size() >= min_size_;
  }

  void update(const std::vector<std::size_t>& region) {
    if (region.size() == 1 || region.size() < counted_) {  // a new region starts
      origin_ = points_[region[0]].cast<double>();
      sum_.setZero();
      sum_sq_.setZero();
      counted_ = 0;
      normal_ = normals_[region[0]].cast<double>().normalized();
      offset_ = normal_.dot(origin_);
    }
    for (; counted_ < region.size(); ++counted_) {
      Eigen::Vector3d d = points_[region[counted_]].cast<double>() - origin_;
      sum_ += d;
      sum_sq_ += d * d.transpose();
    }
    if (counted_ < 3) return;
    double n = static_cast<double>(counted_);
    Eigen::Vector3d mean = sum_ / n;
    Eigen::Matrix3d cov = sum_sq_ / n - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    // A line-like region (two tiny eigenvalues) has no reliable plane yet.
    if (es.eigenvalues()(1) <= 1e-12) return;
    normal_ = es.eigenvectors().col(0);
    offset_ = normal_.dot(mean + origin_);
  }

 private:
  const std::vector<Eigen::Vector3f>& points_;
  const std::vector<Eigen::Vector3f>& normals_;
  const std::vector<float>& tolerance_;
  double max_distance_, min_cos_;
  size_t min_size_;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero(), sum_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_sq_ = Eigen::Matrix3d::Zero();
  size_t counted_ = 0;
  Eigen::Vector3d normal_ = Eigen::Vector3d::UnitZ();
  double offset_ = 0.0;
};

// NeighborQuery over the precomputed neighbourhood graph.
class GraphNeighborQuery {
 public:
  GraphNeighborQuery(const std::vector<uint32_t>& offsets, const std::vector<int32_t>& neighbors)
      : offsets_(offsets), neighbors_(neighbors) {}
  void operator()(std::size_t i, std::vector<std::size_t>& out) const {
    out.clear();
    for (uint32_t k = offsets_[i]; k < offsets_[i + 1]; ++k)
      if (static_cast<std::size_t>(neighbors_[k]) != i) out.push_back(neighbors_[k]);
  }

 private:
  const std::vector<uint32_t>& offsets_;
  const std::vector<int32_t>& neighbors_;
};

}  // namespace

std::vector<std::vector<int32_t>> GrowPlaneRegions(const std::vector<Eigen::Vector3f>& points,
                                                   const std::vector<Eigen::Vector3f>& normals,
                                                   const std::vector<float>& curvature,
                                                   const std::vector<uint32_t>& offsets,
                                                   const std::vector<int32_t>& neighbors,
                                                   const std::vector<float>& tolerance,
                                                   const RegionGrowingParams& params) {
  std::vector<std::vector<int32_t>> out;
  if (points.size() < 3 || offsets.size() != points.size() + 1) return out;
  // Seeds: flattest first; ties by index keep the order deterministic.
  std::vector<std::size_t> seeds(points.size());
  std::iota(seeds.begin(), seeds.end(), 0);
  ParallelSort(seeds.begin(), seeds.end(), [&](std::size_t a, std::size_t b) {
    return curvature[a] < curvature[b] || (curvature[a] == curvature[b] && a < b);
  });

  using Range = std::vector<Eigen::Vector3f>;
  using SeedMap = CGAL::Pointer_property_map<std::size_t>::type;
  using RegionGrowing = CGAL::Shape_detection::Region_growing<Range, GraphNeighborQuery,
                                                              IncrementalPlaneRegion, SeedMap>;
  GraphNeighborQuery query(offsets, neighbors);
  IncrementalPlaneRegion region(points, normals, tolerance, params);
  RegionGrowing growing(points, query, region, CGAL::make_property_map(seeds));
  std::vector<std::vector<std::size_t>> regions;
  growing.detect(std::back_inserter(regions));

  out.reserve(regions.size());
  for (const auto& r : regions) {
    std::vector<int32_t> idx(r.begin(), r.end());
    std::sort(idx.begin(), idx.end());
    out.push_back(std::move(idx));
  }
  return out;
}

}  // namespace scan2bim::stages::internal
