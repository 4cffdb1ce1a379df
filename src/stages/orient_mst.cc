// CGAL's MST normal orientation, in its own unit: the only CGAL template
// of the point operations (point_ops.cc stays CGAL-free and quick to build).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/mst_orient_normals.h>
#include <CGAL/property_map.h>

#include <tuple>

#include "internal/point_ops.h"

namespace scan2bim::stages::internal {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using Vector3 = Kernel::Vector_3;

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

}  // namespace scan2bim::stages::internal
