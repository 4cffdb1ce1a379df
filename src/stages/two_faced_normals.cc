// Normals of thin walls seen from both sides (internal/two_faced_normals.h).
#include "internal/two_faced_normals.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>

#include "internal/point_ops.h"
#include "internal/surface_noise.h"
#include "scan2bim/core/log.h"
#include "scan2bim/core/math.h"

namespace scan2bim::stages::internal {
namespace {

// A refit needs this many neighbours from the point's own sensor ...
constexpr size_t kMinRefitPoints = 6;
// ... that do not lie on a line (middle eigenvalue share, as in PcaNormals),
// and the other neighbours this many voxels off its face (a thin wall's other
// face: walls are 5 cm thick or more, the voxel 2 cm).
constexpr double kMinPlaneMiddleShare = 0.02;
constexpr double kMinSheetGapVoxels = 3.0;

// Whether point j was seen from a sensor that saw point i: the same real
// origin, or a shared virtual viewpoint.
bool SeenFromSameSide(const WorkingCloud& c, size_t i, size_t j) {
  if (c.view_offsets.size() != c.size() + 1) return c.origin_index[i] == c.origin_index[j];
  for (uint32_t a = c.view_offsets[i]; a < c.view_offsets[i + 1]; ++a)
    for (uint32_t b = c.view_offsets[j]; b < c.view_offsets[j + 1]; ++b)
      if (c.views[a] == c.views[b]) return true;
  return false;
}

// Whether the `others` lie off the plane of `own` (normal n) by a median of
// at least kMinSheetGapVoxels voxels.
bool OthersOffFace(const WorkingCloud& c, const std::vector<std::size_t>& own,
                   const std::vector<std::size_t>& others, const Eigen::Vector3f& n) {
  if (others.empty()) return false;
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();
  for (std::size_t j : own) centre += c.points[j];
  centre /= static_cast<float>(own.size());
  std::vector<float> d;
  for (std::size_t j : others) d.push_back(std::abs(n.dot(c.points[j] - centre)));
  return NthSmallest(&d, d.size() / 2) >= kMinSheetGapVoxels * c.voxel_size_m;
}

// A thin wall's two faces in one neighbourhood told apart by geometry
// alone (virtual viewpoints see through such a wall, so the split by sensor
// finds one side only): for each principal axis of point i's neighbourhood
// taken as the normal, the neighbours within half the sheet gap of the plane
// through i. The split with the most such points, flatter than before
// and with the rest a second sheet off it, gives the normal.
bool SplitBySheets(const WorkingCloud& c, size_t i, const PreprocessOptions& o,
                   Eigen::Vector3f* normal, float* curvature) {
  const uint32_t e0 = c.neighbor_offsets[i], e1 = c.neighbor_offsets[i + 1];
  size_t count = 0;
  const Eigen::Vector3d mean = NeighbourMean(c, i, &count);
  if (count < kMinRefitPoints) return false;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (uint32_t k = e0; k < e1; ++k)
    if (c.neighbors[k] >= 0) {
      const Eigen::Vector3d d = c.points[size_t(c.neighbors[k])].cast<double>() - mean;
      cov += d * d.transpose();
    }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  const double half_gap = 0.5 * kMinSheetGapVoxels * c.voxel_size_m;
  size_t best = 0;
  std::vector<std::size_t> own, others;
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3f d = es.eigenvectors().col(axis).cast<float>();
    own.assign(1, i);
    others.clear();
    for (uint32_t k = e0; k < e1; ++k) {
      const int32_t j = c.neighbors[k];
      if (j < 0 || size_t(j) == i) continue;
      (std::abs(d.dot(c.points[size_t(j)] - c.points[i])) <= half_gap ? own : others)
          .push_back(size_t(j));
    }
    if (own.size() < kMinRefitPoints || own.size() <= best || others.empty()) continue;
    Eigen::Vector3f n;
    float curv;
    double middle;
    Pca(c.points, own, &n, &curv, &middle);
    if (middle < kMinPlaneMiddleShare || curv > o.refit_max_ratio * c.curvature[i]) continue;
    if (!OthersOffFace(c, own, others, n)) continue;
    best = own.size();
    *normal = n;
    *curvature = curv;
  }
  return best > 0;
}

}  // namespace

void RefitTwoFacedNormals(const PreprocessOptions& o, bool by_sheets, WorkingCloud* cloud) {
  const size_t n = cloud->size();
  // Depth-camera frames are dense at their short range; their noise, not a
  // second face, makes their normals curved.
  if (o.refit_min_curvature <= 0 || cloud->depth_camera || cloud->origin_index.size() != n ||
      cloud->neighbor_offsets.size() != n + 1)
    return;
  std::vector<uint8_t> refit(n, 0);
  ParallelFor(n, [&](size_t b, size_t e) {
    std::vector<std::size_t> own, others;
    for (size_t i = b; i < e; ++i) {
      if (cloud->curvature[i] < o.refit_min_curvature || cloud->origin_index[i] < 0) continue;
      own.assign(1, i);
      others.clear();
      const uint32_t e0 = cloud->neighbor_offsets[i], e1 = cloud->neighbor_offsets[i + 1];
      for (uint32_t k = e0; k < e1; ++k) {
        const int32_t j = cloud->neighbors[k];
        if (j < 0 || size_t(j) == i) continue;
        const bool same = cloud->origin_index[j] >= 0 && SeenFromSameSide(*cloud, i, j);
        (same ? own : others).push_back(size_t(j));
      }
      Eigen::Vector3f normal;
      float curvature;
      double middle = 0;
      // Too few of its own, or all of them: nothing to separate.
      bool split = own.size() >= kMinRefitPoints && own.size() + 1 < e1 - e0;
      if (split) {
        Pca(cloud->points, own, &normal, &curvature, &middle);
        // The others must form a second sheet off this face (a depth camera's
        // overlapping frames of one surface are within its noise of it).
        split = middle >= kMinPlaneMiddleShare &&
                curvature <= o.refit_max_ratio * cloud->curvature[i] &&
                OthersOffFace(*cloud, own, others, normal);
      }
      if (!split && !(by_sheets && SplitBySheets(*cloud, i, o, &normal, &curvature))) continue;
      cloud->normals[i] = normal;
      cloud->curvature[i] = curvature;
      refit[i] = 1;
    }
  });
  LogVerbose("preprocess: " + std::to_string(std::count(refit.begin(), refit.end(), 1)) +
             " normals refit over their own sensor's neighbours");
}

}  // namespace scan2bim::stages::internal
