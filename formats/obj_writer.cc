// OBJ + MTL: the model for Blender, MeshLab and CAD tools.
#include <cstdio>
#include <filesystem>
#include <set>

#include "scan2bim/core/atomic_file.h"
#include "scan2bim/formats/write_model.h"

namespace scan2bim {

void WriteObj(const std::string& path, const std::vector<Element>& elements,
              const Eigen::Matrix3d& to_output, const Eigen::Vector3d& origin_m) {
  namespace fs = std::filesystem;
  const std::string mtl_name = fs::path(path).stem().string() + ".mtl";
  const std::string mtl_path = (fs::path(path).parent_path() / mtl_name).string();
  std::set<std::string> classes;
  for (const Element& e : elements) classes.insert(e.cls);
  WriteFileAtomically(mtl_path, "write", [&](std::ostream& os) {
    os << "# scan2bim materials, one per element class\n";
    for (const std::string& c : classes) {
      double rgb[3];
      ClassColor(c, rgb);
      char buf[160];
      std::snprintf(buf, sizeof buf, "newmtl %s\nKd %.3f %.3f %.3f\nKa 0 0 0\nd %s\n\n", c.c_str(),
                    rgb[0], rgb[1], rgb[2], c == "window" || c == "room" ? "0.3" : "1.0");
      os << buf;
    }
  });
  WriteFileAtomically(path, "write", [&](std::ostream& os) {
    os << "# scan2bim building model: one group per element, metres\n";
    char buf[128];
    std::snprintf(buf, sizeof buf, "# model_origin_m %.4f %.4f %.4f\n", origin_m.x(), origin_m.y(),
                  origin_m.z());
    os << buf << "mtllib " << mtl_name << "\n";
    size_t base = 1;  // OBJ indices are 1-based and global
    for (const Element& e : elements) {
      if (e.mesh.empty()) continue;
      os << "o " << e.id << "\ng " << e.id << "\nusemtl " << e.cls << "\n";
      for (const auto& v : e.mesh.vertices) {
        Eigen::Vector3d p = to_output * v;
        std::snprintf(buf, sizeof buf, "v %.5f %.5f %.5f\n", p.x(), p.y(), p.z());
        os << buf;
      }
      for (const auto& t : e.mesh.triangles) {
        std::snprintf(buf, sizeof buf, "f %zu %zu %zu\n", base + t.x(), base + t.y(), base + t.z());
        os << buf;
      }
      base += e.mesh.vertices.size();
    }
  });
}

}  // namespace scan2bim
