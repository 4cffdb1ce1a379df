// The only CGAL translation unit of the simulator: an AABB tree of triangles
// answering first-hit ray queries.
#include "internal/raycast.h"

#include <Eigen/Geometry>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace scan2bim::sim::internal {
namespace {

using SimK = CGAL::Exact_predicates_inexact_constructions_kernel;
using SimTriangle = SimK::Triangle_3;
using SimIterator = std::vector<SimTriangle>::const_iterator;
using SimPrimitive = CGAL::AABB_triangle_primitive<SimK, SimIterator>;
using SimTraits = CGAL::AABB_traits<SimK, SimPrimitive>;
using SimTree = CGAL::AABB_tree<SimTraits>;

SimK::Point_3 ToPoint(const Eigen::Vector3d& p) { return SimK::Point_3(p.x(), p.y(), p.z()); }

// Precomputed triangle for the double-precision Moller-Trumbore test.
struct FastTriangle {
  Eigen::Vector3d a, e1, e2;
};

bool RayTriangle(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const FastTriangle& tri,
                 double* t) {
  const Eigen::Vector3d p = d.cross(tri.e2);
  const double det = tri.e1.dot(p);
  if (std::abs(det) < 1e-14) return false;  // parallel to the triangle
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = o - tri.a;
  const double u = s.dot(p) * inv;
  if (u < -1e-9 || u > 1 + 1e-9) return false;
  const Eigen::Vector3d q = s.cross(tri.e1);
  const double v = d.dot(q) * inv;
  if (v < -1e-9 || u + v > 1 + 1e-9) return false;
  *t = tri.e2.dot(q) * inv;
  return true;
}

struct RayQuery {
  Eigen::Vector3d o, d, inv_d;
};

// Closest-first traversal of CGAL's AABB tree with double-precision slab and
// triangle tests, pruning boxes beyond the best hit so far.
class FirstHitTraits {
 public:
  using Priority = double;
  FirstHitTraits(const std::vector<FastTriangle>& tris, SimIterator begin, double max_t)
      : tris_(tris), begin_(begin), best_t_(max_t) {}

  bool go_further() const { return true; }

  void intersection(const RayQuery& q, const SimPrimitive& primitive) {
    const size_t index = static_cast<size_t>(primitive.id() - begin_);
    double t;
    if (RayTriangle(q.o, q.d, tris_[index], &t) && t > 1e-9 && t < best_t_) {
      best_t_ = t;
      best_ = static_cast<int32_t>(index);
    }
  }

  template <class Node>
  bool do_intersect(const RayQuery& q, const Node& node) const {
    double tmin;
    return Slab(q, node.bbox(), &tmin);
  }

  template <class Node>
  std::pair<bool, Priority> do_intersect_with_priority(const RayQuery& q, const Node& node) const {
    double tmin;
    bool hit = Slab(q, node.bbox(), &tmin);
    return {hit, -tmin};  // nearer boxes first
  }

  int32_t best() const { return best_; }
  double best_t() const { return best_t_; }

 private:
  bool Slab(const RayQuery& q, const CGAL::Bbox_3& b, double* tmin_out) const {
    double tmin = 0.0, tmax = best_t_;
    for (int k = 0; k < 3; ++k) {
      if (q.d[k] == 0.0) {
        if (q.o[k] < b.min(k) || q.o[k] > b.max(k)) return false;
        continue;
      }
      double t0 = (b.min(k) - q.o[k]) * q.inv_d[k];
      double t1 = (b.max(k) - q.o[k]) * q.inv_d[k];
      if (t0 > t1) std::swap(t0, t1);
      if (t0 > tmin) tmin = t0;
      if (t1 < tmax) tmax = t1;
      // Slack so that flat boxes (a wall's bounding box) are not missed.
      if (tmin > tmax + 1e-9) return false;
    }
    *tmin_out = tmin;
    return true;
  }

  const std::vector<FastTriangle>& tris_;
  SimIterator begin_;
  double best_t_;
  int32_t best_ = -1;
};

}  // namespace

struct RayCaster::Impl {
  std::vector<FastTriangle> fast;
  std::vector<SimTriangle> triangles;
  SimTree tree;
};

RayCaster::RayCaster(const std::vector<LabelledTriangle>& triangles) : impl_(new Impl) {
  impl_->triangles.reserve(triangles.size());
  for (const LabelledTriangle& t : triangles) {
    impl_->triangles.emplace_back(ToPoint(t.a), ToPoint(t.b), ToPoint(t.c));
    impl_->fast.push_back({t.a, t.b - t.a, t.c - t.a});
  }
  // The mesh builder never emits degenerate triangles.
  impl_->tree.insert(impl_->triangles.cbegin(), impl_->triangles.cend());
  impl_->tree.build();
}

RayCaster::~RayCaster() = default;

bool RayCaster::Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double max_t,
                     RayHit* hit) const {
  if (impl_->triangles.size() < 2) return CastReference(origin, dir, max_t, hit);
  RayQuery q{origin, dir, dir.cwiseInverse()};
  FirstHitTraits traits(impl_->fast, impl_->triangles.cbegin(), max_t);
  impl_->tree.traversal_with_priority(q, traits);
  if (traits.best() < 0) return false;
  hit->t = traits.best_t();
  hit->triangle = traits.best();
  return true;
}

bool RayCaster::CastReference(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                              double max_t, RayHit* hit) const {
  if (impl_->triangles.empty()) return false;
  const SimK::Ray_3 ray(ToPoint(origin), SimK::Vector_3(dir.x(), dir.y(), dir.z()));
  auto result = impl_->tree.first_intersected_primitive(ray);
  if (!result) return false;
  const int32_t index = static_cast<int32_t>(*result - impl_->triangles.cbegin());
  double t = 0.0;
  const FastTriangle& f = impl_->fast[index];
  // Distance to the triangle's plane along the ray.
  const Eigen::Vector3d n = f.e1.cross(f.e2);
  const double den = n.dot(dir);
  if (std::abs(den) < 1e-300) return false;
  t = n.dot(f.a - origin) / den;
  if (t < 0.0 || t > max_t) return false;
  hit->t = t;
  hit->triangle = index;
  return true;
}

}  // namespace scan2bim::sim::internal
