// A building scene for the simulator: rooms, walls, openings, clutter and
// sensor stations, in metres with z up. Loaded from JSON (samples/*.json) or
// built in code by tests. Mesh scenes (IFC buildings exported by
// scripts/ifc_to_scene.mjs) carry their geometry in `mesh` instead.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace scan2bim::sim {

namespace internal {
struct MeshScene;  // src/sim/mesh_scene.h
}

struct SceneRoom {
  std::string name;
  std::vector<Eigen::Vector2d> polygon;  // inner wall faces, counter-clockwise, metres
  double floor_z = 0.0;                  // floor height
  double ceiling_z = 2.6;                // ceiling height
};

enum class DoorState { kOpen, kClosed, kAjar };

struct SceneDoor {
  Eigen::Vector2d at = Eigen::Vector2d::Zero();  // a point on (or near) the host wall face
  double width_m = 0.9;
  double height_m = 2.05;
  DoorState state = DoorState::kOpen;
  double recess_m = 0.04;     // closed door leaf set back from the wall face
  double ajar_angle_deg = 30;  // leaf rotation when ajar
  double bottom_m = 0.0;      // threshold height above the host room's floor
  std::string room;           // optional: host face searched in this room only
  // Lining (paper 001 door jambs): boards of this thickness cover both jambs
  // and the head through the whole wall depth; the leaf fits inside. 0 = none.
  double lining_m = 0.0;
};

struct SceneWindow {
  Eigen::Vector2d at = Eigen::Vector2d::Zero();  // a point on (or near) the host wall face
  double width_m = 1.2;
  double height_m = 1.2;
  double sill_m = 0.9;      // bottom of the opening above the room floor
  double frame_m = 0.05;    // frame bar width (seen by the sensor; glass is not)
  int mullions = 0;         // vertical frame bars dividing the pane
  // Frame profile (paper 001 window frames): depth of the frame along the wall
  // normal (0 = min(6 cm, 0.8 wall thickness)) and the set-back of its inner
  // face from the room-side wall face (< 0 = centred in the reveal). The
  // reveals (jambs, head, sill) run through the whole wall thickness.
  double frame_depth_m = 0.0;
  double frame_offset_m = -1.0;
  // Interior sill board on the reveal's bottom, from the frame to this far in
  // front of the wall face (0 = none), sill_thickness_m thick.
  double sill_depth_m = 0.0;
  double sill_thickness_m = 0.02;
  std::string room;         // optional: host face searched in this room only
};

struct SceneBox {  // furniture / clutter, an oriented box standing on its base
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Ones();
  double yaw_deg = 0.0;  // rotation about the box's vertical centre axis
  std::string name;      // optional label, copied to the truth
};

struct SceneStation {
  Eigen::Vector3d position = Eigen::Vector3d(0, 0, 1.5);
  double yaw_deg = 0.0;  // heading of the sensor's forward axis (Kinect)
  // Kinect: pan headings relative to yaw_deg (empty = one full turn in 7
  // steps) and tilt angles of the vertical sweep (empty = -30..30 by 10).
  std::vector<double> kinect_pan_deg;
  std::vector<double> kinect_tilt_deg;
};

struct Scene {
  std::string name = "scene";
  double wall_thickness_m = 0.15;
  std::vector<SceneRoom> rooms;
  std::vector<SceneDoor> doors;
  std::vector<SceneWindow> windows;
  std::vector<SceneBox> boxes;
  std::vector<SceneStation> stations;
  // Optional SimulateOptions defaults for this scene (e.g. {"tls_step_deg": 0.4}),
  // applied by the CLI unless a flag overrides them.
  nlohmann::json simulate = nlohmann::json::object();
  // Mesh scenes only: labelled triangles, rooms, openings (rooms, doors,
  // windows and boxes above stay empty). Shared, never modified.
  std::shared_ptr<const internal::MeshScene> mesh;
};

// Parse / serialise the scene JSON format documented in samples/README.md.
// SceneFromJson also reads mesh scenes ("format": "scan2bim-mesh-scene");
// SceneToJson writes polygon scenes only (throws for a mesh scene).
// Throws Error("simulate", source, cause) on invalid scenes.
Scene SceneFromJson(const nlohmann::json& j, const std::string& source = "");
nlohmann::json SceneToJson(const Scene& scene);
Scene LoadScene(const std::string& path);

}  // namespace scan2bim::sim
