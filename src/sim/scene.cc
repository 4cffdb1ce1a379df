// Scene JSON: parsing with validation and loading (serialisation in
// scene_json.cc).
#include "scan2bim/sim/scene.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "internal/mesh_scene.h"
#include "internal/polygon.h"
#include "internal/scene_mesh.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/options.h"
#include "scan2bim/sim/simulate.h"

namespace scan2bim::sim {
namespace {

using nlohmann::json;

class Parser {
 public:
  explicit Parser(const std::string& source) : source_(source) {}

  [[noreturn]] void Fail(const std::string& where, const std::string& cause) const {
    throw Error("simulate", source_, where.empty() ? cause : where + ": " + cause);
  }

  void CheckKeys(const json& j, const std::string& where, const std::set<std::string>& keys) const {
    if (!j.is_object()) Fail(where, "expected a JSON object");
    for (auto it = j.begin(); it != j.end(); ++it)
      if (!keys.count(it.key())) Fail(where, "unknown key \"" + it.key() + "\"");
  }

  double Number(const json& j, const std::string& where, const char* key, double def,
                bool required = false) const {
    auto it = j.find(key);
    if (it == j.end()) {
      if (required) Fail(where, std::string("missing \"") + key + "\"");
      return def;
    }
    if (!it->is_number()) Fail(where, std::string("\"") + key + "\" must be a number");
    double v = it->get<double>();
    if (!std::isfinite(v)) Fail(where, std::string("\"") + key + "\" must be finite");
    return v;
  }

  double Positive(const json& j, const std::string& where, const char* key, double def) const {
    double v = Number(j, where, key, def);
    if (!(v > 0)) Fail(where, std::string("\"") + key + "\" must be > 0");
    return v;
  }

  std::string String(const json& j, const std::string& where, const char* key,
                     const std::string& def) const {
    auto it = j.find(key);
    if (it == j.end()) return def;
    if (!it->is_string()) Fail(where, std::string("\"") + key + "\" must be a string");
    return it->get<std::string>();
  }

  std::vector<double> Numbers(const json& j, const std::string& where, size_t n) const {
    if (!j.is_array() || (n && j.size() != n))
      Fail(where, n ? "expected an array of " + std::to_string(n) + " numbers"
                    : std::string("expected an array of numbers"));
    std::vector<double> v;
    for (const json& x : j) {
      if (!x.is_number()) Fail(where, "expected numbers");
      v.push_back(x.get<double>());
      if (!std::isfinite(v.back())) Fail(where, "non-finite number");
    }
    return v;
  }

  Eigen::Vector2d Vec2(const json& j, const std::string& where, const char* key) const {
    auto it = j.find(key);
    if (it == j.end()) Fail(where, std::string("missing \"") + key + "\"");
    auto v = Numbers(*it, where + "." + key, 2);
    return Eigen::Vector2d(v[0], v[1]);
  }

  Eigen::Vector3d Vec3(const json& j, const std::string& where, const char* key) const {
    auto it = j.find(key);
    if (it == j.end()) Fail(where, std::string("missing \"") + key + "\"");
    auto v = Numbers(*it, where + "." + key, 3);
    return Eigen::Vector3d(v[0], v[1], v[2]);
  }

  const json& Array(const json& j, const char* key, const json& empty) const {
    auto it = j.find(key);
    if (it == j.end()) return empty;
    if (!it->is_array()) Fail("", std::string("\"") + key + "\" must be an array");
    return *it;
  }

