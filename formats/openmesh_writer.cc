// The building as one OpenMesh mesh with per-face element and class
// properties, in OpenMesh's own format (which keeps custom properties).
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include "scan2bim/core/atomic_file.h"
#include "scan2bim/core/error.h"
#include "scan2bim/formats/write_model.h"

namespace scan2bim {
namespace {

struct Traits : OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
};
using Mesh = OpenMesh::TriMesh_ArrayKernelT<Traits>;

}  // namespace

int ElementClassCode(const std::string& cls) {
  if (cls == "floor") return 1;
  if (cls == "ceiling") return 2;
  if (cls == "wall") return 3;
  if (cls == "door") return 4;
  if (cls == "window") return 5;
  if (cls == "room") return 6;
  return 0;
}

void WriteOpenMesh(const std::string& path, const std::vector<Element>& elements,
                   const Eigen::Matrix3d& to_output, const Eigen::Vector3d& origin_m) {
  Mesh mesh;
  OpenMesh::FPropHandleT<int> element, cls;
  mesh.add_property(element, "element");
  mesh.add_property(cls, "class");
  mesh.property(element).set_persistent(true);
  mesh.property(cls).set_persistent(true);
  OpenMesh::MPropHandleT<OpenMesh::Vec3d> origin;
  mesh.add_property(origin, "model_origin_m");
  mesh.mproperty(origin).set_persistent(true);
  mesh.property(origin) = OpenMesh::Vec3d(origin_m.x(), origin_m.y(), origin_m.z());
  for (const Element& e : elements) {
    std::vector<Mesh::VertexHandle> vh;
    vh.reserve(e.mesh.vertices.size());
    for (const auto& v : e.mesh.vertices) {
      Eigen::Vector3d p = to_output * v;
      vh.push_back(mesh.add_vertex(Mesh::Point(p.x(), p.y(), p.z())));
    }
    for (const auto& t : e.mesh.triangles) {
      Mesh::FaceHandle f = mesh.add_face(vh[t.x()], vh[t.y()], vh[t.z()]);
      if (!f.is_valid()) continue;  // degenerate or non-manifold triangle
      mesh.property(element, f) = e.index;
      mesh.property(cls, f) = ElementClassCode(e.cls);
    }
  }
  // OpenMesh's writers report on its log streams (stdout); stdout is the user's.
  omlog().disable();
  omout().disable();
  WriteFileAtomically(path, "write", [&](std::ostream& os) {
    if (!OpenMesh::IO::write_mesh(mesh, os, ".om", OpenMesh::IO::Options::Binary))
      throw Error("write", path, "OpenMesh could not write the mesh");
  });
}

}  // namespace scan2bim
