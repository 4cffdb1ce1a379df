#include "internal/refine_axes.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "internal/refine.h"
#include "scan2bim/core/math.h"
#include "scan2bim/stages/preprocess.h"

namespace scan2bim::pipeline::internal {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3f;

// Normals of the dense cloud on this voxel grid: fine enough for 2 cm reveals
// seen obliquely, coarse enough to be quick on 200k-point captures.
constexpr double kNormalVoxelM = 0.01;
// Normals within this angle count as the same direction (PCA normals of
// Kinect v2 data at 1 cm scatter by a few degrees).
constexpr double kModeDeg = 10.0;
// Relief normals (reveals, sill, lintel, frame sides) are within this angle
// of the wall plane.
constexpr double kReliefDeg = 20.0;

// The direction most of `dirs` agree with (as axes, either sign), refined by
// the mean of its inliers; *count = its inliers.
Vector3d AxisMode(const std::vector<Vector3d>& dirs, size_t* count) {
  const double cos_tol = std::cos(Radians(kModeDeg));
  const size_t step = std::max<size_t>(1, dirs.size() / 300);
  Vector3d best = Vector3d::UnitX();
  *count = 0;
  for (size_t s = 0; s < dirs.size(); s += step) {
    size_t c = 0;
    for (const Vector3d& d : dirs) c += std::abs(d.dot(dirs[s])) > cos_tol;
    if (c > *count) *count = c, best = dirs[s];
  }
  for (int it = 0; it < 2; ++it) {
    Vector3d sum = Vector3d::Zero();
    for (const Vector3d& d : dirs)
      if (std::abs(d.dot(best)) > cos_tol) sum += d.dot(best) > 0 ? d : Vector3d(-d);
    if (sum.norm() > 0) best = sum.normalized();
  }
  return best;
}

}  // namespace

Oriented Normals(const PointCloud& dense) {
  PreprocessOptions pre;
  pre.voxel_size_m = kNormalVoxelM;
  pre.viewpoints.virtual_viewpoints = false;
  const WorkingCloud wc = Preprocess(dense, Frame(), pre);
  Oriented o;
  for (size_t i = 0; i < wc.points.size(); ++i) {
    o.p.push_back(wc.points[i].cast<double>());
    o.n.push_back(wc.normals[i].cast<double>());
  }
  return o;
}

std::vector<Vector3d> WallCandidates(const Oriented& c, const RefineOptions& o) {
  const double max_z = std::sin(Radians(o.align_max_tilt_deg));
  std::vector<Vector3d> horiz, rest;
  for (const Vector3d& n : c.n)
    if (std::abs(n.z()) < max_z) horiz.push_back(n);
  std::vector<Vector3d> out;
  if (horiz.size() < 50) return out;
  size_t n1 = 0, n2 = 0;
  const Vector3d w1 = AxisMode(horiz, &n1);
  out.push_back(w1);
  for (const Vector3d& n : horiz)
    if (std::abs(n.dot(w1)) < std::cos(Radians(45.0))) rest.push_back(n);
  if (rest.size() >= 50) {
    const Vector3d w2 = AxisMode(rest, &n2);
    if (n2 * 5 >= n1) out.push_back(w2);
  }
  return out;
}

bool MakeAxes(const Oriented& c, const PointCloud& dense, Vector3d w, WallAxes* a) {
  const double cos_mode = std::cos(Radians(kModeDeg));
  // Face offset: 5 mm histogram of w.p over points facing w (either sign for now).
  auto face_offset = [&](const Vector3d& dir) {
    std::vector<double> v;
    for (size_t i = 0; i < c.p.size(); ++i)
      if (c.n[i].dot(dir) > cos_mode || c.n[i].dot(dir) < -cos_mode) v.push_back(dir.dot(c.p[i]));
    if (v.empty()) return 0.0;
    constexpr double kBin = 0.005;
    const double lo = *std::min_element(v.begin(), v.end());
    std::vector<int> h(static_cast<size_t>((*std::max_element(v.begin(), v.end()) - lo) / kBin) +
                       1);
    for (double x : v) ++h[static_cast<size_t>((x - lo) / kBin)];
    const double peak = lo + (std::max_element(h.begin(), h.end()) - h.begin() + 0.5) * kBin;
    std::vector<double> near;
    for (double x : v)
      if (std::abs(x - peak) < 0.01) near.push_back(x);
    return Quantile(near, 0.5);
  };
  double d = face_offset(w);
  if (!dense.sensor_origins.empty()) {
    Vector3d mean = Vector3d::Zero();
    for (const Vector3f& s : dense.sensor_origins) mean += s.cast<double>();
    mean /= static_cast<double>(dense.sensor_origins.size());
    if (w.dot(mean) < d) w = -w, d = -d;
  } else {
    size_t behind = 0, front = 0;
    for (const Vector3d& p : c.p) {
      const double q = w.dot(p) - d;
      behind += q < -2 * kFaceTolM && q > -0.5;
      front += q > 2 * kFaceTolM && q < 0.5;
    }
    if (front > behind) w = -w, d = -d;
  }
  Vector3d e1 = Vector3d::UnitZ() - w.z() * w;
  if (e1.norm() < 1e-3) return false;
  e1.normalize();
  const Vector3d e2 = w.cross(e1);
  std::vector<double> phi;
  const double max_dot = std::sin(Radians(kReliefDeg));
  for (const Vector3d& n : c.n)
    if (std::abs(n.dot(w)) < max_dot) phi.push_back(std::atan2(n.dot(e2), n.dot(e1)));
  if (phi.size() < 50) return false;
  // 4-fold mean (reveals and sills are at right angles), then the mean over
  // its inliers; the branch in (-45, 45] degrees is the one nearest e1.
  double C = 0, S = 0;
  for (double p : phi) C += std::cos(4 * p), S += std::sin(4 * p);
  double phi0 = std::atan2(S, C) / 4;
  for (int it = 0; it < 2; ++it) {
    double sum = 0;
    size_t n = 0;
    for (double p : phi) {
      double r = std::remainder(p - phi0, kPi / 2);
      if (std::abs(r) < Radians(kModeDeg)) sum += r, ++n;
    }
    if (n < 20) return false;
    phi0 += sum / static_cast<double>(n);
  }
  a->w = w;
  a->up = std::cos(phi0) * e1 + std::sin(phi0) * e2;
  a->u = a->up.cross(w);
  a->d = d;
  return true;
}

}  // namespace scan2bim::pipeline::internal
