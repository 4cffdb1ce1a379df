// Scene -> labelled triangles: floors, ceilings, wall faces with openings cut
// out, reveals, exterior faces, door leaves, window frames, furniture and an
// outside world (ground and far surfaces) seen through the windows.
#include "internal/scene_mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "internal/mesh_builder.h"
#include "internal/polygon.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/math.h"
#include "scan2bim/core/point_cloud.h"

namespace scan2bim::sim::internal {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

int RoomContaining(const Scene& scene, const Vector3d& p) {
  for (size_t i = 0; i < scene.rooms.size(); ++i) {
    const SceneRoom& r = scene.rooms[i];
    if (p.z() >= r.floor_z - 1e-6 && p.z() <= r.ceiling_z + 1e-6 &&
        PointInPolygon(r.polygon, p.head<2>()))
      return static_cast<int>(i);
  }
  return -1;
}

namespace {

// First truth element index of the doors, windows and boxes (after the
// rooms, floors, ceilings and wall faces).
struct ElementBase {
  int door0 = 0, window0 = 0, box0 = 0;
};

ElementBase ElementBases(const Scene& scene, const ResolvedScene& rs) {
  ElementBase b;
  b.door0 = 3 * static_cast<int>(scene.rooms.size()) + static_cast<int>(rs.faces.size());
  b.window0 = b.door0 + static_cast<int>(scene.doors.size());
  b.box0 = b.window0 + static_cast<int>(scene.windows.size());
  return b;
}

nlohmann::json Xy(const Vector2d& v) { return nlohmann::json::array({v.x(), v.y()}); }

void AddRoomElements(const Scene& scene, const ResolvedScene& rs, nlohmann::json* el) {
  const int R = static_cast<int>(scene.rooms.size());
  for (int r = 0; r < R; ++r) {
    const SceneRoom& room = scene.rooms[r];
    double area = SignedArea(room.polygon);
    nlohmann::json poly = nlohmann::json::array();
    for (const auto& v : room.polygon) poly.push_back(Xy(v));
    nlohmann::json walls = nlohmann::json::array();
    for (const WallFace& f : rs.faces)
      if (f.room == r) walls.push_back(f.element);
    el->push_back({{"id", Id("room", r)},
                   {"index", r},
                   {"class", "room"},
                   {"name", room.name},
                   {"polygon", poly},
                   {"floor_z", room.floor_z},
                   {"ceiling_z", room.ceiling_z},
                   {"height", room.ceiling_z - room.floor_z},
                   {"area", area},
                   {"volume", area * (room.ceiling_z - room.floor_z)},
                   {"floor", R + r},
                   {"ceiling", 2 * R + r},
                   {"walls", walls}});
  }
}

// Floors, then ceilings: each room's polygon at its floor or ceiling height.
void AddSlabs(const Scene& scene, nlohmann::json* el, MeshBuilder* mb) {
  const int R = static_cast<int>(scene.rooms.size());
  for (int k = 0; k < 2; ++k)
    for (int r = 0; r < R; ++r) {
      const SceneRoom& room = scene.rooms[r];
      const int index = (k + 1) * R + r;
      const double z = k == 0 ? room.floor_z : room.ceiling_z;
      el->push_back({{"id", Id(k == 0 ? "floor" : "ceiling", r)},
                     {"index", index},
                     {"class", k == 0 ? "floor" : "ceiling"},
                     {"room", r},
                     {"z", z},
                     {"area", SignedArea(room.polygon)}});
      mb->Label(k == 0 ? PointClass::kFloor : PointClass::kCeiling, index, r);
      for (const auto& tri : TriangulatePolygon(room.polygon)) {
        auto p = [&](int i) { return Vector3d(room.polygon[i].x(), room.polygon[i].y(), z); };
        mb->Tri(p(tri[0]), p(tri[1]), p(tri[2]));
      }
    }
}

// Inner wall faces (elements), then the outer faces of exterior walls
// (class wall, no element, outside).
void AddWallFaces(const ResolvedScene& rs, double t, nlohmann::json* el, MeshBuilder* mb) {
  for (size_t i = 0; i < rs.faces.size(); ++i) {
    const WallFace& f = rs.faces[i];
    el->push_back({{"id", Id("wall", static_cast<int>(i))},
                   {"index", f.element},
                   {"class", "wall"},
                   {"room", f.room},
                   {"start", Xy(f.a)},
                   {"end", Xy(f.b)},
                   {"bottom_z", f.z0},
                   {"top_z", f.z1},
                   {"height", f.z1 - f.z0},
                   {"length", f.length},
                   {"thickness", t},
                   {"normal", {f.n.x() + 0.0, f.n.y() + 0.0, 0.0}},
                   {"offset", f.d + 0.0},
                   {"paired_with", f.paired >= 0 ? rs.faces[f.paired].element : -1},
                   {"exterior", f.paired < 0}});
    mb->Label(PointClass::kWall, f.element, f.room);
    EmitFaceWithHoles(mb, 0, f.length, f.z0, f.z1, f.holes, [&](double s, double z) {
      Vector2d p = f.a + s * f.u;
      return Vector3d(p.x(), p.y(), z);
    });
  }
  for (const OuterFace& o : rs.outer) {
    const WallFace& f = rs.faces[o.host];
    mb->Label(PointClass::kWall, -1, -1);
    EmitFaceWithHoles(mb, o.s0, o.s1, o.z0, o.z1, o.holes, [&](double s, double z) {
      Vector2d p = f.a + s * f.u - t * f.n;
      return Vector3d(p.x(), p.y(), z);
    });
  }
}

// Furniture boxes (class other), each in the room holding its centre.
void AddBoxes(const Scene& scene, int box0, nlohmann::json* el, MeshBuilder* mb) {
  for (size_t i = 0; i < scene.boxes.size(); ++i) {
    const SceneBox& b = scene.boxes[i];
    const int index = box0 + static_cast<int>(i);
    const Vector3d c = 0.5 * (b.min + b.max), ext = b.max - b.min;
    const int r = RoomContaining(scene, c);
    el->push_back({{"id", Id("box", static_cast<int>(i))},
                   {"index", index},
                   {"class", "other"},
                   {"min", {b.min.x(), b.min.y(), b.min.z()}},
                   {"max", {b.max.x(), b.max.y(), b.max.z()}},
                   {"yaw_deg", b.yaw_deg},
                   {"name", b.name},
                   {"room", r}});
    mb->Label(PointClass::kOther, index, r);
    const double a = b.yaw_deg * kPi / 180.0;
    const Vector3d ex(std::cos(a), std::sin(a), 0), ey(-std::sin(a), std::cos(a), 0);
    const Vector3d o = c - 0.5 * ext.x() * ex - 0.5 * ext.y() * ey - Vector3d(0, 0, 0.5 * ext.z());
    mb->Box(o, ex * ext.x(), ey * ext.y(), Vector3d(0, 0, ext.z()));
  }
}

// The outside world: ground below the lowest floor and far surfaces.
void EmitOutsideWorld(const Scene& scene, MeshBuilder* mb) {
  Eigen::AlignedBox2d bb;
  double zmin = kInf, zmax = -kInf;
  for (const SceneRoom& room : scene.rooms) {
    for (const auto& v : room.polygon) bb.extend(v);
    zmin = std::min(zmin, room.floor_z);
    zmax = std::max(zmax, room.ceiling_z);
  }
  const double margin = 12.0;
  const Vector2d lo = bb.min() - Vector2d(margin, margin), hi = bb.max() + Vector2d(margin, margin);
  const double gz = zmin - 0.2, tz = zmax + 10.0;
  mb->Label(PointClass::kOther, -1, -1);
  mb->Quad(Vector3d(lo.x(), lo.y(), gz), Vector3d(hi.x(), lo.y(), gz), Vector3d(hi.x(), hi.y(), gz),
           Vector3d(lo.x(), hi.y(), gz));
  const Vector3d c0(lo.x(), lo.y(), 0), c1(hi.x(), lo.y(), 0), c2(hi.x(), hi.y(), 0),
      c3(lo.x(), hi.y(), 0);
  const Vector3d corners[4] = {c0, c1, c2, c3};
  for (int k = 0; k < 4; ++k) {
    Vector3d a = corners[k], b = corners[(k + 1) % 4];
    mb->Quad(a + Vector3d(0, 0, gz), b + Vector3d(0, 0, gz), b + Vector3d(0, 0, tz),
             a + Vector3d(0, 0, tz));
  }
}

}  // namespace

SceneModel BuildSceneModel(const Scene& scene, const std::string& source) {
  if (scene.mesh) return BuildMeshSceneModel(scene);
  ValidateScene(scene, source);
  const ResolvedScene rs = ResolveOpenings(scene, source);
  const ElementBase base = ElementBases(scene, rs);
  SceneModel model;
  MeshBuilder mb;
  mb.out = &model.triangles;
  nlohmann::json* el = &model.elements;
  AddRoomElements(scene, rs, el);
  AddSlabs(scene, el, &mb);
  AddWallFaces(rs, scene.wall_thickness_m, el, &mb);
  AddDoors(scene, rs, base.door0, el, &mb);
  AddWindows(scene, rs, base.window0, el, &mb);
  AddBoxes(scene, base.box0, el, &mb);
  EmitOutsideWorld(scene, &mb);
  return model;
}

}  // namespace scan2bim::sim::internal
