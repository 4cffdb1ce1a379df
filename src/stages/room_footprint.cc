// Building contour (CGAL 2D alpha shape) and room footprints of the rooms
// stage. The only CGAL unit of the stage.
#include <CGAL/Alpha_shape_2.h>
#include <CGAL/Alpha_shape_face_base_2.h>
#include <CGAL/Alpha_shape_vertex_base_2.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "internal/rooms_footprint.h"

namespace scan2bim::stages::internal::rooms {
namespace {

using RoomKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using RoomVb = CGAL::Alpha_shape_vertex_base_2<RoomKernel>;
using RoomFb = CGAL::Alpha_shape_face_base_2<RoomKernel>;
using RoomTds = CGAL::Triangulation_data_structure_2<RoomVb, RoomFb>;
using RoomDt = CGAL::Delaunay_triangulation_2<RoomKernel, RoomTds>;
using RoomAlpha = CGAL::Alpha_shape_2<RoomDt>;

// Dense 2D raster over the cells' bounding box plus a one-cell border.
struct Raster {
  int i0 = 0, j0 = 0, w = 0, h = 0;
  std::vector<uint8_t> v;
  int Index(int i, int j) const { return (j - j0) * w + (i - i0); }
  bool In(int i, int j) const { return i >= i0 && j >= j0 && i < i0 + w && j < j0 + h; }
};

enum : uint8_t { kFree = 0, kOcc = 1, kHull = 2, kOut = 4, kDone = 8 };

}  // namespace

double SignedArea(const std::vector<Eigen::Vector2d>& p) {
  double a = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const auto& q = p[(i + 1) % p.size()];
    a += p[i].x() * q.y() - q.x() * p[i].y();
  }
  return 0.5 * a;
}

std::vector<Cell2> BuildingCells(const std::vector<Cell2>& occupied, double cell_m, double alpha_m,
                                 double min_free_area_m2) {
  if (occupied.empty()) return {};
  Raster r;
  int i1 = occupied[0].first, j1 = occupied[0].second;
  r.i0 = i1;
  r.j0 = j1;
  for (const Cell2& c : occupied) {
    r.i0 = std::min(r.i0, c.first);
    r.j0 = std::min(r.j0, c.second);
    i1 = std::max(i1, c.first);
    j1 = std::max(j1, c.second);
  }
  r.i0 -= 1;
  r.j0 -= 1;
  r.w = i1 - r.i0 + 2;
  r.h = j1 - r.j0 + 2;
  r.v.assign(size_t(r.w) * r.h, kFree);
  std::vector<RoomKernel::Point_2> pts;
  pts.reserve(occupied.size());
  for (const Cell2& c : occupied) {
    r.v[r.Index(c.first, c.second)] = kOcc;
    pts.emplace_back(c.first + 0.5, c.second + 0.5);  // in cell units
  }
  // Alpha-shape triangles close the gaps between occupied cells.
  const double alpha_cells = alpha_m / cell_m;
  RoomAlpha shape(pts.begin(), pts.end(), RoomKernel::FT(alpha_cells * alpha_cells),
                  RoomAlpha::REGULARIZED);
  for (auto f = shape.finite_faces_begin(); f != shape.finite_faces_end(); ++f) {
    if (shape.classify(f) != RoomAlpha::INTERIOR) continue;
    Eigen::Vector2d a[3];
    for (int t = 0; t < 3; ++t) a[t] = {f->vertex(t)->point().x(), f->vertex(t)->point().y()};
    const int lo_i = int(std::floor(std::min({a[0].x(), a[1].x(), a[2].x()})));
    const int hi_i = int(std::floor(std::max({a[0].x(), a[1].x(), a[2].x()})));
    const int lo_j = int(std::floor(std::min({a[0].y(), a[1].y(), a[2].y()})));
    const int hi_j = int(std::floor(std::max({a[0].y(), a[1].y(), a[2].y()})));
    for (int j = lo_j; j <= hi_j; ++j)
      for (int i = lo_i; i <= hi_i; ++i) {
        Eigen::Vector2d p(i + 0.5, j + 0.5);
        double s[3];
        for (int t = 0; t < 3; ++t) {
          Eigen::Vector2d e = a[(t + 1) % 3] - a[t], q = p - a[t];
          s[t] = e.x() * q.y() - e.y() * q.x();
        }
        bool inside = (s[0] >= -1e-9 && s[1] >= -1e-9 && s[2] >= -1e-9) ||
                      (s[0] <= 1e-9 && s[1] <= 1e-9 && s[2] <= 1e-9);
        if (inside && r.v[r.Index(i, j)] == kFree) r.v[r.Index(i, j)] = kHull;
      }
  }
  // Flood the outside from the border through free cells (4-connected, so a
  // diagonal staircase of wall cells still closes).
  std::vector<int> stack;
  auto push_out = [&](int i, int j) {
    if (!r.In(i, j)) return;
    uint8_t& c = r.v[r.Index(i, j)];
    if (c != kFree) return;
    c = kOut;
    stack.push_back(r.Index(i, j));
  };
  for (int i = r.i0; i < r.i0 + r.w; ++i) push_out(i, r.j0), push_out(i, r.j0 + r.h - 1);
  for (int j = r.j0; j < r.j0 + r.h; ++j) push_out(r.i0, j), push_out(r.i0 + r.w - 1, j);
  const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
  while (!stack.empty()) {
    int idx = stack.back();
    stack.pop_back();
    int i = r.i0 + idx % r.w, j = r.j0 + idx / r.w;
    for (int t = 0; t < 4; ++t) push_out(i + di[t], j + dj[t]);
  }
  // Keep the inside parts that enclose enough free space.
  std::vector<Cell2> result;
  const double cell_area = cell_m * cell_m;
  for (int idx0 = 0; idx0 < int(r.v.size()); ++idx0) {
    if (r.v[idx0] & (kOut | kDone)) continue;
    std::vector<int> part{idx0};
    r.v[idx0] |= kDone;
    size_t free_cells = 0;
    for (size_t q = 0; q < part.size(); ++q) {
      int i = r.i0 + part[q] % r.w, j = r.j0 + part[q] / r.w;
      if ((r.v[part[q]] & ~kDone) == kFree) ++free_cells;
      for (int t = 0; t < 4; ++t) {
        if (!r.In(i + di[t], j + dj[t])) continue;
        int n = r.Index(i + di[t], j + dj[t]);
        if (r.v[n] & (kOut | kDone)) continue;
        r.v[n] |= kDone;
        part.push_back(n);
      }
    }
    if (free_cells * cell_area < min_free_area_m2) continue;
    for (int idx : part) result.emplace_back(r.i0 + idx % r.w, r.j0 + idx / r.w);
  }
  std::sort(result.begin(), result.end());
  return result;
}

