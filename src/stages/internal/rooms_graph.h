// Label adjacency of the rooms stage: free interfaces between labels (to
// merge fragments of one room) and doors between rooms.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "internal/rooms_footprint.h"
#include "internal/rooms_grid.h"
#include "internal/rooms_space.h"
#include "scan2bim/core/building_model.h"
#include "scan2bim/stages/segment_rooms.h"

namespace scan2bim::stages::internal::rooms {

struct Interface {
  int a = -1, b = -1;  // labels, a < b
  int faces = 0;       // shared voxel faces between empty voxels
  int wall_faces = 0;  // ... of them inside a wall (a doorway)
};

struct WallTest {
  std::vector<WallLine> walls;
  double gap_m = 0.3;      // face within this of a wall plane ...
  double margin_m = 0.5;   // ... and its extent grown by this ...
  double cos_angle = 0.5;  // ... with the normals this parallel
};

// Interfaces between differently labelled 6-adjacent empty voxels, sorted.
std::vector<Interface> FindInterfaces(const VoxelGrid& g, const std::vector<Key>& voxels,
                                      double voxel_m, const WallTest& test);

// New label of every label in [0, labels): the groups connected by the
// interfaces that are wide and mostly off walls, or whose part off walls is
// wider than a doorway; numbered by their smallest label. The first-pass
// labels [0, first_pass) group among themselves; a set of small-room labels
// (connected among themselves) then joins the groups it touches, but only
// the one it shares the most free faces with when one of its labels crosses
// a wall (crosses_wall, per label): such a core fills what the door-wide
// cube left in a doorway (the pocket behind a leaf, the doorway, the space
// under a soffit beyond) and would join the rooms on both sides whether
// the door was detected or not.
std::vector<int> MergeFragments(int first_pass, int labels,
                                const std::vector<Interface>& interfaces,
                                const std::vector<char>& crosses_wall, double voxel_m,
                                double min_interface_m2, double max_wall_ratio,
                                double free_area_m2);

// Per label, whether a small-room label [first_pass, labels) passes through a
// wall: voxels near a wall face (its extent grown by the wall margin, within
// 1 m) in front of it, behind its thickness, and in its thickness between
// the face's ends under a door head (a doorway, not the way round a wall's
// end) (room_doorways.cc).
std::vector<char> LabelsThroughWalls(const VoxelGrid& g, const std::vector<Key>& inside,
                                     const std::vector<Storey>& storeys, const WallTest& walls,
                                     int first_pass, int labels, const RoomOptions& o);

// Rooms on both sides of each door (majority label within [probe/2, 3/2 probe]
// of its centre along the host wall normal); fills Room::doors and returns the door edges, sorted.
std::vector<RoomAdjacency> DoorAdjacency(const VoxelGrid& g, double voxel_m,
                                         const std::vector<int>& room_of_label,
                                         const std::vector<Opening>& doors,
                                         const std::vector<Plane>& planes, double probe_m,
                                         std::vector<Room>* rooms);

}  // namespace scan2bim::stages::internal::rooms
