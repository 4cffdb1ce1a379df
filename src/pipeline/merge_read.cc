// merge: a part's report.json read back into a BuildingModel in the common frame.
#include <filesystem>
#include <fstream>
#include <map>

#include "scan2bim/core/error.h"
#include "scan2bim/core/math.h"
#include "scan2bim/pipeline/merge.h"

namespace scan2bim {
namespace {

using nlohmann::json;

Eigen::Vector3d V3(const json& j) {
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

std::vector<Eigen::Vector2d> Poly(const json& j) {
  std::vector<Eigen::Vector2d> out;
  for (const json& p : j) out.emplace_back(p[0].get<double>(), p[1].get<double>());
  return out;
}

Frame ReadFrame(const json& fr) {
  Frame f;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) f.rotation(i, k) = fr["rotation_to_working"][i][k].get<double>();
  f.scale = fr["scale_to_m"].get<double>();
  f.translation = V3(fr["translation_to_working_m"]);
  f.units = fr.value("units", std::string("m"));
  f.up_axis = fr.value("up_axis", std::string("z"));
  if (fr.contains("up")) f.up_in_file = V3(fr["up"]);
  f.manhattan_found = fr.value("manhattan_found", false);
  f.manhattan_deg = fr.value("manhattan_deg", 0.0);
  return f;
}

json ReadJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("merge", path, "cannot open (is this a convert output directory?)");
  try {
    return json::parse(in);
  } catch (const std::exception& e) {
    throw Error("merge", path, std::string("not JSON: ") + e.what());
  }
}

// The part's core box from the split manifest beside its input, mapped so
// that InCore tests common-frame points (the manifest is in split's frame).
void ReadCore(const json& report, const Frame& common, PartModel* part) {
  namespace fs = std::filesystem;
  const fs::path input = report["input"].value("path", std::string());
  const fs::path manifest = input.parent_path() / "parts.json";
  if (input.empty() || !fs::exists(manifest)) return;
  const json m = ReadJson(manifest.string());
  for (const json& p : m["parts"]) {
    if (p["name"] != input.stem().string()) continue;
    for (int a = 0; a < 3; ++a) {
      part->core_min[a] =
          p["core_min_working"][a].is_null() ? -kInf : p["core_min_working"][a].get<double>();
      part->core_max[a] =
          p["core_max_working"][a].is_null() ? kInf : p["core_max_working"][a].get<double>();
    }
    part->split_frame = ReadFrame(m["frame"]);
    part->common_frame = common;
    part->has_core = true;
  }
}

// A part report's elements into the common frame, with the ids resolved to
// indices as they are read (walls before openings before rooms, as listed).
struct PartReader {
  const Frame& own;
  const Frame& common;
  std::map<std::string, int> wall_of, room_of, opening_of;
  Eigen::Vector3d ToCommon(const Eigen::Vector3d& q) const {
    return common.ToWorking(own.FromWorking(q));
  }

  Wall WallOf(const json& e) const {
    Wall w;
    const std::vector<Eigen::Vector2d> axis = Poly(e["axis_xy"]);
    const double b = e["bottom_z"], t = e["top_z"];
    const Eigen::Vector3d s = ToCommon({axis[0].x(), axis[0].y(), b});
    const Eigen::Vector3d en = ToCommon({axis[1].x(), axis[1].y(), b});
    w.start = s.head<2>();
    w.end = en.head<2>();
    w.bottom_z = s.z();
    w.top_z = s.z() + (t - b);
    w.normal = (common.rotation * V3(e["normal"])).head<2>().normalized();
    w.thickness_m = e["thickness"];
    w.thickness_measured = e.value("thickness_measured", false);
    w.face_length_m = e.value("face_length", w.length());
    for (const json& rid : e["rooms"]) w.rooms.push_back(room_of.at(rid.get<std::string>()));
    return w;
  }

