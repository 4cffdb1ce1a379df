// Stage "rooms": what the voxel groups kept as rooms become - footprints
// (observed cells, enclosed shadows added, wall cells removed), heights,
// areas and volumes, and the adjacency graph (segment_rooms.cc runs it).
#pragma once

#include <set>
#include <vector>

#include "internal/rooms_graph.h"
#include "internal/rooms_grid.h"
#include "scan2bim/core/building_model.h"
#include "scan2bim/stages/segment_rooms.h"
#include "scan2bim/stages/working_cloud.h"

namespace scan2bim::stages::internal::rooms {

// The voxel groups that become rooms.
struct Groups {
  std::vector<std::set<Cell2>> cells;  // observed plan cells per group
  std::vector<int> storey_of;          // storey per group
  std::vector<int> room_of;            // room index per group, -1: dropped
  int rooms = 0;
};

// Footprint cells, storey by storey: each group's observed cells, the
// unobserved space it encloses added, the cells inside its storey's walls
// (faces spanning the storey's mid-height) removed.
void CompleteFootprintCells(const std::vector<Key>& inside, const std::vector<Key>& occupied,
                            const std::vector<Storey>& storeys, const std::vector<Plane>& planes,
                            const std::vector<Opening>& doors, const WallTest& walls,
                            const RoomOptions& o, Groups* groups);

// Rooms: footprint from the room's cells, heights from its floor and
// ceiling points (storey band when a plane is missing).
std::vector<Room> DescribeRooms(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                                const std::vector<int32_t>& point_room,
                                const std::vector<Storey>& storeys, const Groups& groups,
                                const WallTest& walls, const RoomOptions& o);

// Adjacency: through the doors when known, else through open passages.
std::vector<RoomAdjacency> Adjacency(const VoxelGrid& g, const std::vector<Key>& inside,
                                     const WallTest& walls, const std::vector<Plane>& planes,
                                     const std::vector<Opening>& doors, const RoomOptions& o,
                                     std::vector<Room>* rooms_out);

}  // namespace scan2bim::stages::internal::rooms
