// Internal: mesh scenes (scripts/ifc_to_scene.mjs, samples/README.md "Mesh
// scenes"): labelled building triangles, rooms from IfcSpace, doors and windows
// with their host walls. Parsed once; Simulate() works on a selected copy.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "scan2bim/sim/scene.h"

namespace scan2bim::sim::internal {

struct MeshProduct {
  std::string ifc_class, global_id, name, role;  // role: wall, door, window, slab, ... (exporter)
  int storey = -1;
  int cls = 0;      // main PointClass
  int parent = -1;  // aggregating product (window parts -> window), -1 none
};

struct MeshRoom {
  std::string name, long_name, global_id, source;  // source: IfcSpace, wall section, floor slabs
  int storey = -1;
  double floor_z = 0, ceiling_z = 0, top_z = 0, area = 0, volume = 0;
  std::vector<Eigen::Vector2d> polygon;                   // outline, counter-clockwise
  std::vector<std::array<Eigen::Vector2d, 3>> footprint;  // down-facing faces, 2D
};

struct MeshOpening {                         // a door or window
  int product = -1, storey = -1, host = -1;  // host: wall product, -1 unknown
  std::optional<double> overall_width, overall_height;
  std::vector<Eigen::Vector3d> opening;  // IfcOpeningElement vertices (empty: use the product)
  int glass_parts = -1;                  // windows: glass pieces dropped, -1 unknown
  std::optional<DoorState> state;        // doors: per-door override of door_state
};

struct MeshStorey {
  std::string name, global_id;
  double elevation = 0;
};

struct MeshScene {
  std::string name, source_file, schema;
  std::vector<MeshStorey> storeys;
  std::vector<MeshProduct> products;
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
  std::vector<int> tri_product, tri_class;
  std::vector<MeshRoom> rooms;
  std::vector<MeshOpening> doors, windows;
  nlohmann::json warnings = nlohmann::json::array();  // exporter and loader notes
  // Surfaces the loader added where the model has none over a room
  // (e.g. Office_A has no floor slabs): triangle counts.
  int synthetic_floor_triangles = 0, synthetic_ceiling_triangles = 0;
  int floor_from_other_triangles = 0;  // footing / site faces serving as a room's floor

  // Selection (Simulate options or the scene's own fields).
  int storey = -1;                  // -1: every storey
  std::vector<int> station_rooms;   // rooms holding a station (empty: not restricted)
  std::string door_state = "open";  // open, closed or mixed
  uint64_t door_seed = 1;           // mixed: which doors are closed

  // Rooms of the selected storey (all when storey < 0) that hold a station
  // (every one when station_rooms is empty or holds none of them).
  std::vector<int> SelectedRooms() const;
  // Effective state of door i.
  DoorState DoorStateOf(size_t i) const;
};

bool IsMeshSceneJson(const nlohmann::json& j);

// Parses and checks a mesh scene, adds synthetic floors / ceilings, measures
// floor and ceiling heights and, when the file has none, places one station
// per room. Throws Error("simulate", source, ...).
Scene MeshSceneFromJson(const nlohmann::json& j, const std::string& source);

// Shared with the polygon scene parser (scene.cc): the "stations" array and
// the "simulate" option defaults, checked.
std::vector<SceneStation> ParseStationsJson(const nlohmann::json& stations,
                                            const std::string& source);
nlohmann::json ParseSimulateJson(const nlohmann::json& simulate, const std::string& source);

// Storey by name or index ("Level 2", "1"); throws when there is none.
int FindStorey(const MeshScene& m, const std::string& which);

// One station per room of `m`: well inside the footprint, away from obstacles,
// 1.5 m above the floor (lower in rooms under 1.8 m).
std::vector<SceneStation> DefaultStations(const MeshScene& m);

}  // namespace scan2bim::sim::internal
