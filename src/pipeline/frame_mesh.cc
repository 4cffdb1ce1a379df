#include "internal/frame_mesh.h"

#include <algorithm>
#include <cmath>

#include "scan2bim/core/math.h"

namespace scan2bim::pipeline::internal {
namespace {

using Eigen::Vector3d;

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5).
Vector3d ClosestOnTriangle(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                           const Vector3d& c) {
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace

TriMesh RingMesh(const LocalFrame& f, const Rect& o, const Rect& in, double q0, double q1) {
  TriMesh m;
  const double os[4] = {o.s0, o.s1, o.s1, o.s0}, oz[4] = {o.z0, o.z0, o.z1, o.z1};
  const double is[4] = {in.s0, in.s1, in.s1, in.s0}, iz[4] = {in.z0, in.z0, in.z1, in.z1};
  // Vertex ids: outer back 0-3, outer front 4-7, inner back 8-11, inner front 12-15.
  for (double q : {q0, q1})
    for (int k = 0; k < 4; ++k) m.vertices.push_back(f.ToWorld(os[k], oz[k], q));
  for (double q : {q0, q1})
    for (int k = 0; k < 4; ++k) m.vertices.push_back(f.ToWorld(is[k], iz[k], q));
  auto quad = [&](int a, int b, int c, int d) {
    m.triangles.emplace_back(a, b, c);
    m.triangles.emplace_back(a, c, d);
  };
  for (int k = 0; k < 4; ++k) {
    const int k1 = (k + 1) % 4;
    quad(4 + k, 4 + k1, 12 + k1, 12 + k);  // front face (+n)
    quad(0 + k, 8 + k, 8 + k1, 0 + k1);    // back face (-n)
    quad(0 + k, 0 + k1, 4 + k1, 4 + k);    // outer side
    quad(12 + k, 12 + k1, 8 + k1, 8 + k);  // inner side (towards the hole)
  }
  return m;
}

TriMesh LocalBoxMesh(const LocalFrame& f, const Rect& r, double q0, double q1) {
  return BoxMesh(f.ToWorld(r.s0, r.z0, q0), f.u, Vector3d::UnitZ(), f.n,
                 Vector3d(r.s1 - r.s0, r.z1 - r.z0, q1 - q0));
}

TriMesh LocalQuad(const LocalFrame& f, int axis, int sign, double offset, double a0, double a1,
                  double b0, double b1) {
  const int ia = (axis + 1) % 3, ib = (axis + 2) % 3;  // cyclic: e_ia x e_ib = e_axis
  auto P = [&](double a, double b) {
    double c[3];
    c[axis] = offset;
    c[ia] = a;
    c[ib] = b;
    return f.ToWorld(c[0], c[1], c[2]);
  };
  TriMesh m;
  m.vertices = {P(a0, b0), P(a1, b0), P(a1, b1), P(a0, b1)};
  if (sign > 0)
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
  else
    m.triangles = {{0, 2, 1}, {0, 3, 2}};
  return m;
}

MeshDistance CloudToMesh(const std::vector<Vector3d>& points, const TriMesh& mesh, double max_m) {
  MeshDistance r;
  double sum = 0, sum2 = 0;
  for (const Vector3d& p : points) {
    double best = kInf, sign = 1;
    for (const auto& t : mesh.triangles) {
      const Vector3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
      const Vector3d q = ClosestOnTriangle(p, a, b, c);
      const double d2 = (p - q).squaredNorm();
      if (d2 < best) {
        best = d2;
        sign = (p - q).dot((b - a).cross(c - a)) >= 0 ? 1.0 : -1.0;
      }
    }
    const double d = std::sqrt(best);
    if (d > max_m) {
      ++r.outliers;
      continue;
    }
    sum += sign * d;
    sum2 += d * d;
    ++r.points;
  }
  if (r.points) {
    r.mean_m = sum / r.points;
    r.rms_m = std::sqrt(sum2 / r.points);
  }
  return r;
}

}  // namespace scan2bim::pipeline::internal
