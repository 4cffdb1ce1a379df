// Each plane's own residual scale, and the points it claims by that scale.
// A fixed distance tolerance suits a laser scan (sigma ~3 mm everywhere) but
// not a depth camera, whose noise grows with range squared (2.4 cm at 4 m for
// a Kinect v1): the plane's far parts lose most of their points.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "scan2bim/core/building_model.h"
#include "scan2bim/stages/working_cloud.h"

namespace scan2bim::stages::internal {

struct NoiseParams {
  double k_sigma = 3.0;           // a point within k sigma of its plane belongs to it
  double tile_m = 0.5;            // in-plane tile of the sigma estimate
  double min_sigma_m = 0.002;     // floor of a tile's sigma
  double max_sigma_m = 0.04;      // cap of a tile's sigma
  double base_angle_deg = 15.0;   // normal deviation allowed at zero noise
  double max_angle_deg = 60.0;    // cap of the noise-loosened normal deviation
  double normal_radius_m = 0.04;  // radius of the normal estimate's neighbourhood
  int iterations = 2;             // band / sigma refinements per plane
  int min_tile_points = 30;       // fewer: the tile takes the plane-wide sigma
};

// Robust residual sigma of one plane over in-plane tiles.
class PlaneScale {
 public:
  PlaneScale() = default;
  // Tiles from the plane's inliers; the plane reaches one tile beyond them.
  PlaneScale(const Plane& plane, const std::vector<Eigen::Vector3f>& pts, const NoiseParams& np);
  bool Reaches(const Eigen::Vector3f& p) const;
  // Sigma at (the tile of) a working point, the plane-wide sigma off the
  // tiles; `min_cos` receives the cosine of the normal deviation allowed there.
  double At(const Eigen::Vector3f& p, float* min_cos = nullptr) const;
  // Re-estimates the tiles from the residuals of the points `idx`, each one
  // accepted within window[k] of the plane (MAD, corrected for the truncation;
  // an infinite window gives the plain MAD). A tile's sigma at most doubles
  // per call and stays within a fixed factor of `limit` (the plain MAD of the
  // plane's inliers), so a band that caught another surface cannot run away.
  void Estimate(const Plane& plane, const std::vector<Eigen::Vector3f>& pts,
                const std::vector<int32_t>& idx, const std::vector<float>& window,
                const NoiseParams& np, const PlaneScale* limit = nullptr);
  double plane_sigma() const { return plane_sigma_; }
  double max_sigma() const { return max_sigma_; }

 private:
  int64_t Key(const Eigen::Vector3f& p) const;
  float CosOf(double sigma) const;
  Eigen::Vector3f u_ = Eigen::Vector3f::UnitX(), v_ = Eigen::Vector3f::UnitY();
  double tile_ = 0.5;
  double plane_sigma_ = 0.0, max_sigma_ = 0.0;
  float plane_cos_ = 0.0f;
  double base_angle_deg_ = 15.0, max_angle_deg_ = 60.0, normal_radius_m_ = 0.04;
  std::vector<int64_t> reach_;  // sorted keys of the inliers' tiles and their ring
  std::vector<int64_t> keys_;   // sorted keys of the tiles with a sigma
  std::vector<float> sigma_;    // per key
  std::vector<float> cos_;      // per key
};

// Sigma of a zero-mean Gaussian whose absolute values, truncated at `window`,
// have the median `median_abs` (window <= 0: untruncated). A median at half
// the window or more means the window cut most of the distribution: returns
// `window` (the caller widens and retries).
double TruncatedSigma(double median_abs, double window);

// Scales of every plane: the plain MAD of its inliers (biased low: they were
// grown within a fixed tolerance), then refined by re-collecting the band of
// connected points within k sigma (NoiseParams::iterations times); from below,
// the truncated-MAD fixed point is well conditioned.
std::vector<PlaneScale> EstimatePlaneScales(const WorkingCloud& cloud,
                                            const std::vector<Plane>& planes,
                                            const NoiseParams& np);

// Working points connected to the plane's inliers through the neighbourhood
// graph and within k sigma of it (normals within the noise-loosened angle).
// `stamp` (one int per point, reused across calls) marks the visited points.
std::vector<int32_t> PlaneBand(const WorkingCloud& cloud, const Plane& plane,
                               const PlaneScale& scale, const NoiseParams& np,
                               std::vector<int32_t>* stamp, int32_t mark);

// Gives every point outside all planes to the band (Plane::band) of the
// plane that reaches it with the smallest distance in sigmas; returns the
// number assigned.
size_t AssignByScale(const WorkingCloud& cloud, const std::vector<PlaneScale>& scales,
                     const NoiseParams& np, std::vector<Plane>* planes);

// Share of `b`'s inliers (a sample of them) inside `a`'s k-sigma band.
double ShareInBand(const WorkingCloud& cloud, const Plane& a, const PlaneScale& sa, const Plane& b,
                   const NoiseParams& np);

}  // namespace scan2bim::stages::internal
