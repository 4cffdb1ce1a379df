// The raster of one wall in its 2D frame (u along the wall, v = z), shared by
// the openings units: evidence per cell and the rectangle rules.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "openings_point_index.h"
#include "scan2bim/core/building_model.h"
#include "scan2bim/stages/detect_openings.h"

namespace scan2bim::stages::internal {

// A wall meeting another's face line (corner or T junction): where along
// it (u) and over which heights.
struct MeetingWall {
  double u, z0, z1;
};

struct WallRaster {
  // Frame: u = t . xy, the face at n . xy = offset_h (horizontal unit normal).
  Eigen::Vector2d n = Eigen::Vector2d::UnitX(), t = Eigen::Vector2d::UnitY();
  double offset_h = 0;
  double floor_z = 0, ceiling_z = 0;     // the raster's extent in v
  std::vector<double> floors, ceilings;  // levels within it (storeys), incl. the above
  // The storey of an opening spanning [vb, vt]: the highest floor below its
  // bottom (within contact_m) and the lowest ceiling above its top.
  void StoreyAt(double vb, double vt, double contact_m, double* floor, double* ceiling) const {
    *floor = floor_z;
    *ceiling = ceiling_z;
    for (double z : floors)
      if (z <= vb + contact_m) *floor = std::max(*floor, z);
    for (double z : ceilings)
      if (z >= vt - contact_m && z > *floor) *ceiling = std::min(*ceiling, z);
  }
  std::vector<MeetingWall> meeting;  // walls ending at the face line
  double u0 = 0, cell = 0.05;
  int nu = 0, nv = 0;
  // Per cell (index iv * nu + iu):
  std::vector<int32_t> wall;     // wall inliers
  std::vector<int32_t> edge;     // unassigned points on the face (see edge_uv)
  std::vector<int32_t> face;     // rays ending on the face (any plane or none)
  std::vector<int32_t> through;  // rays that crossed the face here (points behind it)
  std::vector<int32_t> shadow;   // rays stopped by an occluder in front of the face
  std::vector<uint32_t> through_by, shadow_by;  // ... from which stations (bit: index % 32)
  std::vector<uint32_t> face_by;                // stations of the rays ending on the face
  // Where the stations of the rays seen through a cell stood, relative to its
  // lower left corner (bits kFromLeft .. kFromAbove: a bit per station would
  // alias beyond 32 of them), and kReveal: one of those rays ended within the
  // wall's depth behind the face (a reveal).
  std::vector<uint8_t> through_from;
  static constexpr uint8_t kFromLeft = 1, kFromRight = 2, kFromBelow = 4, kFromAbove = 8,
                           kReveal = 16;
  // A missing return is a ray that went out (the sky through a window): a
  // long-range scanner's points, not a depth camera frame's (its frustum and
  // range end anywhere). Virtual viewpoints stand in for unknown stations.
  bool sky_rays = false;
  // The origins are virtual viewpoints: their lines of sight are plausible,
  // not measured, so only those to a reveal prove a window (AddDarkCells).
  bool virtual_views = false;
  std::vector<int32_t> leaf;   // points a leaf offset from the face (closed door)
  std::vector<int32_t> frame;  // points behind the face within the wall depth
  std::vector<int32_t>
      near;  // points off any slab or this wall 5 cm-1 m from the face (either side)
  std::vector<int32_t> cover;  // points standing just in front of the face, within the wall depth
  std::vector<char> gap;       // outside the wall's alpha shape
  std::vector<Eigen::Vector2d> wall_uv;     // kept wall inliers in (u, v)
  std::vector<Eigen::Vector2d> edge_uv;     // unassigned points on the face (edges of openings)
  std::vector<Eigen::Vector2d> through_uv;  // where rays seen through crossed the face
  // Ceiling points within kWallBodyM of the face (opening_raster.cc), in front
  // of it and behind it: both where the ceiling passes over the wall's line.
  std::vector<Eigen::Vector2d> ceiling_front_uv, ceiling_behind_uv;

  int Index(int iu, int iv) const { return iv * nu + iu; }
  // Cell i is wall face: covered by the alpha shape or holding points on the
  // face (a pier sampled a column at a time is no frame bar, set back).
  bool OnFace(int i) const { return !gap[i] || wall[i] > 0 || edge[i] > 0; }
  bool Cell(double u, double v, int* iu, int* iv) const {
    *iu = static_cast<int>(std::floor((u - u0) / cell));
    *iv = static_cast<int>(std::floor((v - floor_z) / cell));
    return *iu >= 0 && *iu < nu && *iv >= 0 && *iv < nv;
  }
  double U(int iu) const { return u0 + iu * cell; }  // left edge of column iu
  double V(int iv) const { return floor_z + iv * cell; }
  Eigen::Vector3d ToWorld(double u, double v) const {
    Eigen::Vector2d xy = n * offset_h + t * u;
    return {xy.x(), xy.y(), v};
  }
};

// A point within the wall's depth (leaf, frame, reveal): the opening's inliers.
struct BandPoint {
  int32_t index;
  float u, v;
};

// Builds the raster of wall w (a plane of class wall): gaps of its alpha
// shape, rays seen through or stopped in front, leaf, frame and edge points.
// plane_of maps each point to its plane index (-1: none); band gets the
// points within the wall's depth. `index` (of `cloud`) finds the points near
// the wall and the rays through it, so a wall does not visit every point.
WallRaster BuildRaster(const WorkingCloud& cloud, const RasterPointIndex& index, const Plane& w,
                       const std::vector<Plane>& planes, const std::vector<int>& plane_of,
                       const OpeningOptions& o, std::vector<BandPoint>* band);

// A candidate rectangle in cells [iu0, iu1] x [iv0, iv1] (inclusive).
struct CellRect {
  int iu0, iu1, iv0, iv1;
  int64_t support = 0;  // rays through it
};

// Candidate rectangles of one wall: the seen-through parts of its gaps.
std::vector<CellRect> Candidates(const WallRaster& r, const OpeningOptions& o);

// Door-sized holes of a wall with ray evidence elsewhere but none here: no
// ray seen through, no shadow, nothing standing within 1 m in front or
// behind. A doorway to a room nobody's line of sight reached (a far virtual
// viewpoint, a depth camera's range) looks so; furniture does not.
std::vector<CellRect> BlindDoorways(const WallRaster& r, const OpeningOptions& o);

// Grows a see-through rectangle over shadowed cells up to enclosing wall
// points (a window half hidden by furniture), then fits, tests and returns the
// opening; false when the rules reject it. sigma_m (optional) gets how well
// each edge (left, right, bottom, top along u and v) was seen, in metres; why
// (optional) the grown rectangle and the rule that decided (verbose log).
bool FitOpening(const WallRaster& r, const Plane& wall, CellRect rect, const OpeningOptions& o,
                Opening* out, std::array<double, 4>* sigma_m = nullptr, std::string* why = nullptr);

}  // namespace scan2bim::stages::internal
