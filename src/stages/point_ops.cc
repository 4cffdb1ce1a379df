// The CGAL kd-tree translation unit of the point stages.
#include "internal/point_ops.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/mst_orient_normals.h>
#include <CGAL/property_map.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <memory>
#include <mutex>
#include <tuple>

namespace scan2bim::internal {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using Vector3 = Kernel::Vector_3;
// Tree over indices, so neighbours come back as indices into the input.
using IndexMap = CGAL::Pointer_property_map<Point3>::type;
using Traits = CGAL::Search_traits_adapter<std::size_t, IndexMap, CGAL::Search_traits_3<Kernel>>;
using Search = CGAL::Orthogonal_k_neighbor_search<Traits>;
using KdTree = Search::Tree;

}  // namespace

// CGAL's sliding-midpoint split cannot separate coincident points: n copies of
// one position build a tree n levels deep (a stack overflow for a cloud whose
// points are all the same, or for the zero points of a depth camera). The tree
// holds each distinct position once; a query expands positions into points.
struct NeighborIndex::Tree {
  std::vector<Point3> pts;            // distinct positions
  std::vector<std::size_t> group_of;  // input point -> its position
  std::vector<std::size_t> first;     // CSR: points of position g are
  std::vector<std::size_t> members;   //   members[first[g] .. first[g + 1])
  IndexMap map;
  std::unique_ptr<KdTree> tree;
  explicit Tree(const std::vector<Eigen::Vector3f>& points) {
    std::vector<std::size_t> order(points.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    auto key = [&](std::size_t i) {
      return std::make_tuple(points[i].x(), points[i].y(), points[i].z(), i);
    };
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
    group_of.resize(points.size());
    members.reserve(points.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
      const Eigen::Vector3f& p = points[order[k]];
      if (k == 0 || p != points[order[k - 1]]) {
        first.push_back(members.size());
        pts.emplace_back(p.x(), p.y(), p.z());
      }
      group_of[order[k]] = pts.size() - 1;
      members.push_back(order[k]);
    }
    first.push_back(members.size());
    std::vector<std::size_t> idx(pts.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    map = CGAL::make_property_map(pts);
    tree = std::make_unique<KdTree>(idx.begin(), idx.end(), KdTree::Splitter(), Traits(map));
    tree->build();
  }
  // The k nearest points to point i (i itself first), nearest first;
  // coincident points in input order.
  void Knn(std::size_t i, int k, std::vector<std::size_t>* out) const {
    out->clear();
    const std::size_t want = static_cast<std::size_t>(k);
    out->push_back(i);
    Search search(*tree, pts[group_of[i]], static_cast<unsigned>(k), 0, true,
                  Search::Distance(map));
    for (const auto& it : search) {
      for (std::size_t m = first[it.first]; m < first[it.first + 1] && out->size() < want; ++m)
        if (members[m] != i) out->push_back(members[m]);
      if (out->size() >= want) break;
    }
  }
};

NeighborIndex::NeighborIndex(const std::vector<Eigen::Vector3f>& points)
    : tree_(std::make_unique<Tree>(points)) {}
NeighborIndex::~NeighborIndex() = default;
size_t NeighborIndex::size() const { return tree_->group_of.size(); }
void NeighborIndex::Knn(size_t i, int k, std::vector<size_t>* out) const {
  if (!tree_->pts.empty())
    tree_->Knn(i, k, out);
  else
    out->clear();
}

std::vector<int32_t> KnnTable(const NeighborIndex& index, int k) {
  const size_t n = index.size();
  std::vector<int32_t> table(n * static_cast<size_t>(k), -1);
  ParallelFor(n, [&](size_t b, size_t e) {
    std::vector<std::size_t> nb;
    for (size_t i = b; i < e; ++i) {
      index.Knn(i, k, &nb);
      std::copy(nb.begin(), nb.end(), table.begin() + i * k);
    }
  });
  return table;
}

namespace {

// PCA of a neighbourhood: normal, surface variation and line-likeness.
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

// Extra neighbours a kept-subset query asks for beyond k, so that a few
// filtered-out points in the neighbourhood need no second query.
constexpr int kKeptSlack = 4;

// The kk nearest kept points to kept point m (m first), as KeptSubset says.
void KeptKnn(const KeptSubset& s, const std::vector<int32_t>& remap, size_t m, int kk,
             std::vector<std::size_t>* nb, std::vector<std::size_t>* raw) {
  const std::size_t want = static_cast<std::size_t>(kk);
  const std::size_t i = static_cast<std::size_t>((*s.kept)[m]);
  nb->clear();
  if (s.table && !s.table->empty()) {
    const int32_t* row = s.table->data() + i * s.table_k;
    bool whole_cloud = false;  // a short row holds every point
    for (int c = 0; c < s.table_k && nb->size() < want; ++c) {
      if (row[c] < 0) {
        whole_cloud = true;
        break;
      }
      if (remap[row[c]] >= 0) nb->push_back(static_cast<std::size_t>(remap[row[c]]));
    }
    if (nb->size() >= want || whole_cloud) return;
  }
  for (int q = kk + kKeptSlack;; q *= 2) {
    s.index->Knn(i, q, raw);
    nb->clear();
    for (std::size_t j = 0; j < raw->size() && nb->size() < want; ++j)
      if (remap[(*raw)[j]] >= 0) nb->push_back(static_cast<std::size_t>(remap[(*raw)[j]]));
    if (nb->size() >= want || raw->size() < static_cast<std::size_t>(q)) return;
  }
}

// PcaNormals with neighbourhoods from query(i, kk, &nb, &scratch). The
// neighbour lists are gathered per chunk (no per-point vectors) and joined in
// point order.
template <class Query>
void PcaNormalsWith(const std::vector<Eigen::Vector3f>& points, int k, const Query& query,
                    std::vector<Eigen::Vector3f>* normals, std::vector<float>* curvature,
                    std::vector<uint32_t>* offsets, std::vector<int32_t>* neighbors) {
  const size_t n = points.size();
  normals->assign(n, Eigen::Vector3f::UnitZ());
  curvature->assign(n, 1.f);
  if (offsets) offsets->assign(n + 1, 0);
  std::mutex mutex;
  std::vector<std::pair<size_t, std::vector<int32_t>>> parts;  // chunk begin, its lists
  if (n >= 3) {
    ParallelFor(n, [&](size_t b, size_t e) {
      std::vector<std::size_t> nb, scratch;
      std::vector<int32_t> part;
      for (size_t i = b; i < e; ++i) {
        double middle = 0;
        for (int kk = k; kk <= 4 * k; kk *= 2) {
          query(i, kk, &nb, &scratch);
          if (nb.size() < 3) break;
          Pca(points, nb, &(*normals)[i], &(*curvature)[i], &middle);
          if (middle >= 0.02 || nb.size() < static_cast<size_t>(kk)) break;  // not a line
        }
        if (!offsets) continue;
        (*offsets)[i + 1] = static_cast<uint32_t>(nb.size());
        part.insert(part.end(), nb.begin(), nb.end());
      }
      std::lock_guard<std::mutex> lock(mutex);
      parts.emplace_back(b, std::move(part));
    });
  }
  if (!offsets) return;
  for (size_t i = 0; i < n; ++i) (*offsets)[i + 1] += (*offsets)[i];
  neighbors->resize(offsets->back());
  for (auto& [b, part] : parts) {
    std::copy(part.begin(), part.end(), neighbors->begin() + (*offsets)[b]);
    std::vector<int32_t>().swap(part);
  }
}

}  // namespace

void PcaNormals(const std::vector<Eigen::Vector3f>& points, int k,
                std::vector<Eigen::Vector3f>* normals, std::vector<float>* curvature,
                std::vector<uint32_t>* offsets, std::vector<int32_t>* neighbors) {
  if (points.size() < 3) {
    PcaNormalsWith(
        points, k, [](size_t, int, auto*, auto*) {}, normals, curvature, offsets, neighbors);
    return;
  }
  PcaNormals(NeighborIndex(points), points, k, normals, curvature, offsets, neighbors);
}

void PcaNormals(const NeighborIndex& index, const std::vector<Eigen::Vector3f>& points, int k,
                std::vector<Eigen::Vector3f>* normals, std::vector<float>* curvature,
                std::vector<uint32_t>* offsets, std::vector<int32_t>* neighbors) {
  auto query = [&](size_t i, int kk, std::vector<std::size_t>* nb, std::vector<std::size_t>*) {
    index.Knn(i, kk, nb);
  };
  PcaNormalsWith(points, k, query, normals, curvature, offsets, neighbors);
}

void PcaNormals(const KeptSubset& subset, const std::vector<Eigen::Vector3f>& points, int k,
                std::vector<Eigen::Vector3f>* normals, std::vector<float>* curvature,
                std::vector<uint32_t>* offsets, std::vector<int32_t>* neighbors) {
  std::vector<int32_t> remap(subset.index->size(), -1);
  for (size_t m = 0; m < subset.kept->size(); ++m) remap[(*subset.kept)[m]] = int32_t(m);
  auto query = [&](size_t m, int kk, std::vector<std::size_t>* nb, std::vector<std::size_t>* raw) {
    KeptKnn(subset, remap, m, kk, nb, raw);
  };
  PcaNormalsWith(points, k, query, normals, curvature, offsets, neighbors);
}

bool OrientNormalsMst(const std::vector<Eigen::Vector3f>& points, int k,
                      std::vector<Eigen::Vector3f>* normals) {
  // mst_orient_normals reorders its input: carry the original index along.
  using Item = std::tuple<Point3, Vector3, std::size_t>;
  std::vector<Item> items(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    const auto& n = (*normals)[i];
    items[i] = Item(Point3(p.x(), p.y(), p.z()), Vector3(n.x(), n.y(), n.z()), i);
  }
  auto unoriented = CGAL::mst_orient_normals(
      items, static_cast<unsigned>(k),
      CGAL::parameters::point_map(CGAL::Nth_of_tuple_property_map<0, Item>())
          .normal_map(CGAL::Nth_of_tuple_property_map<1, Item>()));
  for (const Item& it : items) {
    const Vector3& n = std::get<1>(it);
    (*normals)[std::get<2>(it)] = Eigen::Vector3f(n.x(), n.y(), n.z());
  }
  return unoriented == items.end();
}

double MedianSpacing(const NeighborIndex& index, const std::vector<Eigen::Vector3f>& points,
                     size_t sample) {
  if (points.size() < 2) return 0.0;
  size_t stride = std::max<size_t>(1, points.size() / std::max<size_t>(1, sample));
  std::vector<double> d;
  std::vector<std::size_t> nb;
  for (size_t i = 0; i < points.size(); i += stride) {
    // Duplicated points (common in merged scans) are not the spacing.
    index.Knn(i, 8, &nb);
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

}  // namespace scan2bim::internal
