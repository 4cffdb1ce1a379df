// Scene -> labelled triangles: floors, ceilings, wall faces with openings cut
// out, reveals, exterior faces, door leaves, window frames, furniture and an
// outside world (ground and far surfaces) seen through the windows.
#include "internal/scene_mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "internal/polygon.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/math.h"
#include "scan2bim/core/point_cloud.h"

namespace scan2bim::sim::internal {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Id(const char* prefix, int i) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%s_%03d", prefix, i);
  return buf;
}

class MeshBuilder {
 public:
  std::vector<LabelledTriangle>* out;
  int cls = 0, element = -1, room = -1;

  void Label(PointClass c, int e, int r) {
    cls = static_cast<int>(c);
    element = e;
    room = r;
  }
  void Tri(const Vector3d& a, const Vector3d& b, const Vector3d& c) {
    if ((b - a).cross(c - a).norm() < 1e-12) return;
    LabelledTriangle t;
    t.a = a;
    t.b = b;
    t.c = c;
    t.cls = cls;
    t.element = element;
    t.room = room;
    out->push_back(t);
  }
  void Quad(const Vector3d& a, const Vector3d& b, const Vector3d& c, const Vector3d& d) {
    Tri(a, b, c);
    Tri(a, c, d);
  }
  // Parallelepiped origin + [0,1]^3 spanned by e1, e2, e3.
  void Box(const Vector3d& o, const Vector3d& e1, const Vector3d& e2, const Vector3d& e3) {
    Quad(o, o + e2, o + e2 + e1, o + e1);
    Quad(o + e3, o + e3 + e1, o + e3 + e1 + e2, o + e3 + e2);
    Quad(o, o + e1, o + e1 + e3, o + e3);
    Quad(o + e2, o + e2 + e3, o + e2 + e3 + e1, o + e2 + e1);
    Quad(o, o + e3, o + e3 + e2, o + e2);
    Quad(o + e1, o + e1 + e2, o + e1 + e2 + e3, o + e1 + e3);
  }
};

// A vertical rectangle [S0,S1] x [Z0,Z1] of a face frame minus holes, as
// sub-rectangles: per s slab between hole edges, the z intervals left open.
template <class Map>
void EmitFaceWithHoles(MeshBuilder* mb, double S0, double S1, double Z0, double Z1,
                       const std::vector<Hole>& holes, const Map& to3d) {
  std::vector<double> xs = {S0, S1};
  for (const Hole& h : holes) {
    if (h.s0 > S0 && h.s0 < S1) xs.push_back(h.s0);
    if (h.s1 > S0 && h.s1 < S1) xs.push_back(h.s1);
  }
  std::sort(xs.begin(), xs.end());
  for (size_t i = 0; i + 1 < xs.size(); ++i) {
    double xa = xs[i], xb = xs[i + 1];
    if (xb - xa < 1e-9) continue;
    std::vector<std::pair<double, double>> cut;
    for (const Hole& h : holes)
      if (h.s0 <= xa + 1e-9 && h.s1 >= xb - 1e-9 && h.z1 > Z0 && h.z0 < Z1)
        cut.emplace_back(std::max(h.z0, Z0), std::min(h.z1, Z1));
    std::sort(cut.begin(), cut.end());
    double z = Z0;
    auto emit = [&](double za, double zb) {
      if (zb - za < 1e-9) return;
      mb->Quad(to3d(xa, za), to3d(xb, za), to3d(xb, zb), to3d(xa, zb));
    };
    for (const auto& c : cut) {
      emit(z, c.first);
      z = std::max(z, c.second);
    }
    emit(z, Z1);
  }
}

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

// Opening reveals (jambs, head, sill) through the wall thickness t.
void EmitReveals(const WallFace& f, const Opening& o, double t, MeshBuilder* mb) {
  auto P = [&](double s, double q, double z) {
    Vector2d p = f.a + s * f.u + q * f.n;
    return Vector3d(p.x(), p.y(), z);
  };
  mb->Quad(P(o.s0, 0, o.z0), P(o.s0, -t, o.z0), P(o.s0, -t, o.z1), P(o.s0, 0, o.z1));
  mb->Quad(P(o.s1, 0, o.z0), P(o.s1, 0, o.z1), P(o.s1, -t, o.z1), P(o.s1, -t, o.z0));
  mb->Quad(P(o.s0, 0, o.z1), P(o.s0, -t, o.z1), P(o.s1, -t, o.z1), P(o.s1, 0, o.z1));
  mb->Quad(P(o.s0, 0, o.z0), P(o.s1, 0, o.z0), P(o.s1, -t, o.z0), P(o.s0, -t, o.z0));
}

nlohmann::json OpeningCenter(const WallFace& f, const Opening& o) {
  Vector2d c = f.a + 0.5 * (o.s0 + o.s1) * f.u;
  return nlohmann::json::array({c.x(), c.y(), 0.5 * (o.z0 + o.z1)});
}

