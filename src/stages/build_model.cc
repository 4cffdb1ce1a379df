#include "scan2bim/stages/build_model.h"

#include <algorithm>
#include <cmath>

#include "internal/model_walls.h"
#include "internal/plane_lookup.h"
#include "internal/slab_outline.h"
#include "internal/wall_mesh.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/math.h"
#include "scan2bim/core/options.h"

namespace scan2bim {

void ModelOptions::Check() const {
  CheckOptionRanges("model", *this);
  if (!(max_wall_thickness_m > min_wall_thickness_m))
    throw Error("model", "", "max_wall_thickness_m must exceed min_wall_thickness_m");
}

namespace {

stages::internal::WallFrame FrameOf(const Wall& w) {
  stages::internal::WallFrame f;
  f.origin = Eigen::Vector3d(w.start.x(), w.start.y(), 0.0);
  Eigen::Vector2d u = (w.end - w.start).normalized();
  f.u = Eigen::Vector3d(u.x(), u.y(), 0.0);
  f.n = Eigen::Vector3d(w.normal.x(), w.normal.y(), 0.0);
  f.length = w.length();
  f.bottom = w.bottom_z;
  f.top = w.top_z;
  f.thickness = w.thickness_m;
  return f;
}

// Door leaf or frame, window frame and glass, in the wall's frame.
TriMesh OpeningMesh(const Opening& op, const Wall& w, const ModelOptions& o) {
  const stages::internal::WallFrame f = FrameOf(w);
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const double uc = (op.center.head<2>() - w.start).dot(f.u.head<2>());
  const double u0 = uc - 0.5 * op.width_m, z0 = w.bottom_z + op.bottom_m;
  const double t = w.thickness_m, fw = o.frame_width_m;
  auto box = [&](double u, double zz, double du, double dn, double dz, double n0) {
    return BoxMesh(f.origin + u * f.u + zz * z + n0 * f.n, f.u, f.n, z,
                   Eigen::Vector3d(du, dn, dz));
  };
  TriMesh m;
  if (op.cls == PointClass::kDoor && op.state == "closed") {
    m.Append(box(u0, z0, op.width_m, o.door_leaf_thickness_m, op.height_m,
                 -0.5 * o.door_leaf_thickness_m));
    return m;
  }
  // Frame bars inside the reveals: jambs and head (and sill for windows).
  m.Append(box(u0, z0, fw, t, op.height_m, -0.5 * t));
  m.Append(box(u0 + op.width_m - fw, z0, fw, t, op.height_m, -0.5 * t));
  m.Append(box(u0 + fw, z0 + op.height_m - fw, op.width_m - 2 * fw, t, fw, -0.5 * t));
  if (op.cls == PointClass::kWindow) {
    m.Append(box(u0 + fw, z0, op.width_m - 2 * fw, t, fw, -0.5 * t));
    const int parts = std::max(1, op.parts);
    for (int k = 1; k < parts; ++k) {
      double um = u0 + op.width_m * k / parts - 0.5 * fw;
      m.Append(box(um, z0 + fw, fw, t, op.height_m - 2 * fw, -0.5 * t));
    }
    m.Append(box(u0 + fw, z0 + fw, op.width_m - 2 * fw, o.glass_thickness_m, op.height_m - 2 * fw,
                 -0.5 * o.glass_thickness_m));
  }
  return m;
}

bool InsidePolygon(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const auto &a = poly[i], &b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

// The rooms on either side of each wall: probes just beyond both faces at
// the wall's middle, tested against the room footprints at mid-height.
void AssignWallRooms(BuildingModel* model) {
  for (Wall& w : model->walls) {
    w.rooms.clear();
    const Eigen::Vector2d mid = 0.5 * (w.start + w.end);
    const double z = 0.5 * (w.bottom_z + w.top_z);
    for (double side : {1.0, -1.0}) {
      Eigen::Vector2d probe = mid + side * (0.5 * w.thickness_m + 0.3) * w.normal;
      for (size_t r = 0; r < model->rooms.size(); ++r) {
        const Room& room = model->rooms[r];
        if (z < room.floor_z || z > room.ceiling_z || !InsidePolygon(room.footprint, probe))
          continue;
        if (std::find(w.rooms.begin(), w.rooms.end(), int(r)) == w.rooms.end())
          w.rooms.push_back(static_cast<int>(r));
        break;
      }
    }
  }
}

// Slab points this close to a room's floor or ceiling height are its own.
constexpr double kSlabLevelTolerance = 0.3;
// Points this close to a slab's height are on it, planed or not.
constexpr double kLevelBand = 0.05;

// The walls standing between the heights z0 and z1 (over half of them).
std::vector<const Wall*> WallsBetween(const std::vector<Wall>& walls, double z0, double z1) {
  std::vector<const Wall*> out;
  for (const Wall& w : walls) {
    const double overlap = std::min(w.top_z, z1) - std::max(w.bottom_z, z0);
    if (overlap >= 0.5 * std::max(z1 - z0, 0.0)) out.push_back(&w);
  }
  return out;
}

// A floor and a ceiling slab per room, bounded by the walls and the room's
// own floor / ceiling points; without rooms one slab per floor / ceiling plane.
std::vector<Slab> BuildSlabs(const WorkingCloud& cloud, const BuildingModel& m,
                             const ModelOptions& o) {
  std::vector<Slab> slabs;
  for (size_t r = 0; r < m.rooms.size(); ++r) {
    const Room& room = m.rooms[r];
    const auto walls = WallsBetween(m.walls, room.floor_z, room.ceiling_z);
    // Both slabs of a room bound the same space: their points together (a
    // laser's floor fades at grazing range before the ceiling does), and the
    // unplaned points at their heights.
    std::vector<Eigen::Vector2d> xy;
    for (const Plane& p : m.planes) {
      if (p.cls != PointClass::kFloor && p.cls != PointClass::kCeiling) continue;
      const double z = p.cls == PointClass::kFloor ? room.floor_z : room.ceiling_z;
      for (int32_t i : p.inliers)
        if (std::abs(cloud.points[i].z() - z) < kSlabLevelTolerance)
          xy.push_back(cloud.points[i].head<2>().cast<double>());
    }
    for (const auto& p : cloud.points)
      if (std::abs(p.z() - room.floor_z) < kLevelBand ||
          std::abs(p.z() - room.ceiling_z) < kLevelBand)
        xy.push_back(p.head<2>().cast<double>());
    auto outlines = stages::internal::SlabOutlines(xy, walls, room.footprint, o);
    if (outlines.empty()) outlines.push_back(room.footprint);
    for (PointClass cls : {PointClass::kFloor, PointClass::kCeiling})
      for (const auto& outline : outlines) {
        Slab s;
        s.cls = cls;
        s.room = static_cast<int>(r);
        s.z = cls == PointClass::kFloor ? room.floor_z : room.ceiling_z;
        s.polygon = outline;
        slabs.push_back(std::move(s));
      }
  }
  if (!m.rooms.empty()) return slabs;
  for (const Plane& p : m.planes) {
    if (p.cls != PointClass::kFloor && p.cls != PointClass::kCeiling) continue;
    std::vector<Eigen::Vector2d> xy;
    xy.reserve(p.inliers.size());
    for (int32_t i : p.inliers) xy.push_back(cloud.points[i].head<2>().cast<double>());
    Slab s;
    s.cls = p.cls;
    s.plane = p.id;
    s.z = p.centroid.z();
    const auto walls = WallsBetween(m.walls, s.z - kSlabLevelTolerance, s.z + kSlabLevelTolerance);
    auto outlines = stages::internal::SlabOutlines(xy, walls, {}, o);
    if (outlines.empty()) outlines.push_back(stages::internal::ConvexHull2(xy));
    for (auto& outline : outlines) {
      if (outline.size() < 3) continue;
      s.polygon = std::move(outline);
      slabs.push_back(s);
    }
  }
  return slabs;
}

// A closed leaf flush with the wall face (closer than the leaf offset the
// openings stage looks for) stays among the host plane's points: inside the
// door's rectangle they are the door's all the same.
void ClaimFlushLeaves(const WorkingCloud& cloud, BuildingModel* model) {
  for (Opening& op : model->openings) {
    if (op.cls != PointClass::kDoor || op.state != "closed" || op.host_wall < 0) continue;
    const Plane* host = stages::internal::PlaneWithId(model->planes, op.host_plane);
    if (!host) continue;
    const Wall& w = model->walls[op.host_wall];
    const Eigen::Vector2d u = (w.end - w.start).normalized();
    const double uc = (op.center.head<2>() - w.start).dot(u), z0 = w.bottom_z + op.bottom_m;
    const size_t before = op.inliers.size();
    for (const auto* set : {&host->inliers, &host->band})
      for (int32_t i : *set) {
        const Eigen::Vector3d p = cloud.points[i].cast<double>();
        if (std::abs((p.head<2>() - w.start).dot(u) - uc) <= 0.5 * op.width_m && p.z() >= z0 &&
            p.z() <= z0 + op.height_m)
          op.inliers.push_back(i);
      }
    if (op.inliers.size() == before) continue;
    std::sort(op.inliers.begin(), op.inliers.end());
    op.inliers.erase(std::unique(op.inliers.begin(), op.inliers.end()), op.inliers.end());
  }
}

}  // namespace

void BuildModel(const WorkingCloud& cloud, const ModelOptions& options, BuildingModel* model) {
  options.Check();
  model->walls = stages::internal::BuildWalls(cloud, model->planes, options);
  model->slabs = BuildSlabs(cloud, *model, options);
  AssignWallRooms(model);
  BuildMeshes(options, model);
  ClaimFlushLeaves(cloud, model);
}

void BuildMeshes(const ModelOptions& options, BuildingModel* model) {
  options.Check();
  // Openings: host wall and centre on its axis.
  for (Opening& op : model->openings) {
    // The wall piece holding the host plane whose axis extent is nearest
    // the opening's centre (walls are split at junctions).
    op.host_wall = -1;
    double best = kInf;
    for (size_t w = 0; w < model->walls.size(); ++w) {
      const Wall& wall = model->walls[w];
      if (std::find(wall.planes.begin(), wall.planes.end(), op.host_plane) == wall.planes.end())
        continue;
      Eigen::Vector2d u = (wall.end - wall.start).normalized();
      double s = (op.center.head<2>() - wall.start).dot(u);
      double outside =
          std::max(0.0, std::max(-s, s - wall.length())) +
          std::max(0.0, std::max(wall.bottom_z - op.center.z(), op.center.z() - wall.top_z));
      if (outside < best) {
        best = outside;
        op.host_wall = static_cast<int>(w);
      }
    }
    if (op.host_wall < 0) continue;
    const Wall& w = model->walls[op.host_wall];
    Eigen::Vector2d u = (w.end - w.start).normalized();
    Eigen::Vector2d c = w.start + u * (op.center.head<2>() - w.start).dot(u);
    op.center.head<2>() = c;
    op.mesh = OpeningMesh(op, w, options);
  }
  for (size_t w = 0; w < model->walls.size(); ++w) {
    Wall& wall = model->walls[w];
    std::vector<stages::internal::Cut> cuts;
    for (const Opening& op : model->openings) {
      if (op.host_wall != static_cast<int>(w)) continue;
      double uc = (op.center.head<2>() - wall.start).dot((wall.end - wall.start).normalized());
      double z0 = wall.bottom_z + op.bottom_m;
      cuts.push_back({uc - 0.5 * op.width_m, z0, uc + 0.5 * op.width_m, z0 + op.height_m});
    }
    wall.mesh = stages::internal::WallSolidMesh(FrameOf(wall), cuts, &wall.opening_area_m2);
  }
  const double st = options.slab_thickness_m;
  // Rooms: the space volume.
  for (Room& room : model->rooms)
    room.mesh = PrismMesh(room.footprint, room.floor_z, room.ceiling_z);
  for (Slab& s : model->slabs) {
    s.thickness_m = st;
    s.mesh = s.cls == PointClass::kFloor ? PrismMesh(s.polygon, s.z - st, s.z)
                                         : PrismMesh(s.polygon, s.z, s.z + st);
  }
}

}  // namespace scan2bim
