// Mesh scene JSON: parsing and checks, selection helpers.
#include "internal/mesh_scene.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "internal/mesh_prepare.h"
#include "internal/scene_mesh.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/point_cloud.h"

namespace scan2bim::sim::internal {
namespace {

using nlohmann::json;
constexpr const char* kFormat = "scan2bim-mesh-scene";

class Reader {
 public:
  explicit Reader(const std::string& source) : source_(source) {}

  [[noreturn]] void Fail(const std::string& where, const std::string& cause) const {
    throw Error("simulate", source_, where.empty() ? cause : where + ": " + cause);
  }
  const json& Field(const json& j, const std::string& where, const char* key) const {
    auto it = j.find(key);
    if (it == j.end()) Fail(where, std::string("missing \"") + key + "\"");
    return *it;
  }
  const json& Array(const json& j, const std::string& where, const char* key) const {
    const json& a = Field(j, where, key);
    if (!a.is_array()) Fail(where, std::string("\"") + key + "\" must be an array");
    return a;
  }
  double Number(const json& v, const std::string& where) const {
    if (!v.is_number() || !std::isfinite(v.get<double>())) Fail(where, "expected a finite number");
    return v.get<double>();
  }
  double Number(const json& j, const std::string& where, const char* key) const {
    return Number(Field(j, where, key), where + "." + key);
  }
  std::optional<double> Optional(const json& j, const std::string& where, const char* key) const {
    auto it = j.find(key);
    if (it == j.end() || it->is_null()) return std::nullopt;
    return Number(*it, where + "." + key);
  }
  int Index(const json& v, const std::string& where, int lo, int hi) const {
    if (!v.is_number_integer() || v.get<int64_t>() < lo || v.get<int64_t>() >= hi)
      Fail(where,
           "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + ")");
    return v.get<int>();
  }
  std::string String(const json& j, const char* key) const {
    auto it = j.find(key);
    return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
  }
  Eigen::Vector2d Vec2(const json& v, const std::string& where) const {
    if (!v.is_array() || v.size() != 2) Fail(where, "expected [x, y]");
    return {Number(v[0], where), Number(v[1], where)};
  }
  Eigen::Vector3d Vec3(const json& v, const std::string& where) const {
    if (!v.is_array() || v.size() != 3) Fail(where, "expected [x, y, z]");
    return {Number(v[0], where), Number(v[1], where), Number(v[2], where)};
  }