// The opening's local frame for the detail truth: origin at the room-side
// bottom-left corner (s0, z0) on the host face, u along the face, n into the
// room, z up; the reveals run from q = 0 to q = -t.
nlohmann::json OpeningLocalFrame(const WallFace& f, const Opening& o) {
  const Vector2d c = f.a + o.s0 * f.u;
  return nlohmann::json{{"origin", {c.x(), c.y(), o.z0}},
                        {"u", {f.u.x() + 0.0, f.u.y() + 0.0, 0.0}},
                        {"n", {f.n.x() + 0.0, f.n.y() + 0.0, 0.0}}};
}

nlohmann::json CutElements(const ResolvedScene& rs, const Opening& o) {
  nlohmann::json a = nlohmann::json::array();
  for (int c : o.cut_faces) a.push_back(rs.faces[c].element);
  return a;
}

// A door's lining (lining_m > 0): jamb and head boards through the wall
// thickness t. Returns the clear opening the leaf fits in (o itself without a
// lining).
Opening EmitDoorLining(const SceneDoor& d, const Opening& o, const WallFace& f, double t,
                       MeshBuilder* mb) {
  Opening leaf_o = o;
  if (d.lining_m <= 0) return leaf_o;
  const double L = d.lining_m;
  auto board = [&](double s0, double s1, double z0, double z1) {
    Vector2d base = f.a + s0 * f.u - t * f.n;
    mb->Box(Vector3d(base.x(), base.y(), z0), Vector3d(f.u.x(), f.u.y(), 0) * (s1 - s0),
            Vector3d(f.n.x(), f.n.y(), 0) * t, Vector3d(0, 0, z1 - z0));
  };
  board(o.s0, o.s0 + L, o.z0, o.z1);
  board(o.s1 - L, o.s1, o.z0, o.z1);
  board(o.s0 + L, o.s1 - L, o.z1 - L, o.z1);
  leaf_o.s0 += L;
  leaf_o.s1 -= L;
  leaf_o.z1 -= L;
  return leaf_o;
}

// A door's leaf in the (clear) opening o: closed, a slab filling it at its
// recess; open or ajar, a slab hinged at the s0 jamb.
void EmitDoorLeaf(const SceneDoor& d, const Opening& o, const WallFace& f, double t,
                  MeshBuilder* mb) {
  const double gap = 0.003;
  const double leaf_w = (o.s1 - o.s0) - 2 * gap;
  const double leaf_h = (o.z1 - o.z0) - 2 * gap;
  const Vector3d up(0, 0, 1);
  auto V = [](const Vector2d& v) { return Vector3d(v.x(), v.y(), 0.0); };
  if (d.state == DoorState::kClosed) {
    const double lt = std::min(0.04, t - d.recess_m - 0.002);
    if (lt > 0.002) {
      // Fills the opening (no gap: nothing is seen past a closed door).
      Vector2d base = f.a + o.s0 * f.u - (d.recess_m + lt) * f.n;
      mb->Box(Vector3d(base.x(), base.y(), o.z0), V(f.u) * (o.s1 - o.s0), V(f.n) * lt,
              up * (o.z1 - o.z0));
    }
  } else {
    const double lt = 0.04;
    const double ang = (d.state == DoorState::kOpen ? 90.0 : d.ajar_angle_deg) * kPi / 180.0;
    const Vector2d dir = std::cos(ang) * f.u + std::sin(ang) * f.n;
    const Vector2d perp = std::sin(ang) * f.u - std::cos(ang) * f.n;
    Vector2d hinge = f.a + (o.s0 + gap) * f.u + gap * f.n;
    Vector2d base =
        hinge;  // leaf from hinge along dir, thickness along perp (into the wall when closed)
    mb->Box(Vector3d(base.x(), base.y(), o.z0 + gap), V(dir) * leaf_w, V(perp) * lt, up * leaf_h);
  }
}

// Doors: elements with their detail truth, reveals, linings and leaves.
void AddDoors(const Scene& scene, const ResolvedScene& rs, int door0, nlohmann::json* el,
              MeshBuilder* mb) {
  static const char* kStates[] = {"open", "closed", "ajar"};
  const double t = scene.wall_thickness_m;
  for (size_t i = 0; i < scene.doors.size(); ++i) {
    const SceneDoor& d = scene.doors[i];
    const Opening& o = rs.doors[i];
    const WallFace& f = rs.faces[o.host];
    const int index = door0 + static_cast<int>(i);
    el->push_back({{"id", Id("door", static_cast<int>(i))},
                   {"index", index},
                   {"class", "door"},
                   {"host", f.element},
                   {"room", f.room},
                   {"center", OpeningCenter(f, o)},
                   {"width", d.width_m},
                   {"height", d.height_m},
                   {"bottom", d.bottom_m},
                   {"state", kStates[static_cast<int>(d.state)]},
                   {"cuts", CutElements(rs, o)},
                   {"normal", {f.n.x() + 0.0, f.n.y() + 0.0, 0.0}}});
    el->back()["detail"] = {{"local_frame", OpeningLocalFrame(f, o)},
                            {"jamb_depth_m", t},
                            {"lining_m", d.lining_m},
                            {"clear_width_m", d.width_m - 2 * d.lining_m},
                            {"clear_height_m", d.height_m - d.lining_m}};
    mb->Label(PointClass::kDoor, index, f.room);
    EmitReveals(f, o, t, mb);
    EmitDoorLeaf(d, EmitDoorLining(d, o, f, t, mb), f, t, mb);
  }
}

