// Scene selection before a scan: storey (mesh scenes), stations, door states.
#include <sstream>

#include "mesh_rooms.h"
#include "mesh_scene.h"
#include "scan2bim/core/error.h"
#include "scan2bim/sim/simulate.h"
#include "scene_mesh.h"

namespace scan2bim::sim::internal {
namespace {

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

// Stations standing in a room of storey `storey`.
std::vector<SceneStation> OnStorey(const MeshScene& m, const std::vector<SceneStation>& all) {
  std::vector<int> everything(m.rooms.size());
  for (size_t i = 0; i < everything.size(); ++i) everything[i] = static_cast<int>(i);
  const RoomLocator locator(m, everything);
  std::vector<SceneStation> out;
  for (const SceneStation& s : all) {
    const int r = locator.Find(s.position);
    if (r >= 0 && m.rooms[r].storey == m.storey) out.push_back(s);
  }
  return out;
}

}  // namespace

Scene SelectScene(const Scene& scene, const SimulateOptions& o) {
  Scene s = scene;
  if (!o.stations.empty()) s.stations = PickIndices(scene.stations, o.stations);
  if (!o.storey.empty() || !o.door_state.empty()) {
    if (scene.mesh) {
      auto m = std::make_shared<MeshScene>(*scene.mesh);
      m->door_seed = o.seed;
      if (!o.storey.empty()) m->storey = FindStorey(*m, o.storey);
      if (!o.door_state.empty()) m->door_state = o.door_state;
      s.mesh = m;
    } else if (!o.storey.empty()) {
      throw Error("simulate", "", "--storey applies to mesh scenes (IFC exports) only");
    } else {
      const DoorState st = o.door_state == "closed" ? DoorState::kClosed : DoorState::kOpen;
      for (SceneDoor& d : s.doors)
        if (o.door_state != "mixed") d.state = st;
    }
  }
  if (s.mesh && s.mesh->storey >= 0) s.stations = OnStorey(*s.mesh, s.stations);
  if (o.max_stations > 0 && static_cast<int>(s.stations.size()) > o.max_stations) {
    std::vector<SceneStation> kept;
    const size_t n = s.stations.size();
    for (int k = 0; k < o.max_stations; ++k) kept.push_back(s.stations[k * n / o.max_stations]);
    s.stations = kept;
  }
  return s;
}

}  // namespace scan2bim::sim::internal
