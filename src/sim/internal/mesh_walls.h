// Internal: truth walls of a mesh scene. The vertical triangles of each wall
// product are grouped into planar faces; each face is split into runs by the
// room in front of it; one run = one truth wall (a face of a wall solid
// facing one room, as the polygon scenes' room polygon edges).
#pragma once

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "mesh_rooms.h"
#include "mesh_scene.h"

namespace scan2bim::sim::internal {

struct WallCluster {  // one planar vertical face of a wall product
  int product = -1;
  Eigen::Vector2d n, u;  // unit normal (out of the solid), direction u = (n.y, -n.x)
  double d = 0;          // n . p = d on the face; s = u . p along it
  double z0 = 0, z1 = 0, area = 0;
  std::vector<std::pair<double, double>> cover;  // s intervals holding triangles
  struct Span {
    double s0, s1, area;
  };
  std::vector<Span> spans;  // each triangle's s range and area
  // Triangle area over [s0, s1] (each triangle spread evenly over its s range).
  double AreaWithin(double s0, double s1) const;
  int opposite = -1;     // the other face of the solid (same product), -1 none
  double thickness = 0;  // distance to `opposite`, 0 unknown
};

struct WallRun {  // one truth wall
  int cluster = -1;
  int room = -1;          // position in the locator's room list
  double s0 = 0, s1 = 0;  // along the cluster's u
  double z0 = 0, z1 = 0;  // visible height range (face within the room's floor..ceiling)
  int paired = -1;        // run on the opposite face overlapping most, -1 none
  Eigen::Vector2d Start(const WallCluster& c) const { return c.d * c.n + s0 * c.u; }
  Eigen::Vector2d End(const WallCluster& c) const { return c.d * c.n + s1 * c.u; }
};

struct WallFaces {
  std::vector<WallCluster> clusters;
  std::vector<WallRun> runs;
  std::vector<std::vector<int>> cluster_runs;
  std::vector<int> tri_cluster;  // per mesh triangle, -1 when on no face

  // The run of `cluster` holding p, preferring one facing `room`; -1 if none.
  int RunAt(int cluster, const Eigen::Vector3d& p, int room) const;
};

WallFaces ExtractWallFaces(const MeshScene& m, const RoomLocator& rooms);

}  // namespace scan2bim::sim::internal
