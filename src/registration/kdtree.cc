#include "internal/kdtree.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace scan2bim::registration::internal {
namespace {
constexpr int kLeafSize = 10;
}

KdTree::KdTree(const std::vector<Eigen::Vector3f>& points) : pts_(points) {
  index_.resize(points.size());
  for (size_t i = 0; i < index_.size(); ++i) index_[i] = static_cast<int>(i);
  nodes_.reserve(2 * points.size() / kLeafSize + 2);
  if (!points.empty()) Build(0, static_cast<int>(points.size()), 0);
}

int KdTree::Build(int begin, int end, int depth) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back(Node{begin, end});
  if (end - begin <= kLeafSize) return id;
  // Split the widest axis at the median.
  Eigen::Vector3f lo = pts_[index_[begin]], hi = lo;
  for (int i = begin; i < end; ++i) {
    lo = lo.cwiseMin(pts_[index_[i]]);
    hi = hi.cwiseMax(pts_[index_[i]]);
  }
  int axis;
  (hi - lo).maxCoeff(&axis);
  const int mid = (begin + end) / 2;
  std::nth_element(index_.begin() + begin, index_.begin() + mid, index_.begin() + end,
                   [&](int a, int b) { return pts_[a][axis] < pts_[b][axis]; });
  const float split = pts_[index_[mid]][axis];
  const int left = Build(begin, mid, depth + 1);
  const int right = Build(mid, end, depth + 1);
  nodes_[id].axis = axis;
  nodes_[id].split = split;
  nodes_[id].left = left;
  nodes_[id].right = right;
  return id;
}

int KdTree::Nearest(const Eigen::Vector3f& q, float max_dist, float* dist2) const {
  int best = -1;
  float best_d2 = max_dist * max_dist;
  if (nodes_.empty()) return -1;
  int stack[128];
  float stack_d[128];
  int sp = 0;
  stack[sp] = 0;
  stack_d[sp++] = 0.f;
  while (sp > 0) {
    --sp;
    if (stack_d[sp] > best_d2) continue;
    const Node& n = nodes_[stack[sp]];
    if (n.axis < 0) {
      for (int i = n.begin; i < n.end; ++i) {
        const float d2 = (pts_[index_[i]] - q).squaredNorm();
        if (d2 <= best_d2) {
          best_d2 = d2;
          best = index_[i];
        }
      }
      continue;
    }
    const float diff = q[n.axis] - n.split;
    const int near = diff < 0 ? n.left : n.right, far = diff < 0 ? n.right : n.left;
    stack[sp] = far;  // far side first so the near side is popped next
    stack_d[sp++] = diff * diff;
    stack[sp] = near;
    stack_d[sp++] = 0.f;
  }
  if (dist2) *dist2 = best_d2;
  return best;
}

void KdTree::KNearest(const Eigen::Vector3f& q, int k, std::vector<int>* out) const {
  std::vector<std::pair<float, int>> heap;  // max-heap on distance
  heap.reserve(k + 1);
  out->clear();
  if (nodes_.empty() || k <= 0) return;
  auto worst = [&]() { return static_cast<int>(heap.size()) < k ? 3.4e38f : heap.front().first; };
  int stack[128];
  float stack_d[128];
  int sp = 0;
  stack[sp] = 0;
  stack_d[sp++] = 0.f;
  while (sp > 0) {
    --sp;
    if (stack_d[sp] > worst()) continue;
    const Node& n = nodes_[stack[sp]];
    if (n.axis < 0) {
      for (int i = n.begin; i < n.end; ++i) {
        const float d2 = (pts_[index_[i]] - q).squaredNorm();
        if (d2 < worst()) {
          heap.emplace_back(d2, index_[i]);
          std::push_heap(heap.begin(), heap.end());
          if (static_cast<int>(heap.size()) > k) {
            std::pop_heap(heap.begin(), heap.end());
            heap.pop_back();
          }
        }
      }
      continue;
    }
    const float diff = q[n.axis] - n.split;
    const int near = diff < 0 ? n.left : n.right, far = diff < 0 ? n.right : n.left;
    stack[sp] = far;
    stack_d[sp++] = diff * diff;
    stack[sp] = near;
    stack_d[sp++] = 0.f;
  }
  std::sort_heap(heap.begin(), heap.end());
  for (const auto& h : heap) out->push_back(h.second);
}

std::vector<Eigen::Vector3f> VoxelDownsample(const std::vector<Eigen::Vector3f>& points,
                                             double voxel_m) {
  if (voxel_m <= 0) return points;
  std::unordered_map<uint64_t, int> cell;
  std::vector<Eigen::Vector3d> sum;
  std::vector<int> count;
  cell.reserve(points.size() / 4 + 16);
  for (const auto& p : points) {
    const uint64_t ix = static_cast<uint64_t>(std::floor(p.x() / voxel_m) + (1 << 20));
    const uint64_t iy = static_cast<uint64_t>(std::floor(p.y() / voxel_m) + (1 << 20));
    const uint64_t iz = static_cast<uint64_t>(std::floor(p.z() / voxel_m) + (1 << 20));
    const uint64_t key = (ix << 42) | (iy << 21) | iz;
    auto [it, fresh] = cell.emplace(key, static_cast<int>(sum.size()));
    if (fresh) {
      sum.push_back(Eigen::Vector3d::Zero());
      count.push_back(0);
    }
    sum[it->second] += p.cast<double>();
    ++count[it->second];
  }
  std::vector<Eigen::Vector3f> out(sum.size());
  for (size_t i = 0; i < sum.size(); ++i) out[i] = (sum[i] / count[i]).cast<float>();
  return out;
}

std::vector<Eigen::Vector3f> EstimateNormals(const std::vector<Eigen::Vector3f>& points,
                                             const KdTree& tree, int k) {
  std::vector<Eigen::Vector3f> normals(points.size(), Eigen::Vector3f::UnitZ());
  std::vector<int> nb;
  for (size_t i = 0; i < points.size(); ++i) {
    tree.KNearest(points[i], k, &nb);
    if (nb.size() < 3) continue;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int j : nb) c += points[j].cast<double>();
    c /= nb.size();
    Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
    for (int j : nb) {
      const Eigen::Vector3d d = points[j].cast<double>() - c;
      m += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(m);
    normals[i] = es.eigenvectors().col(0).cast<float>();
  }
  return normals;
}

}  // namespace scan2bim::registration::internal
