// The one model passed between the later stages and the writers. All
// coordinates are in the working frame (metres, z up); writers map them back
// to the input frame with BuildingModel::frame.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "scan2bim/core/frame.h"
#include "scan2bim/core/mesh.h"
#include "scan2bim/core/point_cloud.h"

namespace scan2bim {

// A planar segment of the working cloud.
struct Plane {
  int id = -1;
  PointClass cls = PointClass::kOther;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit; oriented towards the sensor side
  double offset = 0.0;                                // normal . p = offset on the plane
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d min = Eigen::Vector3d::Zero();  // axis-aligned extent of the inliers
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  double area_m2 = 0.0;   // covered area: 10 cm in-plane cells holding inliers
  double rms_m = 0.0;     // RMS distance of inliers to the plane
  // Robust residual sigma, the largest over the plane's tiles (depth cameras:
  // grows with range squared); input points within k of it take its label.
  double noise_sigma_m = 0.0;
  std::vector<int32_t> inliers;  // indices into the working cloud
  // Points no plane grew over that lie within k of this plane's noise sigma
  // (noisy depth-camera surfaces): they take its label, but the geometry
  // (fit, extent, openings) stays with the inliers.
  std::vector<int32_t> band;
  std::string reason;     // why it got its class (for the report and debugging)
  // Walls: the floor and ceiling heights the wall stands between (set by classify).
  double level_floor_z = 0.0, level_ceiling_z = 0.0;
  // Slab candidates tilted beyond horizontal_tol_deg (roof undersides; set by classify).
  bool sloped = false;

  double Distance(const Eigen::Vector3d& p) const { return normal.dot(p) - offset; }
};

// A wall solid: one or two observed faces and a thickness.
struct Wall {
  int face_plane = -1;    // plane id of the main observed face
  int other_plane = -1;   // plane id of the opposite face (seen from the next room), or -1
  Eigen::Vector2d start = Eigen::Vector2d::Zero();  // axis (mid-thickness) end points, xy
  Eigen::Vector2d end = Eigen::Vector2d::Zero();
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();  // unit, from the axis towards face_plane's side
  double bottom_z = 0.0, top_z = 0.0;
  double thickness_m = 0.0;
  double face_length_m = 0.0;       // room-side face: the axis less the walls met at its ends
  bool thickness_measured = false;  // both faces seen (else the default thickness)
  std::vector<int> rooms;           // room indices on either side
  std::vector<int> planes;          // every face plane of the wall (face_plane first)
  TriMesh mesh;                     // closed solid with the openings cut through
  double opening_area_m2 = 0.0;     // face area removed by the openings (exact Booleans)
  double length() const { return (end - start).norm(); }
};

// A door or window in a wall.
struct Opening {
  PointClass cls = PointClass::kDoor;  // kDoor or kWindow
  int host_plane = -1;                 // plane id of the host wall face
  int host_wall = -1;                  // index into BuildingModel::walls (set by the model stage)
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // centre of the opening rectangle, on the wall axis
  double width_m = 0.0, height_m = 0.0;
  double bottom_m = 0.0;        // threshold / sill height above the host floor
  std::string state = "open";   // doors: open or closed; windows: open
  int parts = 1;                // window panes separated by frame bars
  std::vector<int32_t> inliers; // working points of the leaf / frame (class door / window)
  TriMesh mesh;                 // door leaf or frame; window frame and glass
};

// A room: a space with a footprint between a floor and a ceiling.
struct Room {
  std::string name;
  std::vector<Eigen::Vector2d> footprint;  // counter-clockwise polygon, xy
  double floor_z = 0.0, ceiling_z = 0.0;
  double area_m2 = 0.0, volume_m3 = 0.0;
  std::vector<int> doors;  // indices into BuildingModel::openings connecting it
  TriMesh mesh;            // the space volume
};

// A floor or ceiling slab of a room.
struct Slab {
  PointClass cls = PointClass::kFloor;  // kFloor or kCeiling
  int plane = -1;                       // source plane id, -1 when inferred
  int room = -1;                        // index into BuildingModel::rooms, -1 unknown
  std::vector<Eigen::Vector2d> polygon; // counter-clockwise, xy
  double z = 0.0;
  double thickness_m = 0.0;
  TriMesh mesh;
};

// Two rooms connected through a door (or an open passage: opening = -1).
struct RoomLink {
  int a = -1, b = -1;
  int opening = -1;  // index into BuildingModel::openings
};

struct BuildingModel {
  Frame frame;
  std::vector<Plane> planes;
  std::vector<Wall> walls;
  std::vector<Opening> openings;
  std::vector<Room> rooms;
  std::vector<Slab> slabs;
  std::vector<RoomLink> room_links;
};

}  // namespace scan2bim
