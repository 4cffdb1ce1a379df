// Scene -> labelled triangles, the openings: reveals, door linings and
// leaves (open, closed, ajar), window frames and sill boards, with their
// truth elements and details.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "internal/mesh_builder.h"
#include "scan2bim/core/math.h"

namespace scan2bim::sim::internal {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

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

}  // namespace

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

}  // namespace scan2bim::sim::internal
