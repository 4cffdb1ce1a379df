// Internal: which room of a mesh scene holds a point (footprint triangles and
// the room's height range), through a uniform grid over the footprints.
#pragma once

#include <Eigen/Core>
#include <unordered_map>
#include <vector>

#include "mesh_scene.h"

namespace scan2bim::sim::internal {

class RoomLocator {
 public:
  // rooms: indices into m.rooms; Find() answers positions in this list.
  RoomLocator(const MeshScene& m, std::vector<int> rooms);
  // Position (in `rooms`) of the first room whose footprint holds p.xy and
  // whose floor_z - tolerance <= p.z <= max(top_z, ceiling_z) + tolerance; -1 if none.
  int Find(const Eigen::Vector3d& p) const;
  const std::vector<int>& rooms() const { return rooms_; }

 private:
  struct Entry {
    int room;  // position in rooms_
    int tri;   // footprint triangle
  };
  long long Key(long long i, long long j) const { return i * 1000003LL + j; }
  const MeshScene& m_;
  std::vector<int> rooms_;
  std::unordered_map<long long, std::vector<Entry>> cells_;
};

// True when p lies in triangle t (2D, either orientation, boundary included).
bool InTriangle2(const std::array<Eigen::Vector2d, 3>& t, const Eigen::Vector2d& p);

}  // namespace scan2bim::sim::internal
