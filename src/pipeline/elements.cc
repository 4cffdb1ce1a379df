#include "scan2bim/pipeline/elements.h"

#include <cmath>
#include <cstdio>
#include <map>

namespace scan2bim {
namespace {

std::string Name(const char* cls, int n) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%s_%03d", cls, n);
  return buf;
}

nlohmann::json Vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json Polygon(const std::vector<Eigen::Vector2d>& poly) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& p : poly) j.push_back({p.x(), p.y()});
  return j;
}

// Storeys by floor level: levels closer than 1 m are one storey.
std::vector<double> StoreyLevels(const BuildingModel& m) {
  std::vector<double> z;
  for (const Room& r : m.rooms) z.push_back(r.floor_z);
  if (z.empty())
    for (const Wall& w : m.walls) z.push_back(w.bottom_z);
  std::sort(z.begin(), z.end());
  std::vector<double> levels;
  for (double v : z)
    if (levels.empty() || v - levels.back() > 1.0) levels.push_back(v);
  return levels;
}

int StoreyOf(const std::vector<double>& levels, double z) {
  int s = 0;
  for (size_t i = 0; i < levels.size(); ++i)
    if (z >= levels[i] - 0.5) s = static_cast<int>(i);
  return s;
}

// Ids of the openings as ListElements names them ("" for unhosted ones).
std::vector<std::string> OpeningIds(const BuildingModel& m) {
  std::vector<std::string> ids(m.openings.size());
  int doors = 0, windows = 0;
  for (size_t k = 0; k < m.openings.size(); ++k) {
    const Opening& o = m.openings[k];
    if (o.host_wall < 0) continue;
    bool door = o.cls == PointClass::kDoor;
    ids[k] = Name(door ? "door" : "window", door ? doors++ : windows++);
  }
  return ids;
}

}  // namespace

nlohmann::json RoomGraph(const BuildingModel& m) {
  const std::vector<std::string> opening_ids = OpeningIds(m);
  nlohmann::json links = nlohmann::json::array();
  for (const RoomLink& l : m.room_links) {
    nlohmann::json j = {{"a", Name("room", l.a)}, {"b", Name("room", l.b)}};
    j["door"] = l.opening >= 0 && !opening_ids[l.opening].empty()
                    ? nlohmann::json(opening_ids[l.opening])
                    : nlohmann::json(nullptr);
    links.push_back(j);
  }
  return links;
}

ElementIndex IndexElements(const BuildingModel& m) {
  ElementIndex ix;
  int next = 0;
  for (size_t i = 0; i < m.walls.size(); ++i) ix.wall.push_back(next++);
  for (size_t i = 0; i < m.slabs.size(); ++i) ix.slab.push_back(next++);
  for (size_t i = 0; i < m.openings.size(); ++i)
    ix.opening.push_back(m.openings[i].host_wall >= 0 ? next++ : -1);
  for (size_t i = 0; i < m.rooms.size(); ++i) ix.room.push_back(next++);
  return ix;
}