std::vector<Eigen::Vector2d> OutlineOfCells(std::vector<Cell2> cells, double cell_m) {
  std::sort(cells.begin(), cells.end());
  std::set<Cell2> in(cells.begin(), cells.end());
  auto has = [&](int i, int j) { return in.count({i, j}) > 0; };
  // Directed boundary edges with the cells on their left, keyed by start vertex.
  std::map<Cell2, std::vector<Cell2>> out;
  for (const Cell2& c : cells) {
    int i = c.first, j = c.second;
    if (!has(i, j - 1)) out[{i, j}].push_back({i + 1, j});
    if (!has(i + 1, j)) out[{i + 1, j}].push_back({i + 1, j + 1});
    if (!has(i, j + 1)) out[{i + 1, j + 1}].push_back({i, j + 1});
    if (!has(i - 1, j)) out[{i, j + 1}].push_back({i, j});
  }
  std::vector<Cell2> best;
  double best_area = 0;
  while (true) {
    auto start = out.begin();
    while (start != out.end() && start->second.empty()) ++start;
    if (start == out.end()) break;
    std::vector<Cell2> loop{start->first};
    Cell2 prev = start->first, cur = start->second.front();
    start->second.erase(start->second.begin());
    while (cur != loop.front()) {
      loop.push_back(cur);
      auto& next = out[cur];
      if (next.empty()) break;  // cannot happen on a closed boundary
      // At a pinch vertex turn left: keeps diagonal neighbours as separate loops.
      size_t pick = 0;
      if (next.size() > 1) {
        int dx = cur.first - prev.first, dy = cur.second - prev.second;
        for (size_t t = 0; t < next.size(); ++t) {
          int ex = next[t].first - cur.first, ey = next[t].second - cur.second;
          if (dx * ey - dy * ex > 0) pick = t;
        }
      }
      prev = cur;
      cur = next[pick];
      next.erase(next.begin() + pick);
    }
    double a = 0;
    for (size_t t = 0; t < loop.size(); ++t) {
      const Cell2& p = loop[t];
      const Cell2& q = loop[(t + 1) % loop.size()];
      a += double(p.first) * q.second - double(q.first) * p.second;
    }
    if (a > best_area) best_area = a, best = loop;
  }
  std::vector<Eigen::Vector2d> poly;
  const size_t n = best.size();
  for (size_t t = 0; t < n; ++t) {
    const Cell2& a = best[(t + n - 1) % n];
    const Cell2& b = best[t];
    const Cell2& c = best[(t + 1) % n];
    long cross = long(b.first - a.first) * (c.second - b.second) -
                 long(b.second - a.second) * (c.first - b.first);
    if (cross != 0) poly.emplace_back(b.first * cell_m, b.second * cell_m);
  }
  return poly;
}

namespace {

void DouglasPeucker(const std::vector<Eigen::Vector2d>& p, size_t a, size_t b, double tol,
                    std::vector<char>* keep) {
  if (b <= a + 1) return;
  Eigen::Vector2d d = p[b] - p[a];
  double len = d.norm();
  size_t far = a;
  double far_d = -1;
  for (size_t t = a + 1; t < b; ++t) {
    Eigen::Vector2d q = p[t] - p[a];
    double dist = len > 0 ? std::abs(d.x() * q.y() - d.y() * q.x()) / len : q.norm();
    if (dist > far_d) far_d = dist, far = t;
  }
  if (far_d <= tol) return;
  (*keep)[far] = 1;
  DouglasPeucker(p, a, far, tol, keep);
  DouglasPeucker(p, far, b, tol, keep);
}

}  // namespace

