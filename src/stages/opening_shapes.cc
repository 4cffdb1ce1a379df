// The CGAL unit of the openings stage: 2D alpha shape of a wall's points and
// the exact difference against the wall rectangle (paper 000 §4.1: concave
// hull of the wall, holes and border notches are the opening candidates).
#include <CGAL/Alpha_shape_2.h>
#include <CGAL/Alpha_shape_face_base_2.h>
#include <CGAL/Alpha_shape_vertex_base_2.h>
#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <cmath>
#include <unordered_map>

#include "internal/openings_shapes.h"

namespace scan2bim::stages::internal {
namespace {

using Ik = CGAL::Exact_predicates_inexact_constructions_kernel;
using Ek = CGAL::Exact_predicates_exact_constructions_kernel;
using AsVb = CGAL::Alpha_shape_vertex_base_2<Ik>;
using AsFb = CGAL::Alpha_shape_face_base_2<Ik>;
using AsTds = CGAL::Triangulation_data_structure_2<AsVb, AsFb>;
using AsDt = CGAL::Delaunay_triangulation_2<Ik, AsTds>;
using AlphaShape = CGAL::Alpha_shape_2<AsDt>;
using EPolygon = CGAL::Polygon_2<Ek>;
using EPolygonWithHoles = CGAL::Polygon_with_holes_2<Ek>;
using EPolygonSet = CGAL::Polygon_set_2<Ek>;

double SignedArea(const Ring2& r) {
  double a = 0;
  for (size_t i = 0; i < r.size(); ++i) {
    const Eigen::Vector2d& p = r[i];
    const Eigen::Vector2d& q = r[(i + 1) % r.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

// Boundary rings of the alpha shape, interior on the left. At a vertex shared
// by several rings the leftmost turn is taken, so every ring is simple.
std::vector<Ring2> AlphaRings(const std::vector<Eigen::Vector2d>& points, double alpha_radius) {
  std::vector<Ik::Point_2> pts;
  pts.reserve(points.size());
  for (const auto& p : points) pts.emplace_back(p.x(), p.y());
  AlphaShape as(pts.begin(), pts.end(), Ik::FT(alpha_radius * alpha_radius),
                AlphaShape::REGULARIZED);
  std::unordered_map<const void*, int> index;
  std::vector<Eigen::Vector2d> coords;
  auto id = [&](AlphaShape::Vertex_handle v) {
    auto it = index.find(&*v);
    if (it != index.end()) return it->second;
    index.emplace(&*v, static_cast<int>(coords.size()));
    coords.emplace_back(v->point().x(), v->point().y());
    return static_cast<int>(coords.size()) - 1;
  };
  struct Edge {
    int a, b;
  };
  std::vector<Edge> edges;
  for (auto f = as.finite_faces_begin(); f != as.finite_faces_end(); ++f) {
    if (as.classify(f) != AlphaShape::INTERIOR) continue;
    for (int i = 0; i < 3; ++i) {
      auto n = f->neighbor(i);
      if (!as.is_infinite(n) && as.classify(n) == AlphaShape::INTERIOR) continue;
      edges.push_back({id(f->vertex(AlphaShape::ccw(i))), id(f->vertex(AlphaShape::cw(i)))});
    }
  }
  std::vector<std::vector<int>> out(coords.size());
  for (size_t e = 0; e < edges.size(); ++e) out[edges[e].a].push_back(static_cast<int>(e));
  std::vector<char> used(edges.size(), 0);
  std::vector<Ring2> rings;
  std::vector<int> chain, pos(coords.size(), -1);
  // A closed walk that touches itself at a vertex is split there into loops,
  // each simple (Polygon_2 Booleans need simple polygons).
  auto emit = [&](int from) {
    Ring2 ring;
    for (size_t k = from; k < chain.size(); ++k) {
      ring.push_back(coords[chain[k]]);
      pos[chain[k]] = -1;
    }
    chain.resize(from);
    if (ring.size() >= 3) rings.push_back(std::move(ring));
  };
  for (size_t s = 0; s < edges.size(); ++s) {
    if (used[s]) continue;
    chain.clear();
    int e = static_cast<int>(s);
    const int start = edges[s].a;
    bool closed = false;
    while (e >= 0) {
      used[e] = 1;
      const int a = edges[e].a;
      if (pos[a] >= 0) emit(pos[a]);  // back at a vertex of the walk: a loop
      pos[a] = static_cast<int>(chain.size());
      chain.push_back(a);
      const int v = edges[e].b;
      if (v == start) {
        closed = true;
        break;
      }
      const Eigen::Vector2d din = coords[v] - coords[a];
      int best = -1;
      double best_turn = -10;
      for (int c : out[v]) {
        if (used[c]) continue;
        const Eigen::Vector2d d = coords[edges[c].b] - coords[v];
        const double turn = std::atan2(din.x() * d.y() - din.y() * d.x(), din.dot(d));
        if (turn > best_turn) best_turn = turn, best = c;
      }
      e = best;
    }
    if (closed) {
      emit(0);
    } else {
      for (int v : chain) pos[v] = -1;  // an open walk (should not happen): dropped
    }
  }
  return rings;
}

EPolygon ToExact(const Ring2& r) {
  EPolygon p;
  for (const auto& q : r) p.push_back(Ek::Point_2(q.x(), q.y()));
  if (p.is_clockwise_oriented()) p.reverse_orientation();
  return p;
}

void AppendRing(const EPolygon& p, std::vector<Ring2>* out) {
  Ring2 r;
  for (auto v = p.vertices_begin(); v != p.vertices_end(); ++v)
    r.emplace_back(CGAL::to_double(v->x()), CGAL::to_double(v->y()));
  out->push_back(std::move(r));
}

}  // namespace

std::vector<Ring2> WallGapRings(const std::vector<Eigen::Vector2d>& points, double alpha_radius,
                                double min_ring_area_m2, const Eigen::Vector2d& lo,
                                const Eigen::Vector2d& hi) {
  EPolygon rect;
  rect.push_back(Ek::Point_2(lo.x(), lo.y()));
  rect.push_back(Ek::Point_2(hi.x(), lo.y()));
  rect.push_back(Ek::Point_2(hi.x(), hi.y()));
  rect.push_back(Ek::Point_2(lo.x(), hi.y()));
  // Covered region: nested rings alternate between boundary and hole, so the
  // symmetric difference of all of them is the covered area.
  EPolygonSet covered;
  if (points.size() >= 3) {
    std::vector<EPolygon> polys;
    for (const Ring2& r : AlphaRings(points, alpha_radius)) {
      if (std::abs(SignedArea(r)) < min_ring_area_m2) continue;
      EPolygon p = ToExact(r);
      if (p.is_simple()) polys.push_back(std::move(p));
    }
    for (const EPolygon& p : polys) covered.symmetric_difference(p);
  }
  EPolygonSet gaps(rect);
  gaps.difference(covered);
  std::vector<EPolygonWithHoles> parts;
  gaps.polygons_with_holes(std::back_inserter(parts));
  std::vector<Ring2> out;
  for (const EPolygonWithHoles& ph : parts) {
    AppendRing(ph.outer_boundary(), &out);
    for (auto h = ph.holes_begin(); h != ph.holes_end(); ++h) AppendRing(*h, &out);
  }
  return out;
}

}  // namespace scan2bim::stages::internal
