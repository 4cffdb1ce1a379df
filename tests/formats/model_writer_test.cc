// OBJ and glTF writers: read back with tinygltf, validated by the Khronos
// validator and loaded by assimp when those tools are installed.
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "scan2bim/formats/write_model.h"
#include "test_util.h"

namespace scan2bim {
namespace {

std::vector<Element> SampleElements() {
  std::vector<Element> el(3);
  el[0].id = "wall_000";
  el[0].cls = "wall";
  el[0].props = {{"length", 4.0}, {"height", 2.5}, {"thickness", 0.15}};
  el[0].mesh = BoxMesh({0, 0, 0}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                       Eigen::Vector3d::UnitZ(), {4.0, 0.15, 2.5});
  el[1].id = "door_000";
  el[1].cls = "door";
  el[1].host = "wall_000";
  el[1].rooms = {"room_000"};
  el[1].props = {{"width", 0.9}, {"height", 2.0}, {"state", "closed"}};
  el[1].mesh = BoxMesh({1, 0.05, 0}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                       Eigen::Vector3d::UnitZ(), {0.9, 0.04, 2.0});
  el[2].id = "room_000";
  el[2].cls = "room";
  el[2].props = {{"area", 12.0}};
  el[2].mesh = PrismMesh({{0, 0.15}, {4, 0.15}, {4, 3.15}, {0, 3.15}}, 0, 2.5);
  for (size_t i = 0; i < el.size(); ++i) el[i].index = static_cast<int>(i);
  return el;
}

std::string ValidatorDir() {
  std::string d = std::string(SCAN2BIM_SOURCE_DIR) + "/tools/node/node_modules/gltf-validator";
  return std::filesystem::exists(d) ? d : std::string();
}

TEST(formats_model_writer, GltfRoundTripHasEveryElementWithExtras) {
  std::string dir = testing::TempDir("gltf");
  auto elements = SampleElements();
  Eigen::Matrix3d z_to_y;
  z_to_y << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  for (bool binary : {true, false}) {
    std::string path = dir + (binary ? "/model.glb" : "/model.gltf");
    WriteGltf(path, elements, z_to_y, binary);
    tinygltf::TinyGLTF loader;
    tinygltf::Model m;
    std::string err, warn;
    bool ok = binary ? loader.LoadBinaryFromFile(&m, &err, &warn, path)
                     : loader.LoadASCIIFromFile(&m, &err, &warn, path);
    ASSERT_TRUE(ok) << err;
    std::map<std::string, const tinygltf::Node*> by_name;
    for (const auto& n : m.nodes) by_name[n.name] = &n;
    for (const Element& e : elements) {
      ASSERT_TRUE(by_name.count(e.id)) << e.id;
      const tinygltf::Node& n = *by_name[e.id];
      EXPECT_EQ(n.extras.Get("class").Get<std::string>(), e.cls);
      EXPECT_EQ(n.extras.Get("id").Get<std::string>(), e.id);
      ASSERT_GE(n.mesh, 0);
      const auto& prim = m.meshes[n.mesh].primitives[0];
      ASSERT_TRUE(prim.attributes.count("_FEATURE_ID_0"));
      EXPECT_TRUE(prim.extensions.count("EXT_mesh_features"));
      const auto& fid = m.accessors[prim.attributes.at("_FEATURE_ID_0")];
      EXPECT_EQ(fid.count, e.mesh.vertices.size());
    }
    EXPECT_EQ(by_name["door_000"]->extras.Get("host").Get<std::string>(), "wall_000");
    EXPECT_NEAR(by_name["door_000"]->extras.Get("width").GetNumberAsDouble(), 0.9, 1e-12);
    // The door hangs under its room: building -> storey -> room -> elements.
    const auto& table = m.extensions.at("EXT_structural_metadata").Get("propertyTables").Get(0);
    EXPECT_EQ(table.Get("count").GetNumberAsInt(), 3);
    // z up (scan) -> y up (glTF): the wall's 2.5 m height is along +y.
    const auto& pos =
        m.accessors[m.meshes[by_name["wall_000"]->mesh].primitives[0].attributes.at("POSITION")];
    EXPECT_NEAR(pos.maxValues[1], 2.5, 1e-6);
    std::string validator = ValidatorDir();
    if (!validator.empty()) {
      std::string cmd = "node " + std::string(SCAN2BIM_SOURCE_DIR) +
                        "/tests/formats/validate_gltf.js " + validator + " " + path;
      EXPECT_EQ(std::system(cmd.c_str()), 0) << "glTF-Validator reported errors for " << path;
    }
  }
  if (ValidatorDir().empty())
    GTEST_SKIP() << "gltf-validator not installed (scripts/install-deps.sh)";
}

TEST(formats_model_writer, ObjHasOneGroupPerElementAndAMaterialPerClass) {
  std::string dir = testing::TempDir("obj");
  auto elements = SampleElements();
  WriteObj(dir + "/model.obj", elements, Eigen::Matrix3d::Identity());
  std::ifstream obj(dir + "/model.obj");
  std::string line;
  int groups = 0, faces = 0, vertices = 0;
  while (std::getline(obj, line)) {
    groups += line.rfind("o ", 0) == 0;
    faces += line.rfind("f ", 0) == 0;
    vertices += line.rfind("v ", 0) == 0;
  }
  EXPECT_EQ(groups, 3);
  size_t expect_faces = 0, expect_vertices = 0;
  for (const Element& e : elements) {
    expect_faces += e.mesh.triangles.size();
    expect_vertices += e.mesh.vertices.size();
  }
  EXPECT_EQ(static_cast<size_t>(faces), expect_faces);
  EXPECT_EQ(static_cast<size_t>(vertices), expect_vertices);
  std::ifstream mtl(dir + "/model.mtl");
  std::stringstream ss;
  ss << mtl.rdbuf();
  for (const char* c : {"newmtl wall", "newmtl door", "newmtl room"})
    EXPECT_NE(ss.str().find(c), std::string::npos) << c;
  if (std::system("command -v assimp > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "assimp not installed";
  // An independent client loads both the OBJ and the GLB with one mesh per element.
  WriteGltf(dir + "/model.glb", elements, Eigen::Matrix3d::Identity(), true);
  for (const char* file : {"/model.obj", "/model.glb"}) {
    std::string out = dir + "/assimp.txt";
    ASSERT_EQ(std::system(("assimp info " + dir + file + " > " + out + " 2>&1").c_str()), 0)
        << file;
    std::ifstream info(out);
    std::stringstream is;
    is << info.rdbuf();
    EXPECT_NE(is.str().find("Meshes:             3"), std::string::npos) << file << is.str();
  }
}

TEST(formats_model_writer, OpenMeshKeepsElementAndClassPerFace) {
  std::string dir = testing::TempDir("om");
  auto elements = SampleElements();
  const Eigen::Vector3d origin(500123.25, 5000456.5, 12.75);  // a UTM-like offset
  WriteOpenMesh(dir + "/model.om", elements, Eigen::Matrix3d::Identity(), origin);
  using Mesh = OpenMesh::TriMesh_ArrayKernelT<>;
  Mesh mesh;
  OpenMesh::FPropHandleT<int> element, cls;
  mesh.add_property(element, "element");
  mesh.add_property(cls, "class");
  OpenMesh::MPropHandleT<OpenMesh::Vec3d> model_origin;
  mesh.add_property(model_origin, "model_origin_m");
  OpenMesh::IO::Options opt = OpenMesh::IO::Options::Custom;
  ASSERT_TRUE(OpenMesh::IO::read_mesh(mesh, dir + "/model.om", opt));
  const OpenMesh::Vec3d read_origin = mesh.property(model_origin);
  EXPECT_EQ(Eigen::Vector3d(read_origin[0], read_origin[1], read_origin[2]), origin);
  size_t triangles = 0;
  for (const Element& e : elements) triangles += e.mesh.triangles.size();
  ASSERT_EQ(mesh.n_faces(), triangles);
  std::map<int, int> faces_of_element;
  for (auto f : mesh.faces()) {
    int el = mesh.property(element, f);
    ASSERT_GE(el, 0);
    ASSERT_LT(el, 3);
    EXPECT_EQ(mesh.property(cls, f), ElementClassCode(elements[el].cls));
    ++faces_of_element[el];
  }
  for (const Element& e : elements)
    EXPECT_EQ(faces_of_element[e.index], static_cast<int>(e.mesh.triangles.size()));
}

}  // namespace
}  // namespace scan2bim