namespace {

// What every element's listing needs: the frame back to the input's axes,
// the storey levels and the rooms' and openings' ids.
struct ListContext {
  const BuildingModel& m;
  std::vector<double> levels;
  std::vector<std::string> room_ids, opening_ids;
  nlohmann::json ToInput(const Eigen::Vector3d& p) const { return Vec3(m.frame.FromWorking(p)); }
};

Element WallElement(const ListContext& c, size_t i) {
  const Wall& w = c.m.walls[i];
  Element e;
  e.id = Name("wall", i);
  e.cls = "wall";
  for (int r : w.rooms) e.rooms.push_back(c.room_ids[r]);
  e.storey = StoreyOf(c.levels, w.bottom_z);
  e.props = {{"start", c.ToInput({w.start.x(), w.start.y(), w.bottom_z})},
             {"end", c.ToInput({w.end.x(), w.end.y(), w.bottom_z})},
             {"axis_xy", Polygon({w.start, w.end})},
             {"length", w.length()},
             {"face_length", w.face_length_m},
             {"height", w.top_z - w.bottom_z},
             {"thickness", w.thickness_m},
             {"thickness_measured", w.thickness_measured},
             {"bottom_z", w.bottom_z},
             {"top_z", w.top_z},
             {"normal", Vec3(c.m.frame.DirToFile({w.normal.x(), w.normal.y(), 0.0}))},
             {"opening_area", w.opening_area_m2},
             {"planes", w.planes}};
  e.mesh = w.mesh;
  return e;
}

// A floor or ceiling, numbered per class (floor_0, ceiling_0, ...).
Element SlabElement(const ListContext& c, const Slab& s, int* floors, int* ceilings) {
  Element e;
  const bool floor = s.cls == PointClass::kFloor;
  e.id = Name(floor ? "floor" : "ceiling", floor ? (*floors)++ : (*ceilings)++);
  e.cls = floor ? "floor" : "ceiling";
  if (s.room >= 0) e.rooms.push_back(c.room_ids[s.room]);
  e.storey = StoreyOf(c.levels, s.z);
  e.props = {{"z", s.z},
             {"thickness", s.thickness_m},
             {"area", std::abs(PolygonArea(s.polygon))},
             {"polygon", Polygon(s.polygon)},
             {"plane", s.plane}};
  e.mesh = s.mesh;
  return e;
}

// An opening with a host wall; it takes the host's rooms and storey.
Element OpeningElement(const ListContext& c, size_t k, const Element& host) {
  const Opening& o = c.m.openings[k];
  Element e;
  const bool door = o.cls == PointClass::kDoor;
  e.id = c.opening_ids[k];
  e.cls = door ? "door" : "window";
  e.host = Name("wall", o.host_wall);
  e.rooms = host.rooms;
  e.storey = host.storey;
  e.props = {{"center", c.ToInput(o.center)},
             {"width", o.width_m},
             {"height", o.height_m},
             {"bottom", o.bottom_m},
             {"state", o.state},
             {"parts", o.parts},
             {"center_working", Vec3(o.center)}};
  e.mesh = o.mesh;
  return e;
}

Element RoomElement(const ListContext& c, size_t r) {
  const Room& room = c.m.rooms[r];
  Element e;
  e.id = c.room_ids[r];
  e.cls = "room";
  e.storey = StoreyOf(c.levels, room.floor_z);
  nlohmann::json door_ids = nlohmann::json::array();
  for (int d : room.doors)
    if (d >= 0 && d < static_cast<int>(c.opening_ids.size()) && !c.opening_ids[d].empty())
      door_ids.push_back(c.opening_ids[d]);
  e.props = {{"name", e.id},
             {"polygon", Polygon(room.footprint)},
             {"floor_z", room.floor_z},
             {"ceiling_z", room.ceiling_z},
             {"height", room.ceiling_z - room.floor_z},
             {"area", room.area_m2},
             {"volume", room.volume_m3},
             {"doors", door_ids}};
  e.mesh = room.mesh;
  return e;
}

}  // namespace

std::vector<Element> ListElements(const BuildingModel& m) {
  ListContext c{m, StoreyLevels(m), {}, OpeningIds(m)};
  for (size_t r = 0; r < m.rooms.size(); ++r)
    c.room_ids.push_back(Name("room", static_cast<int>(r)));
  std::vector<Element> out;
  for (size_t i = 0; i < m.walls.size(); ++i) out.push_back(WallElement(c, i));
  int floors = 0, ceilings = 0;
  for (const Slab& s : m.slabs) out.push_back(SlabElement(c, s, &floors, &ceilings));
  for (size_t k = 0; k < m.openings.size(); ++k)
    if (m.openings[k].host_wall >= 0)
      out.push_back(OpeningElement(c, k, out[m.openings[k].host_wall]));
  for (size_t r = 0; r < m.rooms.size(); ++r) out.push_back(RoomElement(c, r));
  for (size_t i = 0; i < out.size(); ++i) out[i].index = static_cast<int>(i);
  return out;
}

}  // namespace scan2bim
