// Internal: state shared while a mesh scene becomes labelled triangles and
// truth elements (mesh_model.cc, mesh_openings.cc).
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mesh_rooms.h"
#include "mesh_scene.h"
#include "mesh_walls.h"

namespace scan2bim::sim::internal {

struct MeshModelContext {
  explicit MeshModelContext(const MeshScene& scene) : m(scene) {}
  const MeshScene& m;
  std::vector<int> rooms;  // selected rooms (truth room k = m.rooms[rooms[k]])
  std::shared_ptr<RoomLocator> locator;
  std::shared_ptr<WallFaces> faces;
  int wall0 = 0;  // element index of the first wall run
  // Per mesh triangle: class and element after openings are resolved
  // (reveals become door / window), and whether it is left out (open doors).
  std::vector<int> tri_cls, tri_element;
  std::vector<bool> tri_hidden;
  std::vector<std::vector<int>> children;            // product -> aggregated parts
  nlohmann::json skipped = nlohmann::json::array();  // openings left out of the truth, why

  int RunElement(int run) const { return run < 0 ? -1 : wall0 + run; }
  const MeshRoom& Room(int k) const { return m.rooms[rooms[k]]; }
  // The product and everything aggregated below it.
  std::vector<int> Descendants(int product) const;
};

// Doors, then windows: truth elements appended to `elements`; reveals of their
// openings relabelled, leaves of open doors hidden.
void AddOpenings(MeshModelContext* ctx, nlohmann::json* elements);

}  // namespace scan2bim::sim::internal
