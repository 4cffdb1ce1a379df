// glTF 2.0 / GLB via tinygltf: nodes per element with extras, per-vertex
// feature ids (EXT_mesh_features) and a property table of the elements
// (EXT_structural_metadata).
#include <tiny_gltf.h>

#include <cstring>
#include <limits>
#include <map>
#include <sstream>

#include "scan2bim/core/atomic_file.h"
#include "scan2bim/core/error.h"
#include "scan2bim/formats/write_model.h"
#include "scan2bim/version.h"

namespace scan2bim {
namespace {

using tinygltf::Value;

Value ToValue(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::boolean:
      return Value(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
      return Value(j.get<int>());
    case nlohmann::json::value_t::number_float:
      return Value(j.get<double>());
    case nlohmann::json::value_t::string:
      return Value(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      Value::Array a;
      for (const auto& v : j) a.push_back(ToValue(v));
      return Value(std::move(a));
    }
    case nlohmann::json::value_t::object: {
      Value::Object o;
      for (auto it = j.begin(); it != j.end(); ++it) o[it.key()] = ToValue(it.value());
      return Value(std::move(o));
    }
    default:
      return Value();
  }
}

// Appends bytes to the single buffer as a new view, 8-byte aligned (the
// metadata extension requires it; harmless for geometry).
int AddView(tinygltf::Model* m, const void* data, size_t bytes, int target) {
  auto& buf = m->buffers[0].data;
  while (buf.size() % 8) buf.push_back(0);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = buf.size();
  v.byteLength = bytes;
  if (target) v.target = target;
  const auto* p = static_cast<const unsigned char*>(data);
  buf.insert(buf.end(), p, p + bytes);
  m->bufferViews.push_back(v);
  return static_cast<int>(m->bufferViews.size() - 1);
}

int AddAccessor(tinygltf::Model* m, int view, int component, int type, size_t count,
                std::vector<double> min = {}, std::vector<double> max = {}) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.componentType = component;
  a.type = type;
  a.count = count;
  a.minValues = std::move(min);
  a.maxValues = std::move(max);
  m->accessors.push_back(a);
  return static_cast<int>(m->accessors.size() - 1);
}

// A STRING property column: UTF-8 values and UINT32 offsets.
Value StringColumn(tinygltf::Model* m, const std::vector<std::string>& values) {
  std::string bytes;
  std::vector<uint32_t> offsets{0};
  for (const auto& s : values) {
    bytes += s;
    offsets.push_back(static_cast<uint32_t>(bytes.size()));
  }
  if (bytes.empty()) bytes.push_back(' ');  // views may not be empty
  Value::Object col;
  col["values"] = Value(AddView(m, bytes.data(), bytes.size(), 0));
  col["stringOffsets"] = Value(AddView(m, offsets.data(), offsets.size() * 4, 0));
  return Value(std::move(col));
}

int MaterialFor(tinygltf::Model* m, std::map<std::string, int>* mats, const std::string& cls) {
  auto it = mats->find(cls);
  if (it != mats->end()) return it->second;
  double rgb[3];
  ClassColor(cls, rgb);
  tinygltf::Material mat;
  mat.name = cls;
  bool clear = cls == "window" || cls == "room";
  mat.pbrMetallicRoughness.baseColorFactor = {rgb[0], rgb[1], rgb[2], clear ? 0.3 : 1.0};
  mat.pbrMetallicRoughness.metallicFactor = 0.0;
  mat.pbrMetallicRoughness.roughnessFactor = 0.9;
  if (clear) mat.alphaMode = "BLEND";
  mat.doubleSided = cls == "room";
  m->materials.push_back(mat);
  return (*mats)[cls] = static_cast<int>(m->materials.size() - 1);
}

// The node tree: building -> storey -> room (space group) -> elements.
class NodeTree {
 public:
  explicit NodeTree(tinygltf::Model* m) : m_(m) {
    tinygltf::Node building;
    building.name = "building";
    m_->nodes.push_back(building);
  }
  // Adds node under parent; its index.
  int Child(int parent, tinygltf::Node node) {
    m_->nodes.push_back(std::move(node));
    int id = static_cast<int>(m_->nodes.size() - 1);
    m_->nodes[parent].children.push_back(id);
    return id;
  }
  int Storey(int s) {
    auto it = storey_node_.find(s);
    if (it != storey_node_.end()) return it->second;
    tinygltf::Node n;
    n.name = "storey_" + std::to_string(s);
    return storey_node_[s] = Child(0, n);
  }
  void AddSpaceGroups(const std::vector<Element>& elements) {
    for (const Element& e : elements)
      if (e.cls == "room") {
        tinygltf::Node n;
        n.name = e.id + "_space_group";
        room_node_[e.id] = Child(Storey(e.storey), n);
      }
  }
  // A room's own node goes under its space group, an element under its
  // first room's group, else under its storey.
  int ParentOf(const Element& e) {
    int parent = Storey(e.storey);
    if (e.cls == "room") {
      parent = room_node_[e.id];
    } else if (!e.rooms.empty() && room_node_.count(e.rooms[0])) {
      parent = room_node_[e.rooms[0]];
    }
    return parent;
  }

