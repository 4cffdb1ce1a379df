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
  auto to_c = [&](const Eigen::Vector3d& q) { return c.ToWorking(own.FromWorking(q)); };
  std::map<std::string, int> wall_of, room_of, opening_of;
  for (const json& e : r["elements"]) {
    const std::string cls = e["class"], id = e["id"];
    if (cls == "room") room_of[id] = static_cast<int>(room_of.size());
  }
  for (const json& e : r["elements"]) {
    const std::string cls = e["class"], id = e["id"];
    if (cls == "wall") {
      Wall w;
      const std::vector<Eigen::Vector2d> axis = Poly(e["axis_xy"]);
      const double b = e["bottom_z"], t = e["top_z"];
      const Eigen::Vector3d s = to_c({axis[0].x(), axis[0].y(), b});
      const Eigen::Vector3d en = to_c({axis[1].x(), axis[1].y(), b});
      w.start = s.head<2>();
      w.end = en.head<2>();
      w.bottom_z = s.z();
      w.top_z = s.z() + (t - b) * 1.0;
      w.normal = (c.rotation * V3(e["normal"])).head<2>().normalized();
      w.thickness_m = e["thickness"];
      w.thickness_measured = e.value("thickness_measured", false);
      w.face_length_m = e.value("face_length", w.length());
      for (const json& rid : e["rooms"]) w.rooms.push_back(room_of.at(rid.get<std::string>()));
      wall_of[id] = static_cast<int>(m.walls.size());
      m.walls.push_back(std::move(w));
    } else if (cls == "door" || cls == "window") {
      Opening o;
      o.cls = cls == "door" ? PointClass::kDoor : PointClass::kWindow;
      o.center = to_c(V3(e["center_working"]));
      o.width_m = e["width"];
      o.height_m = e["height"];
      o.bottom_m = e["bottom"];
      o.state = e.value("state", std::string("open"));
      o.parts = e.value("parts", 1);
      o.host_wall = wall_of.at(e["host"].get<std::string>());
      opening_of[id] = static_cast<int>(m.openings.size());
      m.openings.push_back(std::move(o));
    } else if (cls == "floor" || cls == "ceiling") {
      Slab s;
      s.cls = cls == "floor" ? PointClass::kFloor : PointClass::kCeiling;
      const double z = e["z"];
      for (const Eigen::Vector2d& p : Poly(e["polygon"])) {
        const Eigen::Vector3d q = to_c({p.x(), p.y(), z});
        s.polygon.push_back(q.head<2>());
        s.z = q.z();
      }
      if (!e["rooms"].empty()) s.room = room_of.at(e["rooms"][0].get<std::string>());
      m.slabs.push_back(std::move(s));
    } else if (cls == "room") {
      Room room;
      room.name = e.value("name", id);
      const double f = e["floor_z"], ce = e["ceiling_z"];
      for (const Eigen::Vector2d& p : Poly(e["polygon"])) {
        const Eigen::Vector3d q = to_c({p.x(), p.y(), f});
        room.footprint.push_back(q.head<2>());
        room.floor_z = q.z();
      }
      room.ceiling_z = room.floor_z + (ce - f);
      room.area_m2 = e["area"];
      room.volume_m3 = e["volume"];
      for (const json& d : e.value("doors", json::array()))  // openings come before rooms
        if (opening_of.count(d.get<std::string>()))
          room.doors.push_back(opening_of[d.get<std::string>()]);
      m.rooms.push_back(std::move(room));
    }
  }
  for (const json& l : r.value("room_graph", json::array())) {
    RoomLink link;
    link.a = room_of.at(l["a"].get<std::string>());
    link.b = room_of.at(l["b"].get<std::string>());
    if (!l["door"].is_null()) link.opening = opening_of.at(l["door"].get<std::string>());
    m.room_links.push_back(link);
  }
  ReadCore(r, c, &part);
  return part;
}

}  // namespace scan2bim
