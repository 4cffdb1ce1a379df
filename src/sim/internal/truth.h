// Internal: the truth JSON document around the scene's elements.
#pragma once

#include <nlohmann/json.hpp>

#include "scan2bim/sim/scene.h"
#include "scene_mesh.h"

namespace scan2bim::sim::internal {

nlohmann::json MakeTruth(const Scene& scene, const SceneModel& model);

}  // namespace scan2bim::sim::internal
