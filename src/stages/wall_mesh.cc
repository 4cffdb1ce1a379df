// The exact-kernel translation unit: wall face minus openings.
#include "internal/wall_mesh.h"

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/convex_hull_2.h>

#include <algorithm>
#include <list>
#include <map>

namespace scan2bim::stages::internal {
namespace {

using Exact = CGAL::Exact_predicates_exact_constructions_kernel;
using Point2 = Exact::Point_2;
using Polygon2 = CGAL::Polygon_2<Exact>;
using PolygonWithHoles2 = CGAL::Polygon_with_holes_2<Exact>;
using PolygonSet2 = CGAL::Polygon_set_2<Exact>;

struct FaceInfo {
  int nesting = -1;
  bool inside() const { return nesting % 2 == 1; }
};
using Vb = CGAL::Triangulation_vertex_base_2<Exact>;
using Fb = CGAL::Constrained_triangulation_face_base_2<
    Exact, CGAL::Triangulation_face_base_with_info_2<FaceInfo, Exact>>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Exact, Tds, CGAL::Exact_predicates_tag>;

Polygon2 Rect(double u0, double z0, double u1, double z1) {
  Polygon2 p;
  p.push_back(Point2(u0, z0));
  p.push_back(Point2(u1, z0));
  p.push_back(Point2(u1, z1));
  p.push_back(Point2(u0, z1));
  return p;
}

// Nesting levels by flooding from the infinite face across constraints.
void MarkDomains(Cdt* cdt) {
  std::list<Cdt::Face_handle> queue{cdt->infinite_face()};
  cdt->infinite_face()->info().nesting = 0;
  std::list<Cdt::Edge> border;
  auto flood = [&](int level) {
    while (!queue.empty()) {
      Cdt::Face_handle f = queue.front();
      queue.pop_front();
      for (int i = 0; i < 3; ++i) {
        Cdt::Face_handle n = f->neighbor(i);
        if (n->info().nesting != -1) continue;
        if (cdt->is_constrained(Cdt::Edge(f, i))) {
          border.push_back(Cdt::Edge(f, i));
        } else {
          n->info().nesting = level;
          queue.push_back(n);
        }
      }
    }
  };
  flood(0);
  while (!border.empty()) {
    Cdt::Edge e = border.front();
    border.pop_front();
    Cdt::Face_handle n = e.first->neighbor(e.second);
    if (n->info().nesting != -1) continue;
    n->info().nesting = e.first->info().nesting + 1;
    queue.push_back(n);
    flood(n->info().nesting);
  }
}

}  // namespace

TriMesh WallSolidMesh(const WallFrame& f, const std::vector<Cut>& cuts, double* cut_area) {
  const Polygon2 outer = Rect(0, f.bottom, f.length, f.top);
  PolygonSet2 face(outer);
  for (const Cut& c : cuts) {
    double u0 = std::max(0.0, c.u0), u1 = std::min(f.length, c.u1);
    double z0 = std::max(f.bottom, c.z0), z1 = std::min(f.top, c.z1);
    if (u1 - u0 < 1e-6 || z1 - z0 < 1e-6) continue;
    face.difference(Rect(u0, z0, u1, z1));
  }
  std::vector<PolygonWithHoles2> parts;
  face.polygons_with_holes(std::back_inserter(parts));

  TriMesh mesh;
  double remaining = 0;
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  // (u, z, side) -> vertex; side +1 = the face towards n.
  std::map<std::tuple<double, double, int>, int> index;
  auto vertex = [&](const Point2& p, int side) {
    double u = CGAL::to_double(p.x()), h = CGAL::to_double(p.y());
    auto key = std::make_tuple(u, h, side);
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    int id = static_cast<int>(mesh.vertices.size());
    mesh.vertices.push_back(f.origin + u * f.u + h * z + side * 0.5 * f.thickness * f.n);
    index.emplace(key, id);
    return id;
  };
  // Triangles counter-clockwise in (u, z) face u x z; the +n face wants n.
  const bool ccw_is_plus = f.u.cross(z).dot(f.n) > 0;
  auto add_side_quads = [&](const Polygon2& ring) {
    for (auto e = ring.edges_begin(); e != ring.edges_end(); ++e) {
      int a = vertex(e->source(), 1), b = vertex(e->target(), 1);
      int c = vertex(e->target(), -1), d = vertex(e->source(), -1);
      Eigen::Vector3i t1(a, b, c), t2(a, c, d);
      // Outward = right of travel along a counter-clockwise outer ring (and a
      // clockwise hole), in the face plane.
      Eigen::Vector3d dir = mesh.vertices[b] - mesh.vertices[a];
      Eigen::Vector3d out = dir.cross(f.u.cross(z).normalized());
      Eigen::Vector3d nrm =
          (mesh.vertices[b] - mesh.vertices[a]).cross(mesh.vertices[c] - mesh.vertices[a]);
      if (nrm.dot(out) < 0) {
        std::swap(t1.y(), t1.z());
        std::swap(t2.y(), t2.z());
      }
      mesh.triangles.push_back(t1);
      mesh.triangles.push_back(t2);
    }
  };
  for (const PolygonWithHoles2& pwh : parts) {
    Polygon2 boundary = pwh.outer_boundary();
    if (boundary.orientation() != CGAL::COUNTERCLOCKWISE) boundary.reverse_orientation();
    remaining += CGAL::to_double(boundary.area());
    Cdt cdt;
    cdt.insert_constraint(boundary.vertices_begin(), boundary.vertices_end(), true);
    std::vector<Polygon2> holes(pwh.holes_begin(), pwh.holes_end());
    for (Polygon2& h : holes) {
      if (h.orientation() != CGAL::CLOCKWISE) h.reverse_orientation();
      remaining -= std::abs(CGAL::to_double(h.area()));
      cdt.insert_constraint(h.vertices_begin(), h.vertices_end(), true);
    }
    MarkDomains(&cdt);
    for (auto fit = cdt.finite_faces_begin(); fit != cdt.finite_faces_end(); ++fit) {
      if (!fit->info().inside()) continue;
      Point2 p[3] = {fit->vertex(0)->point(), fit->vertex(1)->point(), fit->vertex(2)->point()};
      if (CGAL::orientation(p[0], p[1], p[2]) != CGAL::LEFT_TURN) std::swap(p[1], p[2]);
      Eigen::Vector3i plus(vertex(p[0], 1), vertex(p[1], 1), vertex(p[2], 1));
      Eigen::Vector3i minus(vertex(p[0], -1), vertex(p[2], -1), vertex(p[1], -1));
      if (!ccw_is_plus) {
        std::swap(plus.y(), plus.z());
        std::swap(minus.y(), minus.z());
      }
      mesh.triangles.push_back(plus);
      mesh.triangles.push_back(minus);
    }
    add_side_quads(boundary);
    for (const Polygon2& h : holes) add_side_quads(h);
  }
  // The face's area minus what is left: rounding leaves +-1e-15 of an uncut
  // face, which the report would print as a negative area.
  if (cut_area)
    *cut_area = cuts.empty() ? 0.0 : std::max(0.0, f.length * (f.top - f.bottom) - remaining);
  return mesh;
}

std::vector<Eigen::Vector2d> ConvexHull2(const std::vector<Eigen::Vector2d>& points) {
  using Inexact = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<Inexact::Point_2> in, out;
  in.reserve(points.size());
  for (const auto& p : points) in.emplace_back(p.x(), p.y());
  CGAL::convex_hull_2(in.begin(), in.end(), std::back_inserter(out));
  std::vector<Eigen::Vector2d> hull;
  for (const auto& p : out) hull.emplace_back(p.x(), p.y());
  return hull;
}

}  // namespace scan2bim::stages::internal
