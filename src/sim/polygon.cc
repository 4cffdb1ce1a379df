#include "internal/polygon.h"

#include <algorithm>
#include <cmath>

namespace scan2bim::sim::internal {
namespace {

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

double Orient(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return Cross(b - a, c - a);
}

bool SegmentsIntersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d) {
  const double eps = 1e-12;
  double o1 = Orient(a, b, c), o2 = Orient(a, b, d), o3 = Orient(c, d, a), o4 = Orient(c, d, b);
  if (((o1 > eps && o2 < -eps) || (o1 < -eps && o2 > eps)) &&
      ((o3 > eps && o4 < -eps) || (o3 < -eps && o4 > eps)))
    return true;
  auto on = [&](const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r,
                double o) {
    return std::abs(o) <= eps && std::min(p.x(), q.x()) - eps <= r.x() &&
           r.x() <= std::max(p.x(), q.x()) + eps && std::min(p.y(), q.y()) - eps <= r.y() &&
           r.y() <= std::max(p.y(), q.y()) + eps;
  };
  return on(a, b, c, o1) || on(a, b, d, o2) || on(c, d, a, o3) || on(c, d, b, o4);
}

bool PointInTriangle(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                     const Eigen::Vector2d& c) {
  return Orient(a, b, p) >= 0 && Orient(b, c, p) >= 0 && Orient(c, a, p) >= 0;
}

}  // namespace

double SignedArea(const std::vector<Eigen::Vector2d>& polygon) {
  double s = 0;
  for (size_t i = 0, n = polygon.size(); i < n; ++i) s += Cross(polygon[i], polygon[(i + 1) % n]);
  return 0.5 * s;
}

bool PointInPolygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  bool inside = false;
  for (size_t i = 0, n = polygon.size(), j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

std::string PolygonProblem(const std::vector<Eigen::Vector2d>& polygon) {
  const size_t n = polygon.size();
  if (n < 3) return "polygon needs at least 3 vertices";
  for (const auto& p : polygon)
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) return "polygon has a non-finite vertex";
  for (size_t i = 0; i < n; ++i)
    if ((polygon[i] - polygon[(i + 1) % n]).norm() < 1e-6)
      return "polygon has a zero-length edge at vertex " + std::to_string(i);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // neighbours share a vertex
      if (SegmentsIntersect(polygon[i], polygon[(i + 1) % n], polygon[j], polygon[(j + 1) % n]))
        return "polygon edges " + std::to_string(i) + " and " + std::to_string(j) + " intersect";
    }
  const double area = SignedArea(polygon);
  if (std::abs(area) < 1e-6) return "polygon has zero area";
  if (area < 0) return "polygon is clockwise (list the vertices counter-clockwise)";
  return "";
}

std::vector<std::array<int, 3>> TriangulatePolygon(const std::vector<Eigen::Vector2d>& polygon) {
  std::vector<std::array<int, 3>> out;
  std::vector<int> idx(polygon.size());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int>(i);
  size_t guard = 0;
  while (idx.size() > 3 && guard < 10 * polygon.size() * polygon.size()) {
    ++guard;
    bool clipped = false;
    const size_t m = idx.size();
    for (size_t k = 0; k < m; ++k) {
      int ia = idx[(k + m - 1) % m], ib = idx[k], ic = idx[(k + 1) % m];
      const auto &a = polygon[ia], &b = polygon[ib], &c = polygon[ic];
      if (Orient(a, b, c) <= 1e-14) continue;  // reflex or collinear: not an ear
      bool empty = true;
      for (int j : idx) {
        if (j == ia || j == ib || j == ic) continue;
        if (PointInTriangle(polygon[j], a, b, c)) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      out.push_back({ia, ib, ic});
      idx.erase(idx.begin() + static_cast<long>(k));
      clipped = true;
      break;
    }
    if (!clipped) {  // only collinear vertices left: drop one
      bool dropped = false;
      for (size_t k = 0; k < m && !dropped; ++k) {
        const auto &a = polygon[idx[(k + m - 1) % m]], &b = polygon[idx[k]],
                   &c = polygon[idx[(k + 1) % m]];
        if (std::abs(Orient(a, b, c)) <= 1e-14) {
          idx.erase(idx.begin() + static_cast<long>(k));
          dropped = true;
        }
      }
      if (!dropped) break;
    }
  }
  if (idx.size() == 3 && Orient(polygon[idx[0]], polygon[idx[1]], polygon[idx[2]]) > 1e-14)
    out.push_back({idx[0], idx[1], idx[2]});
  return out;
}

double PointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b, double* t) {
  const Eigen::Vector2d ab = b - a;
  double s = ab.squaredNorm() > 0 ? (p - a).dot(ab) / ab.squaredNorm() : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  if (t) *t = s;
  return (a + s * ab - p).norm();
}

}  // namespace scan2bim::sim::internal
