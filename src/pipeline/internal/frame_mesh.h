// Internal: meshes of a refined opening in its local frame (s along the wall,
// z up, q into the room) and cloud-to-mesh distances.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "scan2bim/core/mesh.h"

namespace scan2bim::pipeline::internal {

struct LocalFrame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d u = Eigen::Vector3d::UnitX();  // along the wall; u x z = n
  Eigen::Vector3d n = Eigen::Vector3d::UnitY();  // wall normal, into the room
  Eigen::Vector3d ToWorld(double s, double z, double q) const {
    return origin + s * u + z * Eigen::Vector3d::UnitZ() + q * n;
  }
  Eigen::Vector3d ToLocal(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - origin;
    return {u.dot(d), d.z(), n.dot(d)};
  }
};

struct Rect {  // [s0, s1] x [z0, z1] in the wall plane
  double s0 = 0, s1 = 0, z0 = 0, z1 = 0;
};

// A closed rectangular ring (outer minus inner, inner strictly inside) from q0
// to q1 (q0 < q1): 16 shared vertices, 32 outward triangles.
TriMesh RingMesh(const LocalFrame& f, const Rect& outer, const Rect& inner, double q0, double q1);

// A closed box [s0, s1] x [z0, z1] x [q0, q1].
TriMesh LocalBoxMesh(const LocalFrame& f, const Rect& r, double q0, double q1);

// One quad of the plane axis = offset (0: s, 1: z, 2: q) over [a0, a1] x [b0, b1]
// of the two other axes (in order), facing `sign` along the axis.
TriMesh LocalQuad(const LocalFrame& f, int axis, int sign, double offset, double a0, double a1,
                  double b0, double b1);

struct MeshDistance {
  double mean_m = 0, rms_m = 0;  // signed (outside the surface positive), inliers only
  size_t points = 0, outliers = 0;
};

// Distances of points to the nearest triangle; points beyond max_m are outliers.
MeshDistance CloudToMesh(const std::vector<Eigen::Vector3d>& points, const TriMesh& mesh,
                         double max_m);

}  // namespace scan2bim::pipeline::internal