 private:
  std::string source_;
};

void ReadGeometry(const Reader& r, const json& j, MeshScene* m) {
  const json& v = r.Array(j, "", "vertices");
  if (v.size() % 3) r.Fail("vertices", "length is not a multiple of 3");
  m->vertices.resize(v.size() / 3);
  for (size_t i = 0; i < v.size(); ++i) m->vertices[i / 3][i % 3] = r.Number(v[i], "vertices");
  const json& t = r.Array(j, "", "triangles");
  const json& tp = r.Array(j, "", "triangle_product");
  const json& tc = r.Array(j, "", "triangle_class");
  if (t.size() % 3 || tp.size() * 3 != t.size() || tc.size() != tp.size())
    r.Fail("triangles", "triangles, triangle_product and triangle_class sizes disagree");
  const int nv = static_cast<int>(m->vertices.size()), np = static_cast<int>(m->products.size());
  m->triangles.resize(tp.size());
  m->tri_product.resize(tp.size());
  m->tri_class.resize(tp.size());
  for (size_t i = 0; i < tp.size(); ++i) {
    for (int k = 0; k < 3; ++k) m->triangles[i][k] = r.Index(t[3 * i + k], "triangles", 0, nv);
    m->tri_product[i] = r.Index(tp[i], "triangle_product", 0, np);
    m->tri_class[i] = r.Index(tc[i], "triangle_class", 0, kNumPointClasses);
  }
}

int ClassCode(const Reader& r, const std::string& name, const std::string& where) {
  PointClass c;
  if (!ParsePointClass(name, &c)) r.Fail(where, "unknown class \"" + name + "\"");
  return static_cast<int>(c);
}

void ReadProducts(const Reader& r, const json& j, MeshScene* m) {
  for (const json& s : r.Array(j, "", "storeys"))
    m->storeys.push_back(
        {r.String(s, "name"), r.String(s, "global_id"), r.Number(s, "storeys", "elevation")});
  const json& ps = r.Array(j, "", "products");
  const int ns = static_cast<int>(m->storeys.size()), np = static_cast<int>(ps.size());
  for (size_t i = 0; i < ps.size(); ++i) {
    const json& p = ps[i];
    const std::string where = "products[" + std::to_string(i) + "]";
    MeshProduct q;
    q.ifc_class = r.String(p, "ifc_class");
    q.global_id = r.String(p, "global_id");
    q.name = r.String(p, "name");
    q.role = r.String(p, "role");
    q.storey = r.Index(r.Field(p, where, "storey"), where + ".storey", -1, ns);
    q.cls = ClassCode(r, r.String(p, "class"), where);
    q.parent = r.Index(r.Field(p, where, "parent"), where + ".parent", -1, np);
    m->products.push_back(q);
  }
}

void ReadRooms(const Reader& r, const json& j, MeshScene* m) {
  const json& rs = r.Array(j, "", "rooms");
  for (size_t i = 0; i < rs.size(); ++i) {
    const json& o = rs[i];
    const std::string where = "rooms[" + std::to_string(i) + "]";
    MeshRoom q;
    q.name = r.String(o, "name");
    if (q.name.empty()) r.Fail(where, "missing \"name\"");
    q.long_name = r.String(o, "long_name");
    q.global_id = r.String(o, "global_id");
    q.source = r.String(o, "source");
    q.storey = r.Index(r.Field(o, where, "storey"), where + ".storey", -1,
                       static_cast<int>(m->storeys.size()));
    q.floor_z = r.Number(o, where, "floor_z");
    q.ceiling_z = r.Number(o, where, "ceiling_z");
    q.top_z = r.Optional(o, where, "top_z").value_or(q.ceiling_z);
    q.area = r.Number(o, where, "area");
    q.volume = r.Number(o, where, "volume");
    for (const json& p : r.Array(o, where, "polygon"))
      q.polygon.push_back(r.Vec2(p, where + ".polygon"));
    const json& f = r.Array(o, where, "footprint");
    if (f.size() % 6 || f.empty())
      r.Fail(where, "\"footprint\" must hold 2D triangles (6 numbers each)");
    for (size_t k = 0; k < f.size(); k += 6) {
      std::array<Eigen::Vector2d, 3> t;
      for (int c = 0; c < 3; ++c)
        t[c] = {r.Number(f[k + 2 * c], where), r.Number(f[k + 2 * c + 1], where)};
      q.footprint.push_back(t);
    }
    if (!(q.top_z > q.floor_z)) r.Fail(where, "top_z must be above floor_z");
    m->rooms.push_back(q);
  }
}

void ReadOpenings(const Reader& r, const json& j, const char* key, MeshScene* m) {
  const bool doors = std::string(key) == "doors";
  const int np = static_cast<int>(m->products.size()), ns = static_cast<int>(m->storeys.size());
  for (size_t i = 0; i < r.Array(j, "", key).size(); ++i) {
    const json& o = j[key][i];
    const std::string where = std::string(key) + "[" + std::to_string(i) + "]";
    MeshOpening q;
    q.product = r.Index(r.Field(o, where, "product"), where + ".product", 0, np);
    q.storey = r.Index(r.Field(o, where, "storey"), where + ".storey", -1, ns);
    q.host = r.Index(r.Field(o, where, "host"), where + ".host", -1, np);
    q.overall_width = r.Optional(o, where, "overall_width");
    q.overall_height = r.Optional(o, where, "overall_height");
    auto ov = o.find("opening");
    if (ov != o.end() && !ov->is_null())
      for (const json& p : *ov) q.opening.push_back(r.Vec3(p, where + ".opening"));
    if (o.contains("glass_parts"))
      q.glass_parts = r.Index(o["glass_parts"], where + ".glass_parts", 0, 1 << 20);
    const std::string state = r.String(o, "state");
    if (!doors && !state.empty()) r.Fail(where, "windows have no \"state\"");
    if (state == "open")
      q.state = DoorState::kOpen;
    else if (state == "closed")
      q.state = DoorState::kClosed;
    else if (!state.empty())
      r.Fail(where, "\"state\" must be open or closed, not \"" + state + "\"");
    (doors ? m->doors : m->windows).push_back(q);
  }
}

}  // namespace

bool IsMeshSceneJson(const json& j) {
  return j.is_object() && j.contains("format") && j["format"] == kFormat;
}

std::vector<int> MeshScene::SelectedRooms() const {
  std::vector<int> out, with_station;
  for (size_t i = 0; i < rooms.size(); ++i) {
    if (storey >= 0 && rooms[i].storey != storey) continue;
    out.push_back(static_cast<int>(i));
    if (std::binary_search(station_rooms.begin(), station_rooms.end(), static_cast<int>(i)))
      with_station.push_back(static_cast<int>(i));
  }
  return with_station.empty() ? out : with_station;
}

DoorState MeshScene::DoorStateOf(size_t i) const {
  if (doors[i].state) return *doors[i].state;
  if (door_state == "closed") return DoorState::kClosed;
  if (door_state != "mixed") return DoorState::kOpen;
  // Mixed: about one door in three closed, chosen by a hash of its GlobalId and the seed.
  uint64_t h = 1469598103934665603ull ^ door_seed;
  for (char c : products[doors[i].product].global_id + std::to_string(i))
    h = (h ^ uint8_t(c)) * 1099511628211ull;
  return (h >> 33) % 3 == 0 ? DoorState::kClosed : DoorState::kOpen;
}

int FindStorey(const MeshScene& m, const std::string& which) {
  for (size_t i = 0; i < m.storeys.size(); ++i)
    if (m.storeys[i].name == which) return static_cast<int>(i);
  char* end = nullptr;
  const long k = std::strtol(which.c_str(), &end, 10);
  if (!which.empty() && *end == '\0' && k >= 0 && k < static_cast<long>(m.storeys.size()))
    return static_cast<int>(k);
  std::string names;
  for (size_t i = 0; i < m.storeys.size(); ++i)
    names += (i ? ", " : "") + std::to_string(i) + " \"" + m.storeys[i].name + "\"";
  throw Error("simulate", m.source_file, "no storey \"" + which + "\" (storeys: " + names + ")");
}

Scene MeshSceneFromJson(const json& j, const std::string& source) {
  Reader r(source);
  static const std::set<std::string> keys = {"format",
                                             "version",
                                             "name",
                                             "description",
                                             "source",
                                             "units",
                                             "up",
                                             "door_state",
                                             "ifc_counts",
                                             "stats",
                                             "storeys",
                                             "products",
                                             "rooms",
                                             "skipped_spaces",
                                             "doors",
                                             "windows",
                                             "vertices",
                                             "triangles",
                                             "triangle_product",
                                             "triangle_class",
                                             "warnings",
                                             "stations",
                                             "simulate",
                                             "storey"};
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!keys.count(it.key())) r.Fail("scene", "unknown key \"" + it.key() + "\"");
  if (j.value("version", 0) != 1) r.Fail("scene", "unsupported mesh scene version (expected 1)");
  if (j.value("units", "m") != "m" || j.value("up", "z") != "z")
    r.Fail("scene", "units must be m and up z");
  auto m = std::make_shared<MeshScene>();
  m->name = j.value("name", "mesh");
  if (j.contains("source") && j["source"].is_object()) {
    m->source_file = j["source"].value("file", "");
    m->schema = j["source"].value("schema", "");
  }
  m->door_state = j.value("door_state", "open");
  if (m->door_state != "open" && m->door_state != "closed" && m->door_state != "mixed")
    r.Fail("door_state", "must be open, closed or mixed");
  if (j.contains("warnings") && j["warnings"].is_array()) m->warnings = j["warnings"];
  ReadProducts(r, j, m.get());
  ReadGeometry(r, j, m.get());
  ReadRooms(r, j, m.get());
  ReadOpenings(r, j, "doors", m.get());
  ReadOpenings(r, j, "windows", m.get());
  if (j.contains("storey")) {
    const json& s = j["storey"];
    m->storey = FindStorey(*m, s.is_string() ? s.get<std::string>() : s.dump());
  }
  PrepareSurfaces(m.get());

  Scene scene;
  scene.name = m->name;
  if (j.contains("stations")) scene.stations = ParseStationsJson(j["stations"], source);
  if (j.contains("simulate")) scene.simulate = ParseSimulateJson(j["simulate"], source);
  if (scene.stations.empty()) scene.stations = DefaultStations(*m);
  scene.mesh = m;
  return scene;
}

}  // namespace scan2bim::sim::internal
