#include "scan2bim/core/mesh.h"

#include <cmath>

namespace scan2bim {

TriMesh BoxMesh(const Eigen::Vector3d& o, const Eigen::Vector3d& ax, const Eigen::Vector3d& ay,
                const Eigen::Vector3d& az, const Eigen::Vector3d& size) {
  TriMesh m;
  for (int k = 0; k < 8; ++k) {
    m.vertices.push_back(o + ((k & 1) ? size.x() : 0.0) * ax + ((k & 2) ? size.y() : 0.0) * ay +
                         ((k & 4) ? size.z() : 0.0) * az);
  }
  // Faces of the unit cube (vertex bit 0 = x, 1 = y, 2 = z), outward for a right-handed frame.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  const bool flip = ax.cross(ay).dot(az) < 0;
  for (const auto& q : quads) {
    Eigen::Vector3i a(q[0], q[1], q[2]), b(q[0], q[2], q[3]);
    if (flip) {
      std::swap(a.y(), a.z());
      std::swap(b.y(), b.z());
    }
    m.triangles.push_back(a);
    m.triangles.push_back(b);
  }
  return m;
}

double PolygonArea(const std::vector<Eigen::Vector2d>& p) {
  double a = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const auto& u = p[i];
    const auto& v = p[(i + 1) % p.size()];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return 0.5 * a;
}

std::vector<Eigen::Vector3i> TriangulatePolygon(const std::vector<Eigen::Vector2d>& poly) {
  std::vector<Eigen::Vector3i> tris;
  std::vector<int> idx(poly.size());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int>(i);
  auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
    return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  };
  size_t guard = 0;
  while (idx.size() > 3 && guard++ < poly.size() * poly.size()) {
    bool clipped = false;
    for (size_t i = 0; i < idx.size(); ++i) {
      int a = idx[(i + idx.size() - 1) % idx.size()], b = idx[i], c = idx[(i + 1) % idx.size()];
      if (cross(poly[a], poly[b], poly[c]) <= 1e-12) continue;  // reflex or degenerate
      bool inside = false;
      for (int j : idx) {
        if (j == a || j == b || j == c) continue;
        if (cross(poly[a], poly[b], poly[j]) >= 0 && cross(poly[b], poly[c], poly[j]) >= 0 &&
            cross(poly[c], poly[a], poly[j]) >= 0) {
          inside = true;
          break;
        }
      }
      if (inside) continue;
      tris.emplace_back(a, b, c);
      idx.erase(idx.begin() + static_cast<long>(i));
      clipped = true;
      break;
    }
    if (!clipped) break;  // not simple: stop rather than loop
  }
  if (idx.size() == 3) tris.emplace_back(idx[0], idx[1], idx[2]);
  return tris;
}

TriMesh PrismMesh(const std::vector<Eigen::Vector2d>& poly, double z0, double z1) {
  TriMesh m;
  const int n = static_cast<int>(poly.size());
  if (n < 3) return m;
  for (const auto& p : poly) m.vertices.emplace_back(p.x(), p.y(), z0);
  for (const auto& p : poly) m.vertices.emplace_back(p.x(), p.y(), z1);
  for (const auto& t : TriangulatePolygon(poly)) {
    m.triangles.emplace_back(t.x(), t.z(), t.y());            // bottom, facing down
    m.triangles.push_back(t + Eigen::Vector3i::Constant(n));  // top, facing up
  }
  for (int i = 0; i < n; ++i) {
    int j = (i + 1) % n;
    m.triangles.emplace_back(i, j, j + n);
    m.triangles.emplace_back(i, j + n, i + n);
  }
  return m;
}

}  // namespace scan2bim

#include "scan2bim/core/element.h"

namespace scan2bim {

void ClassColor(const std::string& cls, double rgb[3]) {
  struct C {
    const char* name;
    double r, g, b;
  } table[] = {{"wall", 0.85, 0.85, 0.80},    {"floor", 0.55, 0.45, 0.35},
               {"ceiling", 0.95, 0.95, 0.95}, {"door", 0.60, 0.35, 0.15},
               {"window", 0.55, 0.80, 0.95},  {"room", 0.40, 0.70, 0.40}};
  rgb[0] = rgb[1] = rgb[2] = 0.6;
  for (const C& c : table)
    if (cls == c.name) {
      rgb[0] = c.r;
      rgb[1] = c.g;
      rgb[2] = c.b;
    }
}

}  // namespace scan2bim
