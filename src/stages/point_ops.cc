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
using Tree = Search::Tree;

// CGAL's sliding-midpoint split cannot separate coincident points: n copies of
// one position build a tree n levels deep (a stack overflow for a cloud whose
// points are all the same, or for the zero points of a depth camera). The tree
// holds each distinct position once; a query expands positions into points.
struct IndexedTree {
  std::vector<Point3> pts;            // distinct positions
  std::vector<std::size_t> group_of;  // input point -> its position
  std::vector<std::size_t> first;     // CSR: points of position g are
  std::vector<std::size_t> members;   //   members[first[g] .. first[g + 1])
  IndexMap map;
  std::unique_ptr<Tree> tree;
  explicit IndexedTree(const std::vector<Eigen::Vector3f>& points) {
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
    tree = std::make_unique<Tree>(idx.begin(), idx.end(), Tree::Splitter(), Traits(map));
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

}  // namespace

std::vector<float> MeanNeighborDistance(const std::vector<Eigen::Vector3f>& points, int k) {
  std::vector<float> mean(points.size(), 0.f);
  if (points.size() < 2) return mean;
  IndexedTree tree(points);
  ParallelFor(points.size(), [&](size_t b, size_t e) {
    std::vector<std::size_t> nb;
    for (size_t i = b; i < e; ++i) {
      tree.Knn(i, k + 1, &nb);
      double sum = 0;
      int n = 0;
      for (std::size_t j : nb) {
        if (j == i) continue;
        sum += (points[j] - points[i]).norm();
        ++n;
      }
      mean[i] = n ? static_cast<float>(sum / n) : 0.f;
    }
  });
  return mean;
}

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

void PcaNormals(const std::vector<Eigen::Vector3f>& points, int k,
                std::vector<Eigen::Vector3f>* normals, std::vector<float>* curvature,
                std::vector<uint32_t>* offsets, std::vector<int32_t>* neighbors) {
  const size_t n = points.size();
  normals->assign(n, Eigen::Vector3f::UnitZ());
  curvature->assign(n, 1.f);
  std::vector<std::vector<int32_t>> lists(offsets ? n : 0);
  if (n >= 3) {
    IndexedTree tree(points);
    ParallelFor(n, [&](size_t b, size_t e) {
      std::vector<std::size_t> nb;
      for (size_t i = b; i < e; ++i) {
        double middle = 0;
        for (int kk = k; kk <= 4 * k; kk *= 2) {
          tree.Knn(i, kk, &nb);
          if (nb.size() < 3) break;
          Pca(points, nb, &(*normals)[i], &(*curvature)[i], &middle);
          if (middle >= 0.02 || nb.size() < static_cast<size_t>(kk)) break;  // not a line
        }
        if (offsets) lists[i].assign(nb.begin(), nb.end());
      }
    });
  }
  if (!offsets) return;
  offsets->assign(n + 1, 0);
  for (size_t i = 0; i < n; ++i) (*offsets)[i + 1] = (*offsets)[i] + lists[i].size();
  neighbors->resize(offsets->back());
  for (size_t i = 0; i < n; ++i)
    std::copy(lists[i].begin(), lists[i].end(), neighbors->begin() + (*offsets)[i]);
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

double MedianSpacing(const std::vector<Eigen::Vector3f>& points, size_t sample) {
  if (points.size() < 2) return 0.0;
  IndexedTree tree(points);
  size_t stride = std::max<size_t>(1, points.size() / std::max<size_t>(1, sample));
  std::vector<double> d;
  std::vector<std::size_t> nb;
  for (size_t i = 0; i < points.size(); i += stride) {
    // Duplicated points (common in merged scans) are not the spacing.
    tree.Knn(i, 8, &nb);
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