  Opening OpeningOf(const json& e, const std::string& cls) const {
    Opening o;
    o.cls = cls == "door" ? PointClass::kDoor : PointClass::kWindow;
    o.center = ToCommon(V3(e["center_working"]));
    o.width_m = e["width"];
    o.height_m = e["height"];
    o.bottom_m = e["bottom"];
    o.state = e.value("state", std::string("open"));
    o.parts = e.value("parts", 1);
    o.host_wall = wall_of.at(e["host"].get<std::string>());
    return o;
  }

  Slab SlabOf(const json& e, const std::string& cls) const {
    Slab s;
    s.cls = cls == "floor" ? PointClass::kFloor : PointClass::kCeiling;
    const double z = e["z"];
    for (const Eigen::Vector2d& p : Poly(e["polygon"])) {
      const Eigen::Vector3d q = ToCommon({p.x(), p.y(), z});
      s.polygon.push_back(q.head<2>());
      s.z = q.z();
    }
    if (!e["rooms"].empty()) s.room = room_of.at(e["rooms"][0].get<std::string>());
    return s;
  }

  Room RoomOf(const json& e, const std::string& id) const {
    Room room;
    room.name = e.value("name", id);
    const double f = e["floor_z"], ce = e["ceiling_z"];
    for (const Eigen::Vector2d& p : Poly(e["polygon"])) {
      const Eigen::Vector3d q = ToCommon({p.x(), p.y(), f});
      room.footprint.push_back(q.head<2>());
      room.floor_z = q.z();
    }
    room.ceiling_z = room.floor_z + (ce - f);
    room.area_m2 = e["area"];
    room.volume_m3 = e["volume"];
    for (const json& d : e.value("doors", json::array())) {  // openings come before rooms
      auto it = opening_of.find(d.get<std::string>());
      if (it != opening_of.end()) room.doors.push_back(it->second);
    }
    return room;
  }

  RoomLink LinkOf(const json& l) const {
    RoomLink link;
    link.a = room_of.at(l["a"].get<std::string>());
    link.b = room_of.at(l["b"].get<std::string>());
    if (!l["door"].is_null()) link.opening = opening_of.at(l["door"].get<std::string>());
    return link;
  }
};

}  // namespace

bool PartModel::InCore(const Eigen::Vector3d& q) const {
  if (!has_core) return true;
  const Eigen::Vector3d s = split_frame.ToWorking(common_frame.FromWorking(q));
  return (s.array() >= core_min.array()).all() && (s.array() <= core_max.array()).all();
}

PartModel ReadPartModel(const std::string& dir, const Frame* common) {
  PartModel part;
  part.dir = dir;
  const std::string path = (std::filesystem::path(dir) / "report.json").string();
  part.report = ReadJson(path);
  const json& r = part.report;
  if (!r.contains("frame") || !r.contains("elements"))
    throw Error("merge", path, "no frame or elements: not a scan2bim convert report");
  const Frame own = ReadFrame(r["frame"]);
  const Frame& c = common ? *common : own;
  BuildingModel& m = part.model;
  m.frame = c;
  PartReader reader{own, c, {}, {}, {}};
  for (const json& e : r["elements"]) {
    const std::string cls = e["class"], id = e["id"];
    if (cls == "room") reader.room_of[id] = static_cast<int>(reader.room_of.size());
  }
  for (const json& e : r["elements"]) {
    const std::string cls = e["class"], id = e["id"];
    if (cls == "wall") {
      reader.wall_of[id] = static_cast<int>(m.walls.size());
      m.walls.push_back(reader.WallOf(e));
    } else if (cls == "door" || cls == "window") {
      Opening o = reader.OpeningOf(e, cls);
      reader.opening_of[id] = static_cast<int>(m.openings.size());
      m.openings.push_back(std::move(o));
    } else if (cls == "floor" || cls == "ceiling") {
      m.slabs.push_back(reader.SlabOf(e, cls));
    } else if (cls == "room") {
      m.rooms.push_back(reader.RoomOf(e, id));
    }
  }
  for (const json& l : r.value("room_graph", json::array()))
    m.room_links.push_back(reader.LinkOf(l));
  ReadCore(r, c, &part);
  return part;
}

}  // namespace scan2bim