std::vector<Eigen::Vector2d> SimplifyClosed(const std::vector<Eigen::Vector2d>& poly, double tol) {
  if (poly.size() < 4) return poly;
  // Split the ring at vertex 0 and the vertex farthest from it.
  size_t far = 0;
  for (size_t t = 1; t < poly.size(); ++t)
    if ((poly[t] - poly[0]).norm() > (poly[far] - poly[0]).norm()) far = t;
  std::vector<Eigen::Vector2d> ring(poly);
  ring.push_back(poly[0]);
  std::vector<char> keep(ring.size(), 0);
  keep[0] = keep[far] = keep.back() = 1;
  DouglasPeucker(ring, 0, far, tol, &keep);
  DouglasPeucker(ring, far, ring.size() - 1, tol, &keep);
  std::vector<Eigen::Vector2d> out;
  for (size_t t = 0; t + 1 < ring.size(); ++t)
    if (keep[t]) out.push_back(ring[t]);
  return out.size() >= 3 ? out : poly;
}

std::vector<Eigen::Vector2d> SnapEdges(const std::vector<Eigen::Vector2d>& poly,
                                       const std::vector<WallLine>& walls, double snap_m,
                                       double cos_angle, double margin_m, double grow_m) {
  const double parallel_sin = std::sqrt(std::max(0.0, 1.0 - cos_angle * cos_angle));
  const size_t n = poly.size();
  if (n < 3) return poly;
  std::vector<Eigen::Vector2d> normal(n);
  std::vector<double> offset(n);
  for (size_t e = 0; e < n; ++e) {
    const Eigen::Vector2d& a = poly[e];
    const Eigen::Vector2d& b = poly[(e + 1) % n];
    Eigen::Vector2d t = (b - a).normalized();
    Eigen::Vector2d m(-t.y(), t.x());  // inward for a CCW polygon
    Eigen::Vector2d mid = 0.5 * (a + b);
    normal[e] = m;
    offset[e] = m.dot(mid) - grow_m;
    double best = snap_m;
    for (const WallLine& w : walls) {
      if (w.n.dot(m) < cos_angle) continue;
      double dist = std::abs(w.n.dot(mid) - w.d);
      if (dist > best) continue;
      Eigen::Vector2d lo = w.lo.array() - margin_m, hi = w.hi.array() + margin_m;
      if ((mid.array() < lo.array()).any() || (mid.array() > hi.array()).any()) continue;
      best = dist;
      normal[e] = w.n;
      offset[e] = w.d;
    }
  }
  // Consecutive edges on the same wall become one edge.
  std::vector<size_t> keep;
  for (size_t e = 0; e < n; ++e) {
    size_t p = (e + n - 1) % n;
    if (normal[e] != normal[p] || offset[e] != offset[p]) keep.push_back(e);
  }
  if (keep.size() < 3) return poly;
  std::vector<Eigen::Vector2d> out;
  const size_t m = keep.size();
  for (size_t t = 0; t < m; ++t) {
    const size_t e = keep[t], p = keep[(t + m - 1) % m];
    const Eigen::Vector2d &n1 = normal[p], &n2 = normal[e];
    double det = n1.x() * n2.y() - n1.y() * n2.x();
    if (std::abs(det) < parallel_sin) {  // a step between parallel edges: two vertices
      out.push_back(poly[e] + (offset[p] - n1.dot(poly[e])) * n1);
      out.push_back(poly[e] + (offset[e] - n2.dot(poly[e])) * n2);
    } else {
      out.emplace_back((offset[p] * n2.y() - offset[e] * n1.y()) / det,
                       (n1.x() * offset[e] - n2.x() * offset[p]) / det);
    }
  }
  return out;
}

// Drops repeated and collinear vertices (snapping leaves some).
std::vector<Eigen::Vector2d> CleanPolygon(const std::vector<Eigen::Vector2d>& poly) {
  constexpr double kEps = 1e-9;
  std::vector<Eigen::Vector2d> out;
  for (const auto& p : poly)
    if (out.empty() || (p - out.back()).norm() > kEps) out.push_back(p);
  while (out.size() > 1 && (out.front() - out.back()).norm() <= kEps) out.pop_back();
  for (bool changed = true; changed && out.size() > 3;) {
    changed = false;
    for (size_t i = 0; i < out.size() && out.size() > 3; ++i) {
      const auto& a = out[(i + out.size() - 1) % out.size()];
      const auto& c = out[(i + 1) % out.size()];
      Eigen::Vector2d u = out[i] - a, w = c - out[i];
      if (std::abs(u.x() * w.y() - u.y() * w.x()) <= kEps * (u.norm() + w.norm())) {
        out.erase(out.begin() + i);
        changed = true;
      }
    }
  }
  return out;
}

}  // namespace scan2bim::stages::internal::rooms