 private:
  std::string source_;
};

// Rejects unknown option names and bad values in the scene's "simulate" object.
class OptionKeyCollector {
 public:
  std::set<std::string> names;
  template <class T>
  void operator()(const char* name, T&, const Range&, const char*) {
    names.insert(name);
  }
};

}  // namespace

namespace internal {

std::vector<SceneStation> ParseStationsJson(const json& stations, const std::string& source) {
  Parser p(source);
  if (!stations.is_array()) p.Fail("", "\"stations\" must be an array");
  std::vector<SceneStation> out;
  for (size_t i = 0; i < stations.size(); ++i) {
    const json& st = stations[i];
    std::string where = "stations[" + std::to_string(i) + "]";
    p.CheckKeys(st, where, {"position", "yaw_deg", "kinect_pan_deg", "kinect_tilt_deg"});
    SceneStation station;
    station.position = p.Vec3(st, where, "position");
    station.yaw_deg = p.Number(st, where, "yaw_deg", 0.0);
    if (st.count("kinect_pan_deg"))
      station.kinect_pan_deg = p.Numbers(st["kinect_pan_deg"], where + ".kinect_pan_deg", 0);
    if (st.count("kinect_tilt_deg"))
      station.kinect_tilt_deg = p.Numbers(st["kinect_tilt_deg"], where + ".kinect_tilt_deg", 0);
    out.push_back(station);
  }
  return out;
}

json ParseSimulateJson(const json& o, const std::string& source) {
  Parser p(source);
  if (!o.is_object()) p.Fail("simulate", "expected a JSON object of simulate options");
  SimulateOptions opts;
  OptionKeyCollector keys;
  VisitOptions(opts, keys);
  p.CheckKeys(o, "simulate", keys.names);
  try {
    JsonOptionReader reader(o);
    VisitOptions(opts, reader);
  } catch (const json::exception& e) {
    p.Fail("simulate", std::string("bad option value: ") + e.what());
  }
  return o;
}

}  // namespace internal

namespace {

std::vector<SceneRoom> ParseRooms(Parser& p, const json& rooms) {
  if (rooms.empty()) p.Fail("", "the scene has no rooms");
  std::vector<SceneRoom> out;
  std::set<std::string> names;
  for (size_t i = 0; i < rooms.size(); ++i) {
    const json& r = rooms[i];
    std::string where = "rooms[" + std::to_string(i) + "]";
    p.CheckKeys(r, where, {"name", "polygon", "floor_z", "ceiling_z"});
    SceneRoom room;
    room.name = p.String(r, where, "name", "room_" + std::to_string(i));
    where += " (" + room.name + ")";
    if (!names.insert(room.name).second) p.Fail(where, "duplicate room name");
    auto it = r.find("polygon");
    if (it == r.end() || !it->is_array()) p.Fail(where, "missing \"polygon\" array");
    for (const json& v : *it) {
      auto xy = p.Numbers(v, where + ".polygon", 2);
      room.polygon.emplace_back(xy[0], xy[1]);
    }
    room.floor_z = p.Number(r, where, "floor_z", room.floor_z);
    room.ceiling_z = p.Number(r, where, "ceiling_z", room.ceiling_z);
    out.push_back(room);
  }
  return out;
}

std::vector<SceneDoor> ParseDoors(Parser& p, const json& doors) {
  std::vector<SceneDoor> out;
  for (size_t i = 0; i < doors.size(); ++i) {
    const json& d = doors[i];
    std::string where = "doors[" + std::to_string(i) + "]";
    p.CheckKeys(d, where,
                {"at", "width_m", "height_m", "state", "recess_m", "ajar_angle_deg", "bottom_m",
                 "room", "lining_m"});
    SceneDoor door;
    door.at = p.Vec2(d, where, "at");
    door.width_m = p.Positive(d, where, "width_m", door.width_m);
    door.height_m = p.Positive(d, where, "height_m", door.height_m);
    std::string state = p.String(d, where, "state", "open");
    if (state == "open")
      door.state = DoorState::kOpen;
    else if (state == "closed")
      door.state = DoorState::kClosed;
    else if (state == "ajar")
      door.state = DoorState::kAjar;
    else
      p.Fail(where, "\"state\" must be open, closed or ajar, not \"" + state + "\"");
    door.recess_m = p.Number(d, where, "recess_m", door.recess_m);
    door.ajar_angle_deg = p.Number(d, where, "ajar_angle_deg", door.ajar_angle_deg);
    door.bottom_m = p.Number(d, where, "bottom_m", door.bottom_m);
    door.room = p.String(d, where, "room", "");
    door.lining_m = p.Number(d, where, "lining_m", door.lining_m);
    out.push_back(door);
  }
  return out;
}

std::vector<SceneWindow> ParseWindows(Parser& p, const json& windows) {
  std::vector<SceneWindow> out;
  for (size_t i = 0; i < windows.size(); ++i) {
    const json& w = windows[i];
    std::string where = "windows[" + std::to_string(i) + "]";
    p.CheckKeys(w, where,
                {"at", "width_m", "height_m", "sill_m", "frame_m", "mullions", "room",
                 "frame_depth_m", "frame_offset_m", "sill_depth_m", "sill_thickness_m"});
    SceneWindow win;
    win.at = p.Vec2(w, where, "at");
    win.width_m = p.Positive(w, where, "width_m", win.width_m);
    win.height_m = p.Positive(w, where, "height_m", win.height_m);
    win.sill_m = p.Number(w, where, "sill_m", win.sill_m);
    win.frame_m = p.Number(w, where, "frame_m", win.frame_m);
    double m = p.Number(w, where, "mullions", win.mullions);
    if (m < 0 || m != std::floor(m) || m > 100)
      p.Fail(where, "\"mullions\" must be an integer >= 0");
    win.mullions = static_cast<int>(m);
    win.room = p.String(w, where, "room", "");
    win.frame_depth_m = p.Number(w, where, "frame_depth_m", win.frame_depth_m);
    win.frame_offset_m = p.Number(w, where, "frame_offset_m", win.frame_offset_m);
    win.sill_depth_m = p.Number(w, where, "sill_depth_m", win.sill_depth_m);
    win.sill_thickness_m = p.Number(w, where, "sill_thickness_m", win.sill_thickness_m);
    out.push_back(win);
  }
  return out;
}

std::vector<SceneBox> ParseBoxes(Parser& p, const json& boxes) {
  std::vector<SceneBox> out;
  for (size_t i = 0; i < boxes.size(); ++i) {
    const json& b = boxes[i];
    std::string where = "boxes[" + std::to_string(i) + "]";
    p.CheckKeys(b, where, {"min", "max", "yaw_deg", "name"});
    SceneBox box;
    box.min = p.Vec3(b, where, "min");
    box.max = p.Vec3(b, where, "max");
    box.yaw_deg = p.Number(b, where, "yaw_deg", 0.0);
    box.name = p.String(b, where, "name", "");
    out.push_back(box);
  }
  return out;
}

}  // namespace

Scene SceneFromJson(const json& j, const std::string& source) {
  if (internal::IsMeshSceneJson(j)) return internal::MeshSceneFromJson(j, source);
  Parser p(source);
  p.CheckKeys(j, "scene",
              {"name", "wall_thickness_m", "rooms", "doors", "windows", "boxes", "stations",
               "simulate", "description"});
  Scene s;
  s.name = p.String(j, "scene", "name", s.name);
  s.wall_thickness_m = p.Positive(j, "scene", "wall_thickness_m", s.wall_thickness_m);
  const json empty = json::array();
  s.rooms = ParseRooms(p, p.Array(j, "rooms", empty));
  s.doors = ParseDoors(p, p.Array(j, "doors", empty));
  s.windows = ParseWindows(p, p.Array(j, "windows", empty));
  s.boxes = ParseBoxes(p, p.Array(j, "boxes", empty));
  s.stations = internal::ParseStationsJson(p.Array(j, "stations", empty), source);
  if (j.count("simulate")) s.simulate = internal::ParseSimulateJson(j["simulate"], source);

  ValidateScene(s, source);
  return s;
}

void ValidateScene(const Scene& s, const std::string& source) {
  if (s.mesh) return;  // checked when parsed (MeshSceneFromJson)
  auto fail = [&](const std::string& cause) { throw Error("simulate", source, cause); };
  if (!(s.wall_thickness_m > 0) || !std::isfinite(s.wall_thickness_m))
    fail("wall_thickness_m must be > 0");
  if (s.rooms.empty()) fail("the scene has no rooms");
  for (size_t i = 0; i < s.rooms.size(); ++i) {
    const SceneRoom& r = s.rooms[i];
    std::string where = "room " + std::to_string(i) + " (" + r.name + "): ";
    std::string problem = internal::PolygonProblem(r.polygon);
    if (!problem.empty()) fail(where + problem);
    if (!(r.ceiling_z > r.floor_z)) fail(where + "ceiling_z must be above floor_z");
  }
  for (size_t i = 0; i < s.boxes.size(); ++i) {
    const SceneBox& b = s.boxes[i];
    if (!(b.max.array() > b.min.array()).all())
      fail("box " + std::to_string(i) + ": max must exceed min on every axis");
  }
  for (size_t i = 0; i < s.windows.size(); ++i) {
    const SceneWindow& w = s.windows[i];
    if (w.frame_m < 0 || 2 * w.frame_m >= std::min(w.width_m, w.height_m))
      fail("window " + std::to_string(i) + ": frame_m must be >= 0 and < half the opening");
    if ((w.mullions + 2) * w.frame_m >= w.width_m)
      fail("window " + std::to_string(i) + ": mullions and frame do not fit in width_m");
    if (w.frame_depth_m < 0 || w.frame_depth_m > s.wall_thickness_m)
      fail("window " + std::to_string(i) + ": frame_depth_m must be in [0, wall_thickness_m]");
    if (w.frame_offset_m >= 0 && w.frame_offset_m + w.frame_depth_m > s.wall_thickness_m)
      fail("window " + std::to_string(i) + ": frame_offset_m + frame_depth_m exceed the wall");
    if (w.sill_depth_m < 0 || !(w.sill_thickness_m > 0) || w.sill_thickness_m >= 0.5 * w.height_m)
      fail("window " + std::to_string(i) +
           ": sill_depth_m must be >= 0, sill_thickness_m in (0, height/2)");
  }
  for (size_t i = 0; i < s.doors.size(); ++i) {
    const SceneDoor& d = s.doors[i];
    if (d.recess_m < 0 || d.recess_m >= s.wall_thickness_m)
      fail("door " + std::to_string(i) + ": recess_m must be in [0, wall_thickness_m)");
    if (d.lining_m < 0 || 4 * d.lining_m >= d.width_m)
      fail("door " + std::to_string(i) + ": lining_m must be in [0, width_m / 4)");
  }
  // Host faces of openings (throws when a door or window is not on a wall).
  internal::ResolveOpenings(s, source);
}

Scene LoadScene(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("simulate", path, "cannot open scene file");
  json j;
  try {
    in >> j;
  } catch (const json::exception& e) {
    throw Error("simulate", path, std::string("invalid JSON: ") + e.what());
  }
  return SceneFromJson(j, path);
}

void SimulateOptions::Check() const {
  CheckOptionRanges("simulate", *this);
  auto fail = [](const std::string& c) { throw Error("simulate", "", c); };
  if (!(tls_min_elevation_deg < tls_max_elevation_deg))
    fail("tls_min_elevation_deg must be < tls_max_elevation_deg");
  if (!(kinect_max_range_m > kinect_min_range_m))
    fail("kinect_max_range_m must exceed kinect_min_range_m");
  if (stations.find_first_not_of("0123456789, ") != std::string::npos)
    fail("stations must be comma-separated station indices, not \"" + stations + "\"");
}

}  // namespace scan2bim::sim
