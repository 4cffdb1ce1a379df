// Dense occupancy grid with line-of-sight queries (see the header).
#include "internal/voxel_occupancy.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "internal/parallel_for.h"

namespace scan2bim::stages::internal {
namespace {

// Share of points trimmed at each end of every axis: stray far returns.
constexpr double kTrimShare = 0.001;
// Margin around the trimmed extent, metres: surfaces just past it still block.
constexpr double kMarginM = 0.5;
// Near the target, a cell whose points' mean lies this many cells off the
// target's tangent plane is another surface (a wall's far face, furniture).
constexpr double kOffPlaneCells = 0.3;
// A layer in front of the target: points at least this far off its tangent
// plane towards the viewer (beyond the noise of one surface; a partition's
// two faces are 5 cm or more apart) ...
constexpr float kLayerGapM = 0.025f;
// ... and whose discs of this radius on their tangent planes the ray hits
// (points of a dense surface are a working voxel or two apart) ...
constexpr float kDiscM = 0.03f;
// ... this many times: one stray point is no surface.
constexpr int kMinLayerHits = 2;
// Dilated's lines per pass below which one thread does them all.
constexpr size_t kMinParallelLines = 512;

}  // namespace

VoxelOccupancy::VoxelOccupancy(const std::vector<Eigen::Vector3f>& points, double voxel_m,
                               const std::vector<Eigen::Vector3f>* normals) {
  Eigen::Vector3f lo, hi;
  const size_t stride = std::max<size_t>(1, points.size() / 200000);
  std::vector<float> c;
  for (int a = 0; a < 3; ++a) {
    c.clear();
    for (size_t i = 0; i < points.size(); i += stride) c.push_back(points[i][a]);
    const size_t t = size_t(kTrimShare * c.size());
    std::nth_element(c.begin(), c.begin() + t, c.end());
    lo[a] = c[t] - float(kMarginM);
    std::nth_element(c.begin(), c.end() - 1 - t, c.end());
    hi[a] = c[c.size() - 1 - t] + float(kMarginM);
  }
  voxel = voxel_m;
  for (;;) {
    for (int a = 0; a < 3; ++a) n[a] = std::max(1, int(std::ceil((hi[a] - lo[a]) / voxel)));
    const double cells = double(n[0]) * n[1] * n[2];
    if (cells <= double(kMaxCells)) break;
    voxel *= std::cbrt(cells / double(kMaxCells)) * 1.01;
  }
  origin = lo;
  occ_.assign(size_t(n[0]) * n[1] * n[2], 0);
  const float inv = float(1.0 / voxel);
  std::vector<std::pair<size_t, uint32_t>> cell_point;
  cell_point.reserve(points.size());
  for (size_t m = 0; m < points.size(); ++m) {
    const Eigen::Vector3f q = (points[m] - origin) * inv;
    const int i = int(std::floor(q.x())), j = int(std::floor(q.y())), k = int(std::floor(q.z()));
    if (i < 0 || j < 0 || k < 0 || i >= n[0] || j >= n[1] || k >= n[2]) continue;
    occ_[Index(i, j, k)] = 1;
    cell_point.emplace_back(Index(i, j, k), uint32_t(m));
  }
  ParallelSort(cell_point.begin(), cell_point.end(), std::less<>());  // the pairs are distinct
  const bool layers = normals && normals->size() == points.size();
  for (size_t a = 0; a < cell_point.size();) {
    size_t b = a;
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    for (; b < cell_point.size() && cell_point[b].first == cell_point[a].first; ++b)
      sum += points[cell_point[b].second];
    mean_.emplace_back(cell_point[a].first, sum / float(b - a));
    if (layers) first_.push_back(uint32_t(a));
    a = b;
  }
  if (!layers) return;
  first_.push_back(uint32_t(cell_point.size()));
  pts_.reserve(cell_point.size());
  nrm_.reserve(cell_point.size());
  for (const auto& [cell, m] : cell_point) {
    pts_.push_back(points[m]);
    nrm_.push_back((*normals)[m]);
  }
}

const Eigen::Vector3f* VoxelOccupancy::MeanOf(size_t cell) const {
  auto it = std::lower_bound(mean_.begin(), mean_.end(), cell,
                             [](const auto& e, size_t c) { return e.first < c; });
  return it != mean_.end() && it->first == cell ? &it->second : nullptr;
}

bool VoxelOccupancy::CrossesLayer(size_t cell, const Eigen::Vector3f& a, const Eigen::Vector3f& d,
                                  float len, const Eigen::Vector3f& b,
                                  const Eigen::Vector3f& n) const {
  auto it = std::lower_bound(mean_.begin(), mean_.end(), cell,
                             [](const auto& e, size_t c) { return e.first < c; });
  if (it == mean_.end() || it->first != cell) return false;
  const size_t e = size_t(it - mean_.begin());
  const float side = n.dot(a - b) >= 0 ? 1.f : -1.f;  // the viewer's side of the target
  int hits = 0;
  for (uint32_t q = first_[e]; q < first_[e + 1]; ++q) {
    const Eigen::Vector3f& x = pts_[q];
    const Eigen::Vector3f& m = nrm_[q];
    if (side * n.dot(x - b) < kLayerGapM) continue;
    const float dm = m.dot(d);
    if (std::abs(dm) < 1e-6f) continue;
    const float t = m.dot(x - a) / dm;  // where the ray meets the point's plane
    if (t <= 0 || t >= len || (a + t * d - x).squaredNorm() > kDiscM * kDiscM) continue;
    if (++hits >= kMinLayerHits) return true;
  }
  return false;
}

size_t VoxelOccupancy::CellOf(const Eigen::Vector3f& p) const {
  const Eigen::Vector3f q = (p - origin) / float(voxel);
  int c[3];
  for (int a = 0; a < 3; ++a) c[a] = std::clamp(int(std::floor(q[a])), 0, n[a] - 1);
  return Index(c[0], c[1], c[2]);
}

std::vector<uint8_t> VoxelOccupancy::Dilated(int r) const {
  std::vector<uint8_t> cur = occ_, next(occ_.size());
  if (r <= 0) return cur;
  const size_t strides[3] = {1, size_t(n[0]), size_t(n[0]) * n[1]};
  for (int a = 0; a < 3; ++a) {
    const int len = n[a];
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    const size_t s = strides[a];
    // The lines along the axis are independent: on all cores (a line is
    // hundreds of cells, so a few hundred lines are worth a thread).
    ParallelFor(
        size_t(n[b]) * n[c],
        [&](size_t l0, size_t l1) {
          for (size_t l = l0; l < l1; ++l) {
            const int x = int(l % size_t(n[b])), y = int(l / size_t(n[b]));
            const size_t base = size_t(x) * strides[b] + size_t(y) * strides[c];
            int count = 0;
            for (int t = 0; t < std::min(r, len); ++t) count += cur[base + t * s];
            for (int t = 0; t < len; ++t) {
              if (t + r < len) count += cur[base + (t + r) * s];
              if (t - r - 1 >= 0) count -= cur[base + (t - r - 1) * s];
              next[base + t * s] = count > 0;
            }
          }
        },
        kMinParallelLines);
    cur.swap(next);
  }
  return cur;
}

bool VoxelOccupancy::LineOfSight(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float end_skip,
                                 const Eigen::Vector3f& normal, bool thin_layers) const {
  const Eigen::Vector3f d = b - a;
  const float len = d.norm();
  if (len <= 0) return true;
  const float inv = float(1.0 / voxel);
  const Eigen::Vector3f qa = (a - origin) * inv, qd = d / len;  // t in cells
  // The target's own cell never blocks as occupied; near it only cells off
  // its plane do, or (with normals) a thin layer in front of it.
  const bool layers = thin_layers && !pts_.empty() && normal.squaredNorm() > 0;
  const float end_cells = len * inv - 0.5f, skip_from = (len - end_skip) * inv;
  const float stop = layers ? len * inv : end_cells;
  const float plane_tol = float(kOffPlaneCells * voxel);
  size_t last = size_t(-1);
  // Half a cell: every cell the ray crosses deeply is sampled; a quarter near
  // the target, where a thin layer may lie in a cell the ray only clips.
  for (float t = 0; t < stop; t += (layers && t >= skip_from ? 0.25f : 0.5f)) {
    const Eigen::Vector3f q = qa + t * qd;
    const int i = int(std::floor(q.x())), j = int(std::floor(q.y())), k = int(std::floor(q.z()));
    if (i < 0 || j < 0 || k < 0 || i >= n[0] || j >= n[1] || k >= n[2]) continue;
    const size_t c = Index(i, j, k);
    if (c == last || !occ_[c]) continue;
    last = c;
    if (t < skip_from && t < end_cells) return false;
    if (t < end_cells) {
      const Eigen::Vector3f* m = MeanOf(c);
      if (m && std::abs(normal.dot(*m - b)) > plane_tol) return false;
    }
    if (layers && CrossesLayer(c, a, qd, len, b, normal)) return false;
  }
  return true;
}

}  // namespace scan2bim::stages::internal
