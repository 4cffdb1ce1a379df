// Internal: batch ray casting against labelled triangles (CGAL AABB tree
// behind plain types; CGAL lives only in raycast.cc).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

namespace scan2bim::sim::internal {

struct LabelledTriangle {
  Eigen::Vector3d a, b, c;
  int32_t cls = 0;       // PointClass
  int32_t element = -1;  // index into truth["elements"], -1 for none
  int32_t room = -1;     // room index, -1 outside
};

struct RayHit {
  double t = 0.0;  // distance along the unit direction
  int32_t triangle = -1;
};

class RayCaster {
 public:
  explicit RayCaster(const std::vector<LabelledTriangle>& triangles);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  // First hit of the ray origin + t * dir (dir unit length) with t <= max_t.
  // Thread-safe (const queries on a built tree).
  bool Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double max_t,
            RayHit* hit) const;
  // The same query answered by CGAL's own first_intersected_primitive (exact
  // predicates; slower). For tests.
  bool CastReference(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double max_t,
                     RayHit* hit) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace scan2bim::sim::internal
