// Internal: a Scene turned into labelled triangles plus the truth elements.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "raycast.h"
#include "scan2bim/sim/scene.h"

namespace scan2bim::sim {

struct SimulateOptions;

// Structural and geometric checks of a scene (also run by SceneFromJson);
// throws Error("simulate", source, cause).
void ValidateScene(const Scene& scene, const std::string& source);

namespace internal {

struct Hole {  // an opening cut into a face, in the face's (s, z) coordinates
  double s0, s1, z0, z1;
};

struct WallFace {  // the inner face of one room polygon edge
  int room = -1, edge = -1;
  Eigen::Vector2d a, b, u, n;  // start, end, unit direction, unit normal into the room
  double length = 0, d = 0;    // n . p = d on the face
  double z0 = 0, z1 = 0;
  int element = -1;            // truth element index
  int paired = -1;             // face index on the other side of the wall solid
  std::vector<Hole> holes;
};

struct OuterFace {  // outer face of an exterior wall, in its host face's s coordinates
  int host = -1;
  double s0 = 0, s1 = 0, z0 = 0, z1 = 0;
  std::vector<Hole> holes;
};

struct Opening {  // a resolved door or window
  int host = -1;         // host face index
  double s0 = 0, s1 = 0;  // along the host face
  double z0 = 0, z1 = 0;  // absolute heights of the opening
  std::vector<int> cut_faces;  // every inner face it cuts (host first)
};

struct ResolvedScene {
  std::vector<WallFace> faces;
  std::vector<OuterFace> outer;
  std::vector<Opening> doors, windows;
};

// Wall faces, their pairing across wall solids, exterior faces and the host
// faces of doors and windows. Throws Error("simulate", source, ...).
ResolvedScene ResolveOpenings(const Scene& scene, const std::string& source);

struct SceneModel {
  std::vector<LabelledTriangle> triangles;
  nlohmann::json elements = nlohmann::json::array();
  // Mesh scenes: per-point labels from the hit point p on `triangle` seen
  // along unit `dir` (room behind the surface, wall face run); the
  // triangle's cls / element / room are the defaults. Empty for polygon scenes.
  std::function<void(const Eigen::Vector3d& p, const Eigen::Vector3d& dir,
                     const LabelledTriangle& tri, int32_t triangle, int32_t* element,
                     int32_t* room)>
      relabel;
  // Room index of a point (stations); empty: RoomContaining.
  std::function<int(const Eigen::Vector3d&)> room_at;
  // Extra top-level truth fields (mesh scenes: "mesh_scene", "wall_thickness").
  nlohmann::json info = nlohmann::json::object();
};

// Dispatches: mesh scenes go to BuildMeshSceneModel (mesh_model.cc).
SceneModel BuildSceneModel(const Scene& scene, const std::string& source = "");
SceneModel BuildMeshSceneModel(const Scene& scene);

// The scene as SimulateOptions select it: storey (mesh scenes), stations,
// door states. Throws Error("simulate", "", ...) on a bad selection.
Scene SelectScene(const Scene& scene, const SimulateOptions& options);

// Index of the room containing p (xy inside the polygon, floor_z <= z <= ceiling_z), or -1.
int RoomContaining(const Scene& scene, const Eigen::Vector3d& p);

}  // namespace internal
}  // namespace scan2bim::sim