 private:
  tinygltf::Model* m_;
  std::map<int, int> storey_node_;
  std::map<std::string, int> room_node_;
};

Value ElementExtras(const Element& e) {
  nlohmann::json extras = e.props;
  extras["id"] = e.id;
  extras["class"] = e.cls;
  extras["index"] = e.index;
  if (!e.host.empty()) extras["host"] = e.host;
  extras["rooms"] = e.rooms;
  return ToValue(extras);
}

// EXT_mesh_features: one feature id set from attribute 0 into property table 0.
Value FeatureIdsExtension() {
  Value::Object fid_set;
  fid_set["featureCount"] = Value(1);
  fid_set["attribute"] = Value(0);
  fid_set["propertyTable"] = Value(0);
  Value::Object features;
  features["featureIds"] = Value(Value::Array{Value(std::move(fid_set))});
  return Value(std::move(features));
}

// The element's mesh (positions in output axes, its index as feature id,
// its class's material); the mesh's index.
int AddElementMesh(tinygltf::Model* m, std::map<std::string, int>* materials, const Element& e,
                   const Eigen::Matrix3d& to_output) {
  std::vector<float> pos;
  std::vector<float> fid(e.mesh.vertices.size(), static_cast<float>(e.index));
  std::vector<uint32_t> idx;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> mn(3, inf), mx(3, -inf);
  for (const auto& v : e.mesh.vertices) {
    Eigen::Vector3d p = to_output * v;
    for (int k = 0; k < 3; ++k) {
      float c = static_cast<float>(p(k));
      pos.push_back(c);
      mn[k] = std::min(mn[k], double(c));
      mx[k] = std::max(mx[k], double(c));
    }
  }
  for (const auto& t : e.mesh.triangles)
    for (int k = 0; k < 3; ++k) idx.push_back(static_cast<uint32_t>(t(k)));
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] = AddAccessor(
      m, AddView(m, pos.data(), pos.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER),
      TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, e.mesh.vertices.size(), mn, mx);
  prim.attributes["_FEATURE_ID_0"] =
      AddAccessor(m, AddView(m, fid.data(), fid.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER),
                  TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR, fid.size());
  prim.indices =
      AddAccessor(m, AddView(m, idx.data(), idx.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER),
                  TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, idx.size());
  prim.material = MaterialFor(m, materials, e.cls);
  prim.extensions["EXT_mesh_features"] = FeatureIdsExtension();
  tinygltf::Mesh mesh;
  mesh.name = e.id;
  mesh.primitives.push_back(prim);
  m->meshes.push_back(mesh);
  return static_cast<int>(m->meshes.size() - 1);
}

// The metadata schema: class "element" with STRING properties id, class, host.
Value ElementSchema() {
  Value::Object string_type;
  string_type["type"] = Value(std::string("STRING"));
  Value::Object props;
  for (const char* name : {"id", "class", "host"}) props[name] = Value(string_type);
  Value::Object element_class;
  element_class["name"] = Value(std::string("Building element"));
  element_class["properties"] = Value(std::move(props));
  Value::Object classes_obj;
  classes_obj["element"] = Value(std::move(element_class));
  Value::Object schema;
  schema["id"] = Value(std::string("scan2bim"));
  schema["classes"] = Value(std::move(classes_obj));
  return Value(std::move(schema));
}

// EXT_structural_metadata: the property table, one row per element,
// indexed by feature id.
Value StructuralMetadata(tinygltf::Model* m, const std::vector<Element>& elements) {
  std::vector<std::string> ids, classes, hosts;
  for (const Element& e : elements) {
    ids.push_back(e.id);
    classes.push_back(e.cls);
    hosts.push_back(e.host);
  }
  Value schema = ElementSchema();
  Value::Object columns;
  columns["id"] = StringColumn(m, ids);
  columns["class"] = StringColumn(m, classes);
  columns["host"] = StringColumn(m, hosts);
  Value::Object table;
  table["name"] = Value(std::string("elements"));
  table["class"] = Value(std::string("element"));
  table["count"] = Value(static_cast<int>(std::max<size_t>(1, elements.size())));
  table["properties"] = Value(std::move(columns));
  Value::Object metadata;
  metadata["schema"] = std::move(schema);
  metadata["propertyTables"] = Value(Value::Array{Value(std::move(table))});
  return Value(std::move(metadata));
}

}  // namespace

void WriteGltf(const std::string& path, const std::vector<Element>& elements,
               const Eigen::Matrix3d& to_output, bool binary, const nlohmann::json& frame) {
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = std::string("scan2bim ") + SCAN2BIM_VERSION;
  if (!frame.is_null()) m.asset.extras = ToValue(nlohmann::json{{"scan2bim_frame", frame}});
  m.buffers.resize(1);
  m.extensionsUsed = {"EXT_mesh_features", "EXT_structural_metadata"};
  std::map<std::string, int> materials;
  NodeTree tree(&m);
  tree.AddSpaceGroups(elements);
  for (const Element& e : elements) {
    tinygltf::Node node;
    node.name = e.id;
    node.extras = ElementExtras(e);
    if (!e.mesh.empty()) node.mesh = AddElementMesh(&m, &materials, e, to_output);
    tree.Child(tree.ParentOf(e), node);
  }
  m.extensions["EXT_structural_metadata"] = StructuralMetadata(&m, elements);
  while (m.buffers[0].data.size() % 4) m.buffers[0].data.push_back(0);

  tinygltf::Scene scene;
  scene.name = "scan2bim";
  scene.nodes = {0};
  m.scenes.push_back(scene);
  m.defaultScene = 0;

  tinygltf::TinyGLTF writer;
  std::ostringstream os;
  if (!writer.WriteGltfSceneToStream(&m, os, !binary, binary))
    throw Error("write", path, "tinygltf could not serialise the model");
  const std::string bytes = os.str();
  WriteFileAtomically(path, "write", [&](std::ostream& out) { out << bytes; });
}

}  // namespace scan2bim
