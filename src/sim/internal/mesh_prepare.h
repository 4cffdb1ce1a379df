// Internal: preparing a parsed mesh scene: measured floor / ceiling heights,
// synthetic surfaces where the model has none, default stations.
#pragma once

#include <vector>

#include "mesh_scene.h"
#include "raycast.h"

namespace scan2bim::sim::internal {

// Appends t, halved at its longest edge until no edge exceeds max_edge_m, and
// `tag` once per piece. IFC meshes have long slivers (a wall face in two
// triangles) whose boxes overlap much of the building and slow ray casting.
void SplitLong(const LabelledTriangle& t, int tag, std::vector<LabelledTriangle>* out,
               std::vector<int>* tags, double max_edge_m = 1.0);

// Per room: probes the floor (down) and ceiling (up) over the footprint,
// sets floor_z / ceiling_z to the measured median heights when at least half
// the probes found one, and adds synthetic floor / ceiling triangles (new
// products, role "synthetic") where probes found none. Up-facing faces of
// other products at a room's floor level (a footing) become class floor.
void PrepareSurfaces(MeshScene* m);

}  // namespace scan2bim::sim::internal