// A window frame's section across the wall: depth along the normal, the
// offset of its room-side face behind the wall face (q = -offset) and its
// exterior side q0 (the frame spans q0..q0 + depth).
struct FrameSection {
  double depth_m, offset_m, q0_m;
};

// Defaults (frame_depth_m <= 0, frame_offset_m < 0): min(6 cm, 0.8 t) deep,
// centred in the wall; q0 then keeps the centred expression so that scenes
// without the detail fields give bit-identical frames.
FrameSection WindowFrameSection(const SceneWindow& w, double t) {
  const double depth = w.frame_depth_m > 0 ? w.frame_depth_m : std::min(0.06, 0.8 * t);
  if (w.frame_offset_m >= 0) return {depth, w.frame_offset_m, -w.frame_offset_m - depth};
  return {depth, 0.5 * (t - depth), -0.5 * t - 0.5 * depth};
}

// A window's frame (no glass): four bars and the mullions at the section s.
void EmitWindowFrame(const SceneWindow& w, const Opening& o, const WallFace& f,
                     const FrameSection& s, MeshBuilder* mb) {
  const double depth = s.depth_m, q0 = s.q0_m;
  const double fr = w.frame_m;
  auto bar = [&](double s0, double s1, double z0, double z1) {
    Vector2d base = f.a + s0 * f.u + q0 * f.n;
    mb->Box(Vector3d(base.x(), base.y(), z0), Vector3d(f.u.x(), f.u.y(), 0) * (s1 - s0),
            Vector3d(f.n.x(), f.n.y(), 0) * depth, Vector3d(0, 0, z1 - z0));
  };
  bar(o.s0, o.s0 + fr, o.z0, o.z1);
  bar(o.s1 - fr, o.s1, o.z0, o.z1);
  bar(o.s0 + fr, o.s1 - fr, o.z0, o.z0 + fr);
  bar(o.s0 + fr, o.s1 - fr, o.z1 - fr, o.z1);
  for (int k = 1; k <= w.mullions; ++k) {
    double c = o.s0 + (o.s1 - o.s0) * k / (w.mullions + 1);
    bar(c - 0.5 * fr, c + 0.5 * fr, o.z0 + fr, o.z1 - fr);
  }
}

// The interior sill board (sill_depth_m > 0): from the frame's room-side face
// to sill_depth_m in front of the wall face, on the opening's bottom.
void EmitSillBoard(const SceneWindow& w, const Opening& o, const WallFace& f, const FrameSection& s,
                   MeshBuilder* mb) {
  if (w.sill_depth_m <= 0) return;
  Vector2d base = f.a + o.s0 * f.u - s.offset_m * f.n;
  mb->Box(Vector3d(base.x(), base.y(), o.z0), Vector3d(f.u.x(), f.u.y(), 0) * (o.s1 - o.s0),
          Vector3d(f.n.x(), f.n.y(), 0) * (s.offset_m + w.sill_depth_m),
          Vector3d(0, 0, w.sill_thickness_m));
}

// Windows: elements with their detail truth, reveals, sill boards and frames.
void AddWindows(const Scene& scene, const ResolvedScene& rs, int window0, nlohmann::json* el,
                MeshBuilder* mb) {
  const double t = scene.wall_thickness_m;
  for (size_t i = 0; i < scene.windows.size(); ++i) {
    const SceneWindow& w = scene.windows[i];
    const Opening& o = rs.windows[i];
    const WallFace& f = rs.faces[o.host];
    const int index = window0 + static_cast<int>(i);
    el->push_back({{"id", Id("window", static_cast<int>(i))},
                   {"index", index},
                   {"class", "window"},
                   {"host", f.element},
                   {"room", f.room},
                   {"center", OpeningCenter(f, o)},
                   {"width", w.width_m},
                   {"height", w.height_m},
                   {"bottom", w.sill_m},
                   {"parts", w.mullions + 1},
                   {"mullions", w.mullions},
                   {"frame", w.frame_m},
                   {"cuts", CutElements(rs, o)},
                   {"normal", {f.n.x() + 0.0, f.n.y() + 0.0, 0.0}}});
    const FrameSection s = WindowFrameSection(w, t);
    el->back()["detail"] = {{"local_frame", OpeningLocalFrame(f, o)},
                            {"reveal_depth_m", t},
                            {"frame_bar_m", w.frame_m},
                            {"frame_depth_m", w.frame_m > 0 ? s.depth_m : 0.0},
                            {"frame_offset_m", s.offset_m},
                            {"sill_depth_m", w.sill_depth_m},
                            {"sill_thickness_m", w.sill_depth_m > 0 ? w.sill_thickness_m : 0.0}};
    mb->Label(PointClass::kWindow, index, f.room);
    EmitReveals(f, o, t, mb);
    EmitSillBoard(w, o, f, s, mb);
    if (w.frame_m > 0) EmitWindowFrame(w, o, f, s, mb);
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
