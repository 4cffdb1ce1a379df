// Scene selection before a scan: storey (mesh scenes), stations, door states.
#include <algorithm>
#include <sstream>

#include "internal/mesh_rooms.h"
#include "internal/mesh_scene.h"
#include "internal/scene_mesh.h"
#include "scan2bim/core/error.h"
#include "scan2bim/sim/simulate.h"

namespace scan2bim::sim::internal {
namespace {

// At most n stations (n > 0), evenly spread over the list.
void KeepAtMost(int n, std::vector<SceneStation>* stations) {
  if (n <= 0 || static_cast<int>(stations->size()) <= n) return;
  std::vector<SceneStation> kept;
  for (int k = 0; k < n; ++k) kept.push_back((*stations)[k * stations->size() / n]);
  *stations = kept;
}

std::vector<SceneStation> PickIndices(const std::vector<SceneStation>& all,
                                      const std::string& list) {
  std::vector<SceneStation> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.find_first_not_of(' ') == std::string::npos) continue;
    const size_t k = std::stoul(item);
    if (k >= all.size())
      throw Error("simulate", "",
                  "no station " + item + " (the scene has " + std::to_string(all.size()) + ")");
    out.push_back(all[k]);
  }
  return out;
}

// Room of each station (-1 outside every room).
std::vector<int> StationRooms(const MeshScene& m, const std::vector<SceneStation>& stations) {
  std::vector<int> everything(m.rooms.size());
  for (size_t i = 0; i < everything.size(); ++i) everything[i] = static_cast<int>(i);
  const RoomLocator locator(m, everything);
  std::vector<int> out;
  for (const SceneStation& s : stations) out.push_back(locator.Find(s.position));
  return out;
}

// Mesh scenes: storey and door state; stations off the storey dropped; the
// truth limited to the rooms holding the remaining stations.
void SelectMesh(const SimulateOptions& o, Scene* s) {
  auto m = std::make_shared<MeshScene>(*s->mesh);
  m->door_seed = o.seed;
  if (!o.storey.empty()) m->storey = FindStorey(*m, o.storey);
  if (!o.door_state.empty()) m->door_state = o.door_state;
  std::vector<int> rooms = StationRooms(*m, s->stations);
  if (m->storey >= 0) {
    std::vector<SceneStation> kept;
    for (size_t i = 0; i < rooms.size(); ++i)
      if (rooms[i] >= 0 && m->rooms[rooms[i]].storey == m->storey) kept.push_back(s->stations[i]);
    s->stations = kept;
  }
  KeepAtMost(o.max_stations, &s->stations);
  rooms = StationRooms(*m, s->stations);
  rooms.erase(std::remove(rooms.begin(), rooms.end(), -1), rooms.end());
  std::sort(rooms.begin(), rooms.end());
  rooms.erase(std::unique(rooms.begin(), rooms.end()), rooms.end());
  m->station_rooms = rooms;
  s->mesh = m;
}

}  // namespace

Scene SelectScene(const Scene& scene, const SimulateOptions& o) {
  Scene s = scene;
  if (!o.stations.empty()) s.stations = PickIndices(scene.stations, o.stations);
  if (s.mesh) {
    SelectMesh(o, &s);
    return s;
  }
  if (!o.storey.empty())
    throw Error("simulate", "", "--storey applies to mesh scenes (IFC exports) only");
  if (o.door_state == "open" || o.door_state == "closed")
    for (SceneDoor& d : s.doors)
      d.state = o.door_state == "open" ? DoorState::kOpen : DoorState::kClosed;
  KeepAtMost(o.max_stations, &s.stations);
  return s;
}

}  // namespace scan2bim::sim::internal
