// ElementsFromJson: the walls, doors, windows and rooms of a report.json or
// the simulator's truth, as the evaluation's plain data.
#include <map>
#include <string>

#include "scan2bim/core/error.h"
#include "scan2bim/eval/evaluate.h"

namespace scan2bim::eval {

using nlohmann::json;

namespace {

std::string IdString(const json& e, size_t index) {
  auto it = e.find("id");
  if (it == e.end() || it->is_null()) return "#" + std::to_string(index);
  return it->is_string() ? it->get<std::string>() : it->dump();
}

// Reads a JSON number, with a clear error naming the element.
double Number(const json& e, const char* key, const std::string& source, const std::string& what) {
  auto it = e.find(key);
  if (it == e.end() || !it->is_number())
    throw Error("evaluate", source, what + ": missing or non-numeric '" + key + "'");
  return it->get<double>();
}

std::optional<double> OptNumber(const json& e, const char* key) {
  auto it = e.find(key);
  if (it == e.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

Eigen::VectorXd Vec(const json& e, const char* key, int min_size, const std::string& source,
                    const std::string& what) {
  auto it = e.find(key);
  if (it == e.end() || !it->is_array() || static_cast<int>(it->size()) < min_size)
    throw Error(
        "evaluate", source,
        what + ": '" + key + "' must be an array of " + std::to_string(min_size) + " numbers");
  Eigen::VectorXd v(it->size());
  for (size_t i = 0; i < it->size(); ++i) {
    if (!(*it)[i].is_number())
      throw Error("evaluate", source, what + ": '" + key + "' holds a non-number");
    v[static_cast<Eigen::Index>(i)] = (*it)[i].get<double>();
  }
  return v;
}

// An opening before its host wall's axis is known.
struct PendingOpening {
  Opening o;
  std::string host;
  bool door;
};

// The wall axes by element id and, for the simulator's truth, by "index"
// (its openings name their host that way).
struct WallAxes {
  std::map<std::string, Eigen::Vector2d> by_id, by_index;
};

Wall WallFromJson(const json& e, const std::string& id, const std::string& source,
                  const std::string& what, WallAxes* axes) {
  Wall w;
  w.id = id;
  w.start = Vec(e, "start", 2, source, what).head<2>();
  w.end = Vec(e, "end", 2, source, what).head<2>();
  auto bottom = OptNumber(e, "bottom_z");
  auto top = OptNumber(e, "top_z");
  auto height = OptNumber(e, "height");
  w.bottom_z = bottom.value_or(0.0);
  if (top)
    w.top_z = *top;
  else if (height)
    w.top_z = w.bottom_z + *height;
  else
    w.top_z = w.bottom_z;  // unknown height
  w.thickness = OptNumber(e, "thickness");
  w.face_length = OptNumber(e, "face_length");
  auto index = e.find("index");
  if (index != e.end() && index->is_number_integer()) w.element = index->get<int>();
  const Eigen::Vector2d d = w.end - w.start;
  if (d.norm() > 0) {
    axes->by_id[id] = d.normalized();
    auto idx = e.find("index");
    if (idx != e.end() && idx->is_number_integer()) axes->by_index[idx->dump()] = d.normalized();
  }
  return w;
}

PendingOpening OpeningFromJson(const json& e, bool door, const std::string& id,
                               const std::string& source, const std::string& what) {
  PendingOpening p;
  p.door = door;
  p.o.id = id;
  p.o.width = Number(e, "width", source, what);
  p.o.height = Number(e, "height", source, what);
  Eigen::VectorXd center = Vec(e, "center", 2, source, what);
  p.o.center.head<2>() = center.head<2>();
  if (center.size() >= 3) {
    p.o.center.z() = center[2];
  } else {
    p.o.center.z() = Number(e, "bottom", source, what) + p.o.height / 2;
  }
  auto h = e.find("host");
  if (h != e.end() && !h->is_null()) p.host = h->is_string() ? h->get<std::string>() : h->dump();
  auto index = e.find("index");
  if (index != e.end() && index->is_number_integer()) p.o.element = index->get<int>();
  auto parts = e.find("parts");
  if (parts != e.end() && parts->is_number_integer()) p.o.parts = parts->get<int>();
  // The simulator's truth: the wall faces the opening cuts, host first.
  auto cuts = e.find("cuts");
  if (cuts != e.end() && cuts->is_array())
    for (const json& c : *cuts)
      if (c.is_number_integer()) p.o.host_faces.push_back(c.get<int>());
  if (p.o.host_faces.empty() && h != e.end() && h->is_number_integer())
    p.o.host_faces.push_back(h->get<int>());
  return p;
}

ModelElements::Room RoomFromJson(const json& e, const std::string& id) {
  ModelElements::Room r;
  r.id = id;
  auto n = e.find("name");
  if (n != e.end() && n->is_string()) r.name = n->get<std::string>();
  r.area = OptNumber(e, "area");
  r.volume = OptNumber(e, "volume");
  r.height = OptNumber(e, "height");
  return r;
}

}  // namespace

ModelElements ElementsFromJson(const json& j, const std::string& source) {
  ModelElements m;
  m.source = source;
  if (!j.is_object()) throw Error("evaluate", source, "not a JSON object");
  auto it = j.find("elements");
  if (it == j.end() || it->is_null()) return m;
  if (!it->is_array()) throw Error("evaluate", source, "'elements' is not an array");
  m.has_elements = true;
  std::vector<PendingOpening> openings;
  WallAxes axes;
  for (size_t i = 0; i < it->size(); ++i) {
    const json& e = (*it)[i];
    if (!e.is_object())
      throw Error("evaluate", source, "element " + std::to_string(i) + " is not an object");
    auto c = e.find("class");
    if (c == e.end() || !c->is_string()) continue;
    const std::string cls = c->get<std::string>();
    const std::string id = IdString(e, i);
    const std::string what = "element " + std::to_string(i) + " (" + cls + " " + id + ")";
    if (cls == "wall")
      m.walls.push_back(WallFromJson(e, id, source, what, &axes));
    else if (cls == "door" || cls == "window")
      openings.push_back(OpeningFromJson(e, cls == "door", id, source, what));
    else if (cls == "room")
      m.rooms.push_back(RoomFromJson(e, id));
  }
  for (PendingOpening& p : openings) {
    auto a = axes.by_id.find(p.host);
    if (a != axes.by_id.end()) {
      p.o.axis = a->second;
    } else if ((a = axes.by_index.find(p.host)) != axes.by_index.end()) {
      p.o.axis = a->second;
    }
    (p.door ? m.doors : m.windows).push_back(p.o);
  }
  return m;
}

}  // namespace scan2bim::eval
