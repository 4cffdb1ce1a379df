// Ground truth of a scene: {"scene", "units", "up", "elements", ...}.
#include "internal/truth.h"

#include "scan2bim/sim/simulate.h"
#include "internal/scene_mesh.h"

namespace scan2bim::sim {
namespace internal {

nlohmann::json MakeTruth(const Scene& scene, const SceneModel& model) {
  const nlohmann::json& elements = model.elements;
  nlohmann::json stations = nlohmann::json::array();
  for (size_t i = 0; i < scene.stations.size(); ++i) {
    const SceneStation& s = scene.stations[i];
    stations.push_back(
        {{"index", i},
         {"position", {s.position.x(), s.position.y(), s.position.z()}},
         {"yaw_deg", s.yaw_deg},
         {"room", model.room_at ? model.room_at(s.position) : RoomContaining(scene, s.position)}});
  }
  nlohmann::json counts = nlohmann::json::object();
  for (const auto& e : elements) counts[e["class"].get<std::string>()] = counts.value(e["class"].get<std::string>(), 0) + 1;
  nlohmann::json truth = {{"scene", scene.name}, {"units", "m"},
                          {"up", "z"},           {"wall_thickness", scene.wall_thickness_m},
                          {"counts", counts},    {"stations", stations},
                          {"elements", elements}};
  for (auto it = model.info.begin(); it != model.info.end(); ++it) truth[it.key()] = it.value();
  return truth;
}

}  // namespace internal

nlohmann::json SceneTruth(const Scene& scene) {
  internal::SceneModel model = internal::BuildSceneModel(scene);
  return internal::MakeTruth(scene, model);
}

}  // namespace scan2bim::sim
