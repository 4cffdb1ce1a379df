// The neighbour searches of the point stages (nanoflann's kd-tree) and PCA normals.
#include "internal/point_ops.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <limits>
#include <memory>
#include <nanoflann.hpp>
#include <string>
#include <tuple>

#include "scan2bim/core/log.h"

namespace scan2bim::stages::internal {

// nanoflann's view of the distinct positions (float32, int32 indices).
struct PositionCloud {
  std::vector<Eigen::Vector3f> pts;
  size_t kdtree_get_point_count() const { return pts.size(); }
  float kdtree_get_pt(uint32_t i, size_t d) const { return pts[i][static_cast<int>(d)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

// Squared distances in double from the float coordinates, as the CGAL search
// that came before computed them (a float metric would round ties apart).
struct L2Double {
  using ElementType = float;
  using DistanceType = double;
  const PositionCloud& cloud;
  explicit L2Double(const PositionCloud& c) : cloud(c) {}
  double evalMetric(const float* q, uint32_t i, size_t) const {
    const Eigen::Vector3f& p = cloud.pts[i];
    const double dx = double(q[0]) - double(p.x()), dy = double(q[1]) - double(p.y()),
                 dz = double(q[2]) - double(p.z());
    return dx * dx + dy * dy + dz * dz;
  }
  template <typename U, typename V>
  double accum_dist(U a, V b, size_t) const {
    const double d = double(a) - double(b);
    return d * d;
  }
};

using PositionTree = nanoflann::KDTreeSingleIndexAdaptor<L2Double, PositionCloud, 3, uint32_t>;

// Leaf size of the tree: its nodes are 40 bytes; at 16 the index takes about
// 13 bytes per position (18 at 10), and searches are as fast.
constexpr size_t kLeafSize = 16;

// A nanoflann result set: the k nearest positions by (squared distance,
// index), nearest first, skipping positions with ok[index] == 0 (removed
// points). Ties are broken by index so results do not depend on the tree's
// traversal; worstDist() carries a slack so ties at the k-th distance and the
// rounding of nanoflann's incremental cell bound are still visited.
class KeptNearest {
 public:
  KeptNearest(size_t k, const std::vector<uint8_t>* ok,
              std::vector<std::pair<double, int32_t>>* best)
      : k_(k), ok_(ok), best_(best) {
    best_->clear();
  }
  bool full() const { return best_->size() == k_; }
  double worstDist() const {
    return full() ? best_->back().first * (1 + 1e-9) : std::numeric_limits<double>::infinity();
  }
  bool addPoint(double d, uint32_t i) {
    if (ok_ && !(*ok_)[i]) return true;
    const std::pair<double, int32_t> c(d, static_cast<int32_t>(i));
    if (full()) {
      if (!(c < best_->back())) return true;
      best_->pop_back();
    }
    // k is small: an insertion beats a heap.
    best_->push_back(c);
    for (size_t j = best_->size() - 1; j > 0 && c < (*best_)[j - 1]; --j)
      std::swap((*best_)[j], (*best_)[j - 1]);
    return true;
  }

 private:
  size_t k_;
  const std::vector<uint8_t>* ok_;
  std::vector<std::pair<double, int32_t>>* best_;
};

// A kd-tree split cannot separate coincident points: the tree holds each
// distinct position once and a query expands positions into points (n copies
// of one position, as a depth camera's zero points, stay one leaf entry).
struct IndexedTree {
  std::vector<int32_t> group_of;  // input point -> its position
  std::vector<int32_t> first;     // CSR: points of position g are
  std::vector<int32_t> members;   //   members[first[g] .. first[g + 1])
  PositionCloud distinct;         // the tree's positions
  std::unique_ptr<PositionTree> tree;
  explicit IndexedTree(const std::vector<Eigen::Vector3f>& points) {
    std::vector<int32_t> order(points.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int32_t>(i);
    auto key = [&](int32_t i) {
      return std::make_tuple(points[i].x(), points[i].y(), points[i].z(), i);
    };
    ParallelSort(order.begin(), order.end(), [&](int32_t a, int32_t b) { return key(a) < key(b); });
    group_of.resize(points.size());
    members.reserve(points.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
      const Eigen::Vector3f& p = points[order[k]];
      if (k == 0 || p != points[order[k - 1]]) {
        first.push_back(static_cast<int32_t>(members.size()));
        distinct.pts.push_back(p);
      }
      group_of[order[k]] = static_cast<int32_t>(distinct.pts.size() - 1);
      members.push_back(order[k]);
    }
    first.push_back(static_cast<int32_t>(members.size()));
    tree = std::make_unique<PositionTree>(3, distinct,
                                          nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize));
  }
  std::vector<uint8_t> keep;           // when not empty: the points later queries see
  std::vector<uint8_t> position_kept;  // positions with a kept point
  void Keep(const std::vector<uint8_t>& k) {
    keep = k;
    position_kept.assign(first.size() - 1, 0);
    for (size_t i = 0; i < keep.size(); ++i)
      if (keep[i]) position_kept[group_of[i]] = 1;
  }
  // The k nearest (kept) points to point i (i itself first), nearest first;
  // coincident points in input order.
  void Knn(const std::vector<Eigen::Vector3f>& points, std::size_t i, int k,
           std::vector<std::size_t>* out) const {
    thread_local std::vector<std::pair<double, int32_t>> nearest;
    out->clear();
    const std::size_t want = static_cast<std::size_t>(k);
    out->push_back(i);
    nearest.clear();
    KeptNearest found(want, keep.empty() ? nullptr : &position_kept, &nearest);
    if (want > 0) tree->findNeighbors(found, points[i].data(), nanoflann::SearchParams());
    for (const auto& h : nearest) {
      for (int32_t m = first[h.second]; m < first[h.second + 1] && out->size() < want; ++m) {
        const std::size_t j = std::size_t(members[m]);
        if (j != i && (keep.empty() || keep[j])) out->push_back(j);
      }
      if (out->size() >= want) break;
    }
  }
};

void Pca(const std::vector<Eigen::Vector3f>& points, const std::vector<std::size_t>& nb,
         Eigen::Vector3f* normal, float* curvature, double* middle_share) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (std::size_t j : nb) c += points[j].cast<double>();
  c /= static_cast<double>(nb.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t j : nb) {
    Eigen::Vector3d d = points[j].cast<double>() - c;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  double sum = es.eigenvalues().sum();
  *normal = es.eigenvectors().col(0).cast<float>();
  *curvature = sum > 0 ? static_cast<float>(es.eigenvalues()(0) / sum) : 1.f;
  *middle_share = sum > 0 ? es.eigenvalues()(1) / sum : 0.0;
}

NeighbourTable::NeighbourTable(const std::vector<Eigen::Vector3f>& points, int k)
    : points_(points), tree_(std::make_unique<IndexedTree>(points)) {
  Fill(std::max(1, k));
}

void NeighbourTable::Fill(int k) {
  k_ = k;
  const size_t n = points_.size();
  table_.assign(n * size_t(k_), -1);
  ParallelFor(n, [&](size_t b, size_t e) {
    std::vector<std::size_t> nb;
    for (size_t i = b; i < e; ++i) {
      tree_->Knn(points_, i, k_, &nb);
      for (size_t m = 0; m < nb.size(); ++m) table_[i * k_ + m] = static_cast<int32_t>(nb[m]);
    }
  });
}

NeighbourTable::~NeighbourTable() = default;

std::vector<float> NeighbourTable::MeanDistance(int k) const {
  const size_t n = points_.size();
  std::vector<float> mean(n, 0.f);
  const size_t want = std::min<size_t>(size_t(k) + 1, size_t(k_));
  ParallelFor(n, [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) {
      double sum = 0;
      int count = 0;
      for (size_t m = 0; m < want; ++m) {
        const int32_t j = table_[i * k_ + m];
        if (j < 0 || size_t(j) == i) continue;
        sum += (points_[j] - points_[i]).norm();
        ++count;
      }
      mean[i] = count ? static_cast<float>(sum / count) : 0.f;
    }
  });
  return mean;
}

std::vector<int32_t> NeighbourTable::KeptReached(const std::vector<uint8_t>& keep,
                                                 double max_dist_m) const {
  const size_t n = points_.size();
  std::vector<int32_t> root(n, -1);
  std::vector<size_t> open;
  for (size_t i = 0; i < n; ++i)
    if (!keep[i]) open.push_back(i);
  // Each pass links the points with a kept or already linked neighbour.
  for (bool changed = true; changed && !open.empty();) {
    changed = false;
    std::vector<size_t> left;
    for (size_t i : open) {
      double best_d = max_dist_m;
      for (size_t m = 0; m < size_t(k_); ++m) {
        const int32_t j = table_[i * k_ + m];
        if (j < 0 || size_t(j) == i || (!keep[size_t(j)] && root[size_t(j)] < 0)) continue;
        const double d = (points_[j] - points_[i]).norm();
        if (d > best_d) continue;
        best_d = d;
        root[i] = keep[size_t(j)] ? j : root[size_t(j)];
      }
      if (root[i] >= 0)
        changed = true;
      else
        left.push_back(i);
    }
    open.swap(left);
  }
  return root;
}

// The k nearest kept points of point i (i first), from its table row when
// that holds k of them (the kept points keep their order), else queried.
bool NeighbourTable::KeptNearest(size_t i, int k, std::vector<std::size_t>* nb) const {
  nb->clear();
  const int32_t* row = &table_[i * k_];
  const bool full_row = row[k_ - 1] >= 0;  // a shorter row holds every point
  for (int m = 0; m < k_ && nb->size() < size_t(k); ++m)
    if (row[m] >= 0 && (keep_.empty() || keep_[row[m]])) nb->push_back(size_t(row[m]));
  if (nb->size() == size_t(k) || !full_row) return false;
  tree_->Knn(points_, i, k, nb);
  return true;
}

// PCA normal of point i over its k nearest kept points, widened to 2k and 4k
// where they lie on a line (the 2k nearest are a prefix of the 4k nearest).
// Returns whether `nb` needed a query beyond the table.
bool NeighbourTable::NormalOf(size_t i, int k, std::vector<std::size_t>* nb,
                              std::vector<std::size_t>* wide, Eigen::Vector3f* normal,
                              float* curvature) const {
  bool queried = KeptNearest(i, k, nb);
  if (nb->size() < 3) return queried;
  double middle = 0;
  Pca(points_, *nb, normal, curvature, &middle);
  if (middle >= 0.02 || nb->size() < size_t(k)) return queried;  // not a line
  tree_->Knn(points_, i, 4 * k, wide);
  for (int kk = 2 * k; kk <= 4 * k; kk *= 2) {
    nb->assign(wide->begin(), wide->begin() + std::min<size_t>(kk, wide->size()));
    Pca(points_, *nb, normal, curvature, &middle);
    if (middle >= 0.02 || nb->size() < static_cast<size_t>(kk)) break;  // not a line
  }
  return true;
}

void NeighbourTable::PcaNormals(const std::vector<uint8_t>& keep, int k,
                                std::vector<Eigen::Vector3f>* normals,
                                std::vector<float>* curvature, std::vector<uint32_t>* offsets,
                                std::vector<int32_t>* neighbors) {
  const size_t n_all = points_.size();
  std::vector<int32_t> kept, remap(n_all, -1);  // kept -> point, point -> kept
  for (size_t i = 0; i < n_all; ++i)
    if (keep.empty() || keep[i]) {
      remap[i] = static_cast<int32_t>(kept.size());
      kept.push_back(static_cast<int32_t>(i));
    }
  if (k > k_) Fill(k);  // (not from preprocess: there k + 1 <= the table's k)
  if (kept.size() < n_all) {
    keep_ = keep;
    tree_->Keep(keep);
  }
  const size_t n = kept.size();
  normals->assign(n, Eigen::Vector3f::UnitZ());
  curvature->assign(n, 1.f);
  if (n < 3) {
    if (offsets) offsets->assign(n + 1, 0);
    if (neighbors) neighbors->clear();
    return;
  }
  // Normals and list sizes on all cores; then the lists in one array (no
  // list per point), querying again the few that needed the tree.
  std::vector<uint32_t> size(offsets ? n : 0);
  std::vector<uint8_t> queried(offsets ? n : 0, 0);
  ParallelFor(n, [&](size_t b, size_t e) {
    std::vector<std::size_t> nb, wide;
    for (size_t j = b; j < e; ++j) {
      const bool q = NormalOf(size_t(kept[j]), k, &nb, &wide, &(*normals)[j], &(*curvature)[j]);
      if (!offsets) continue;
      size[j] = static_cast<uint32_t>(nb.size());
      queried[j] = q;
    }
  });
  if (!offsets) return;
  LogVerbose("normals: " + std::to_string(std::count(queried.begin(), queried.end(), 1)) + " of " +
             std::to_string(n) + " neighbourhoods widened or queried again");
  ListsInPlace(kept, remap, k, size, queried, offsets, neighbors);
}

// The rows become the CSR lists in place (the table and a copy of it were
// the preprocess stage's peak): forward, each kept point's list moves to
// slot j * k (never past its own row, never onto a later one); the lists
// that needed the tree are recomputed on the way (their rows are intact
// then) and kept aside; backward, every list moves to its offset.
void NeighbourTable::ListsInPlace(const std::vector<int32_t>& kept,
                                  const std::vector<int32_t>& remap, int k,
                                  const std::vector<uint32_t>& size,
                                  const std::vector<uint8_t>& queried,
                                  std::vector<uint32_t>* offsets, std::vector<int32_t>* neighbors) {
  const size_t n = kept.size(), kk = size_t(k);
  std::vector<std::pair<size_t, std::vector<int32_t>>> aside;
  std::vector<std::size_t> nb, wide;
  Eigen::Vector3f normal;
  float c;
  for (size_t j = 0; j < n; ++j) {
    if (queried[j]) {
      NormalOf(size_t(kept[j]), k, &nb, &wide, &normal, &c);
      aside.emplace_back(j, std::vector<int32_t>());
      for (std::size_t i : nb) aside.back().second.push_back(remap[i]);
      continue;
    }
    KeptNearest(size_t(kept[j]), k, &nb);
    int32_t* out = table_.data() + j * kk;
    for (std::size_t i : nb) *out++ = remap[i];
  }
  offsets->assign(n + 1, 0);
  bool in_place = true;  // every list starts at or after its slot
  for (size_t j = 0; j < n; ++j) {
    in_place = in_place && (*offsets)[j] >= j * kk;
    (*offsets)[j + 1] = (*offsets)[j] + size[j];
  }
  const size_t total = offsets->back();
  std::vector<int32_t> fresh;
  if (!in_place) fresh.resize(total);
  if (in_place && total > table_.size()) table_.resize(total);  // many lines, few outliers
  int32_t* dst = in_place ? table_.data() : fresh.data();
  size_t a = aside.size();
  for (size_t j = n; j-- > 0;) {
    if (a > 0 && aside[a - 1].first == j) {
      const std::vector<int32_t>& l = aside[--a].second;
      std::copy(l.begin(), l.end(), dst + (*offsets)[j]);
    } else {
      const int32_t* src = table_.data() + j * kk;
      std::copy_backward(src, src + size[j], dst + (*offsets)[j] + size[j]);
    }
  }
  if (in_place) {
    table_.resize(total);
    neighbors->swap(table_);
  } else {
    neighbors->swap(fresh);
  }
  std::vector<int32_t>().swap(table_);
}

void PcaNormals(const std::vector<Eigen::Vector3f>& points, int k,
                std::vector<Eigen::Vector3f>* normals, std::vector<float>* curvature,
                std::vector<uint32_t>* offsets, std::vector<int32_t>* neighbors) {
  if (points.size() < 3) {
    normals->assign(points.size(), Eigen::Vector3f::UnitZ());
    curvature->assign(points.size(), 1.f);
    if (offsets) offsets->assign(points.size() + 1, 0);
    return;
  }
  NeighbourTable(points, k).PcaNormals({}, k, normals, curvature, offsets, neighbors);
}

namespace {

double MedianSpacingOn(const IndexedTree& tree, const std::vector<Eigen::Vector3f>& points,
                       size_t sample) {
  size_t stride = std::max<size_t>(1, points.size() / std::max<size_t>(1, sample));
  std::vector<double> d;
  std::vector<std::size_t> nb;
  for (size_t i = 0; i < points.size(); i += stride) {
    // Duplicated points (common in merged scans) are not the spacing.
    tree.Knn(points, i, 8, &nb);
    for (std::size_t j : nb) {
      double dist = (points[j] - points[i]).norm();
      if (dist > 1e-9) {
        d.push_back(dist);
        break;
      }
    }
  }
  if (d.empty()) return 0.0;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

}  // namespace

double MedianSpacing(const std::vector<Eigen::Vector3f>& points, size_t sample) {
  if (points.size() < 2) return 0.0;
  return MedianSpacingOn(IndexedTree(points), points, sample);
}

double NeighbourTable::MedianSpacing(size_t sample) const {
  if (points_.size() < 2) return 0.0;
  return MedianSpacingOn(*tree_, points_, sample);
}

}  // namespace scan2bim::stages::internal
