// Scene -> labelled triangles: floors, ceilings, wall faces with openings cut
// out, reveals, exterior faces, door leaves, window frames, furniture and an
// outside world (ground and far surfaces) seen through the windows.
#include "scene_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <Eigen/Geometry>

#include "polygon.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/point_cloud.h"

namespace scan2bim::sim::internal {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

std::string Fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g", v);
  return buf;
}

std::string Id(const char* prefix, int i) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%s_%03d", prefix, i);
  return buf;
}

// Overlap of face b's extent with face a's s range, when b is the other side
// of the same wall solid as a. Returns false otherwise.
bool OppositeOverlap(const WallFace& a, const WallFace& b, double thickness, double* lo,
                     double* hi) {
  if (a.n.dot(b.n) > -0.999) return false;
  if (std::abs(a.d + b.d - thickness) > 0.02) return false;
  double sb0 = a.u.dot(b.a - a.a), sb1 = a.u.dot(b.b - a.a);
  *lo = std::max(0.0, std::min(sb0, sb1));
  *hi = std::min(a.length, std::max(sb0, sb1));
  if (*hi - *lo < 0.01) return false;
  return std::min(a.z1, b.z1) - std::max(a.z0, b.z0) > 0.01;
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

ResolvedScene ResolveOpenings(const Scene& scene, const std::string& source) {
  const double t = scene.wall_thickness_m;
  const int R = static_cast<int>(scene.rooms.size());
  ResolvedScene rs;
  for (int r = 0; r < R; ++r) {
    const SceneRoom& room = scene.rooms[r];
    const size_t n = room.polygon.size();
    for (size_t e = 0; e < n; ++e) {
      WallFace f;
      f.room = r;
      f.edge = static_cast<int>(e);
      f.a = room.polygon[e];
      f.b = room.polygon[(e + 1) % n];
      f.length = (f.b - f.a).norm();
      f.u = (f.b - f.a) / f.length;
      f.n = Vector2d(-f.u.y(), f.u.x());
      f.d = f.n.dot(f.a);
      f.z0 = room.floor_z;
      f.z1 = room.ceiling_z;
      f.element = 3 * R + static_cast<int>(rs.faces.size());
      rs.faces.push_back(f);
    }
  }
  const int F = static_cast<int>(rs.faces.size());

  // Pairing and exterior parts.
  for (int i = 0; i < F; ++i) {
    WallFace& a = rs.faces[i];
    double best = 0;
    std::vector<std::pair<double, double>> covered;
    for (int j = 0; j < F; ++j) {
      if (j == i) continue;
      double lo, hi;
      if (!OppositeOverlap(a, rs.faces[j], t, &lo, &hi)) continue;
      covered.emplace_back(lo, hi);
      if (hi - lo > best) {
        best = hi - lo;
        a.paired = j;
      }
    }
    std::sort(covered.begin(), covered.end());
    // Uncovered parts of [0, L]; gaps up to one wall thickness between covered
    // parts are wall junctions (solid), not exterior.
    std::vector<std::pair<double, double>> open;
    double s = 0;
    bool first = true;
    for (const auto& c : covered) {
      if (c.first > s + (first ? 1e-3 : t + 0.011)) open.emplace_back(s, c.first);
      s = std::max(s, c.second);
      first = false;
    }
    if (a.length > s + 1e-3) open.emplace_back(s, a.length);
    // Mitre extensions at the polygon corners.
    const auto& poly = scene.rooms[a.room].polygon;
    const size_t n = poly.size();
    const Vector2d prev = poly[(a.edge + n - 1) % n], next = poly[(a.edge + 2) % n];
    auto turn = [](const Vector2d& d0, const Vector2d& d1) {
      return std::atan2(d0.x() * d1.y() - d0.y() * d1.x(), d0.dot(d1));
    };
    double ext0 = t * std::tan(0.5 * turn((a.a - prev).normalized(), a.u));
    double ext1 = t * std::tan(0.5 * turn(a.u, (next - a.b).normalized()));
    ext0 = std::clamp(ext0, -a.length, 10 * t);
    ext1 = std::clamp(ext1, -a.length, 10 * t);
    for (auto [s0, s1] : open) {
      OuterFace o;
      o.host = i;
      o.s0 = s0 <= 1e-3 ? -ext0 : s0;
      o.s1 = s1 >= a.length - 1e-3 ? a.length + ext1 : s1;
      o.z0 = a.z0 - 0.5;
      o.z1 = a.z1 + 0.5;
      if (o.s1 - o.s0 > 1e-3) rs.outer.push_back(o);
    }
  }

  // Openings.
  auto resolve = [&](const char* kind, size_t index, const Vector2d& at, const std::string& room,
                     double width, double bottom, double height) {
    std::string where = std::string(kind) + " " + std::to_string(index) + " at (" + Fmt(at.x()) +
                        ", " + Fmt(at.y()) + ")";
    int room_filter = -1;
    if (!room.empty()) {
      for (int r = 0; r < R; ++r)
        if (scene.rooms[r].name == room) room_filter = r;
      if (room_filter < 0) throw Error("simulate", source, where + ": unknown room \"" + room + "\"");
    }
    int host = -1;
    double best = 1e300;
    for (int i = 0; i < F; ++i) {
      if (room_filter >= 0 && rs.faces[i].room != room_filter) continue;
      double dist = PointSegmentDistance(at, rs.faces[i].a, rs.faces[i].b);
      if (dist < best - 1e-6) {
        best = dist;
        host = i;
      }
    }
    if (host < 0 || best > 0.5)
      throw Error("simulate", source,
                  where + " is not on a wall (nearest wall face " + Fmt(best) +
                      " m away, at most 0.5 m allowed)");
    for (int i = 0; i < F; ++i) {
      if (i == host || (room_filter >= 0 && rs.faces[i].room != room_filter)) continue;
      const WallFace &h = rs.faces[host], &f = rs.faces[i];
      double dist = PointSegmentDistance(at, f.a, f.b);
      if (dist < best + 1e-6 && f.room != h.room && (f.z0 >= h.z1 || f.z1 <= h.z0))
        throw Error("simulate", source,
                    where + " is ambiguous: walls of rooms \"" + scene.rooms[h.room].name +
                        "\" and \"" + scene.rooms[f.room].name +
                        "\" on different storeys; set \"room\"");
    }
    const WallFace& h = rs.faces[host];
    Opening o;
    o.host = host;
    double sc = std::clamp(h.u.dot(at - h.a), 0.0, h.length);
    o.s0 = sc - 0.5 * width;
    o.s1 = sc + 0.5 * width;
    o.z0 = h.z0 + bottom;
    o.z1 = o.z0 + height;
    if (o.s0 < -1e-9 || o.s1 > h.length + 1e-9)
      throw Error("simulate", source,
                  where + ": the opening (" + Fmt(width) + " m wide) does not fit in its wall face (" +
                      Fmt(h.length) + " m long) of room \"" + scene.rooms[h.room].name + "\"");
    if (bottom < 0 || o.z1 > h.z1 + 1e-9)
      throw Error("simulate", source,
                  where + ": the opening does not fit between floor and ceiling of room \"" +
                      scene.rooms[h.room].name + "\"");
    for (const Hole& x : rs.faces[host].holes)
      if (x.s0 < o.s1 && o.s0 < x.s1 && x.z0 < o.z1 && o.z0 < x.z1)
        throw Error("simulate", source, where + " overlaps another opening");
    // Cut the host, the faces on the other side of the wall, and exterior faces.
    const Vector2d p0 = h.a + o.s0 * h.u, p1 = h.a + o.s1 * h.u;
    rs.faces[host].holes.push_back({o.s0, o.s1, o.z0, o.z1});
    o.cut_faces.push_back(host);
    for (int j = 0; j < F; ++j) {
      if (j == host) continue;
      double lo, hi;
      if (!OppositeOverlap(h, rs.faces[j], t, &lo, &hi)) continue;
      if (hi <= o.s0 || lo >= o.s1) continue;
      WallFace& f = rs.faces[j];
      double a0 = f.u.dot(p0 - f.a), a1 = f.u.dot(p1 - f.a);
      f.holes.push_back({std::min(a0, a1), std::max(a0, a1), o.z0, o.z1});
      o.cut_faces.push_back(j);
    }
    for (OuterFace& of : rs.outer)
      if (of.host == host && of.s0 < o.s1 && o.s0 < of.s1) of.holes.push_back({o.s0, o.s1, o.z0, o.z1});
    return o;
  };
  for (size_t i = 0; i < scene.doors.size(); ++i) {
    const SceneDoor& d = scene.doors[i];
    rs.doors.push_back(resolve("door", i, d.at, d.room, d.width_m, d.bottom_m, d.height_m));
  }
  for (size_t i = 0; i < scene.windows.size(); ++i) {
    const SceneWindow& w = scene.windows[i];
    rs.windows.push_back(resolve("window", i, w.at, w.room, w.width_m, w.sill_m, w.height_m));
  }
  return rs;
}

SceneModel BuildSceneModel(const Scene& scene, const std::string& source) {
  if (scene.mesh) return BuildMeshSceneModel(scene);
  ValidateScene(scene, source);
  const ResolvedScene rs = ResolveOpenings(scene, source);
  const double t = scene.wall_thickness_m;
  const int R = static_cast<int>(scene.rooms.size());
  const int F = static_cast<int>(rs.faces.size());
  const int door0 = 3 * R + F;
  const int window0 = door0 + static_cast<int>(scene.doors.size());
  const int box0 = window0 + static_cast<int>(scene.windows.size());

  SceneModel model;
  MeshBuilder mb;
  mb.out = &model.triangles;
  nlohmann::json& el = model.elements;
  auto xy = [](const Vector2d& v) { return nlohmann::json::array({v.x(), v.y()}); };

  // Rooms, floors, ceilings.
  for (int r = 0; r < R; ++r) {
    const SceneRoom& room = scene.rooms[r];
    double area = SignedArea(room.polygon);
    nlohmann::json poly = nlohmann::json::array();
    for (const auto& v : room.polygon) poly.push_back(xy(v));
    nlohmann::json walls = nlohmann::json::array();
    for (const WallFace& f : rs.faces)
      if (f.room == r) walls.push_back(f.element);
    el.push_back({{"id", Id("room", r)}, {"index", r}, {"class", "room"}, {"name", room.name},
                  {"polygon", poly}, {"floor_z", room.floor_z}, {"ceiling_z", room.ceiling_z},
                  {"height", room.ceiling_z - room.floor_z}, {"area", area},
                  {"volume", area * (room.ceiling_z - room.floor_z)}, {"floor", R + r},
                  {"ceiling", 2 * R + r}, {"walls", walls}});
  }
  for (int k = 0; k < 2; ++k)
    for (int r = 0; r < R; ++r) {
      const SceneRoom& room = scene.rooms[r];
      const int index = (k + 1) * R + r;
      const double z = k == 0 ? room.floor_z : room.ceiling_z;
      el.push_back({{"id", Id(k == 0 ? "floor" : "ceiling", r)}, {"index", index},
                    {"class", k == 0 ? "floor" : "ceiling"}, {"room", r}, {"z", z},
                    {"area", SignedArea(room.polygon)}});
      mb.Label(k == 0 ? PointClass::kFloor : PointClass::kCeiling, index, r);
      for (const auto& tri : TriangulatePolygon(room.polygon)) {
        auto p = [&](int i) { return Vector3d(room.polygon[i].x(), room.polygon[i].y(), z); };
        mb.Tri(p(tri[0]), p(tri[1]), p(tri[2]));
      }
    }

  // Inner wall faces.
  for (int i = 0; i < F; ++i) {
    const WallFace& f = rs.faces[i];
    el.push_back({{"id", Id("wall", i)}, {"index", f.element}, {"class", "wall"}, {"room", f.room},
                  {"start", xy(f.a)}, {"end", xy(f.b)}, {"bottom_z", f.z0}, {"top_z", f.z1},
                  {"height", f.z1 - f.z0}, {"length", f.length}, {"thickness", t},
                  {"normal", {f.n.x() + 0.0, f.n.y() + 0.0, 0.0}}, {"offset", f.d + 0.0},
                  {"paired_with", f.paired >= 0 ? rs.faces[f.paired].element : -1},
                  {"exterior", f.paired < 0}});
    mb.Label(PointClass::kWall, f.element, f.room);
    EmitFaceWithHoles(&mb, 0, f.length, f.z0, f.z1, f.holes, [&](double s, double z) {
      Vector2d p = f.a + s * f.u;
      return Vector3d(p.x(), p.y(), z);
    });
  }
  // Outer faces of exterior walls: class wall, no element, outside.
  for (const OuterFace& o : rs.outer) {
    const WallFace& f = rs.faces[o.host];
    mb.Label(PointClass::kWall, -1, -1);
    EmitFaceWithHoles(&mb, o.s0, o.s1, o.z0, o.z1, o.holes, [&](double s, double z) {
      Vector2d p = f.a + s * f.u - t * f.n;
      return Vector3d(p.x(), p.y(), z);
    });
  }

  // Opening reveals (jambs, head, sill) through the wall thickness.
  auto reveals = [&](const Opening& o) {
    const WallFace& f = rs.faces[o.host];
    auto P = [&](double s, double q, double z) {
      Vector2d p = f.a + s * f.u + q * f.n;
      return Vector3d(p.x(), p.y(), z);
    };
    mb.Quad(P(o.s0, 0, o.z0), P(o.s0, -t, o.z0), P(o.s0, -t, o.z1), P(o.s0, 0, o.z1));
    mb.Quad(P(o.s1, 0, o.z0), P(o.s1, 0, o.z1), P(o.s1, -t, o.z1), P(o.s1, -t, o.z0));
    mb.Quad(P(o.s0, 0, o.z1), P(o.s0, -t, o.z1), P(o.s1, -t, o.z1), P(o.s1, 0, o.z1));
    mb.Quad(P(o.s0, 0, o.z0), P(o.s1, 0, o.z0), P(o.s1, -t, o.z0), P(o.s0, -t, o.z0));
  };
  auto center = [&](const Opening& o) {
    const WallFace& f = rs.faces[o.host];
    Vector2d c = f.a + 0.5 * (o.s0 + o.s1) * f.u;
    return nlohmann::json::array({c.x(), c.y(), 0.5 * (o.z0 + o.z1)});
  };
  // The opening's local frame for the detail truth: origin at the room-side
  // bottom-left corner (s0, z0) on the host face, u along the face, n into the
  // room, z up; the reveals run from q = 0 to q = -t.
  auto local_frame = [&](const Opening& o) {
    const WallFace& f = rs.faces[o.host];
    const Vector2d c = f.a + o.s0 * f.u;
    return nlohmann::json{{"origin", {c.x(), c.y(), o.z0}},
                          {"u", {f.u.x() + 0.0, f.u.y() + 0.0, 0.0}},
                          {"n", {f.n.x() + 0.0, f.n.y() + 0.0, 0.0}}};
  };
  auto cut_elements = [&](const Opening& o) {
    nlohmann::json a = nlohmann::json::array();
    for (int c : o.cut_faces) a.push_back(rs.faces[c].element);
    return a;
  };

  // Doors: reveals and leaves.
  static const char* kStates[] = {"open", "closed", "ajar"};
  for (size_t i = 0; i < scene.doors.size(); ++i) {
    const SceneDoor& d = scene.doors[i];
    const Opening& o = rs.doors[i];
    const WallFace& f = rs.faces[o.host];
    const int index = door0 + static_cast<int>(i);
    el.push_back({{"id", Id("door", static_cast<int>(i))}, {"index", index}, {"class", "door"},
                  {"host", f.element}, {"room", f.room}, {"center", center(o)},
                  {"width", d.width_m}, {"height", d.height_m}, {"bottom", d.bottom_m},
                  {"state", kStates[static_cast<int>(d.state)]}, {"cuts", cut_elements(o)},
                  {"normal", {f.n.x() + 0.0, f.n.y() + 0.0, 0.0}}});
    mb.Label(PointClass::kDoor, index, f.room);
    reveals(o);
    el.back()["detail"] = {{"local_frame", local_frame(o)}, {"jamb_depth_m", t},
                           {"lining_m", d.lining_m},
                           {"clear_width_m", d.width_m - 2 * d.lining_m},
                           {"clear_height_m", d.height_m - d.lining_m}};
    Opening leaf_o = o;  // the leaf fits inside the lining
    if (d.lining_m > 0) {
      const double L = d.lining_m;
      auto board = [&](double s0, double s1, double z0, double z1) {
        Vector2d base = f.a + s0 * f.u - t * f.n;
        mb.Box(Vector3d(base.x(), base.y(), z0), Vector3d(f.u.x(), f.u.y(), 0) * (s1 - s0),
               Vector3d(f.n.x(), f.n.y(), 0) * t, Vector3d(0, 0, z1 - z0));
      };
      board(o.s0, o.s0 + L, o.z0, o.z1);
      board(o.s1 - L, o.s1, o.z0, o.z1);
      board(o.s0 + L, o.s1 - L, o.z1 - L, o.z1);
      leaf_o.s0 += L;
      leaf_o.s1 -= L;
      leaf_o.z1 -= L;
    }
    // The leaf: a slab hinged at the s0 jamb.
    const double gap = 0.003;
    const double leaf_w = (leaf_o.s1 - leaf_o.s0) - 2 * gap;
    const double leaf_h = (leaf_o.z1 - leaf_o.z0) - 2 * gap;
    const Vector3d up(0, 0, 1);
    auto V = [](const Vector2d& v) { return Vector3d(v.x(), v.y(), 0.0); };
    if (d.state == DoorState::kClosed) {
      const double lt = std::min(0.04, t - d.recess_m - 0.002);
      if (lt > 0.002) {
        // Fills the opening (no gap: nothing is seen past a closed door).
        Vector2d base = f.a + leaf_o.s0 * f.u - (d.recess_m + lt) * f.n;
        mb.Box(Vector3d(base.x(), base.y(), leaf_o.z0), V(f.u) * (leaf_o.s1 - leaf_o.s0), V(f.n) * lt,
               up * (leaf_o.z1 - leaf_o.z0));
      }
    } else {
      const double lt = 0.04;
      const double ang = (d.state == DoorState::kOpen ? 90.0 : d.ajar_angle_deg) * kPi / 180.0;
      const Vector2d dir = std::cos(ang) * f.u + std::sin(ang) * f.n;
      const Vector2d perp = std::sin(ang) * f.u - std::cos(ang) * f.n;
      Vector2d hinge = f.a + (leaf_o.s0 + gap) * f.u + gap * f.n;
      Vector2d base = hinge;  // leaf from hinge along dir, thickness along perp (into the wall when closed)
      mb.Box(Vector3d(base.x(), base.y(), leaf_o.z0 + gap), V(dir) * leaf_w, V(perp) * lt, up * leaf_h);
    }
  }

  // Windows: reveals and frames (no glass).
  for (size_t i = 0; i < scene.windows.size(); ++i) {
    const SceneWindow& w = scene.windows[i];
    const Opening& o = rs.windows[i];
    const WallFace& f = rs.faces[o.host];
    const int index = window0 + static_cast<int>(i);
    el.push_back({{"id", Id("window", static_cast<int>(i))}, {"index", index}, {"class", "window"},
                  {"host", f.element}, {"room", f.room}, {"center", center(o)},
                  {"width", w.width_m}, {"height", w.height_m}, {"bottom", w.sill_m},
                  {"parts", w.mullions + 1}, {"mullions", w.mullions}, {"frame", w.frame_m},
                  {"cuts", cut_elements(o)}, {"normal", {f.n.x() + 0.0, f.n.y() + 0.0, 0.0}}});
    mb.Label(PointClass::kWindow, index, f.room);
    reveals(o);
    const double depth = w.frame_depth_m > 0 ? w.frame_depth_m : std::min(0.06, 0.8 * t);
    const double offset = w.frame_offset_m >= 0 ? w.frame_offset_m : 0.5 * (t - depth);
    const double q0 = -offset - depth;  // the frame spans q0..q0 + depth
    const double fr = w.frame_m;
    el.back()["detail"] = {{"local_frame", local_frame(o)}, {"reveal_depth_m", t},
                           {"frame_bar_m", fr}, {"frame_depth_m", w.frame_m > 0 ? depth : 0.0},
                           {"frame_offset_m", offset}, {"sill_depth_m", w.sill_depth_m},
                           {"sill_thickness_m", w.sill_depth_m > 0 ? w.sill_thickness_m : 0.0}};
    if (w.sill_depth_m > 0) {  // interior sill board from the frame's inner face into the room
      Vector2d base = f.a + o.s0 * f.u - offset * f.n;
      mb.Box(Vector3d(base.x(), base.y(), o.z0), Vector3d(f.u.x(), f.u.y(), 0) * (o.s1 - o.s0),
             Vector3d(f.n.x(), f.n.y(), 0) * (offset + w.sill_depth_m),
             Vector3d(0, 0, w.sill_thickness_m));
    }
    if (w.frame_m <= 0) continue;
    auto bar = [&](double s0, double s1, double z0, double z1) {
      Vector2d base = f.a + s0 * f.u + q0 * f.n;
      mb.Box(Vector3d(base.x(), base.y(), z0), Vector3d(f.u.x(), f.u.y(), 0) * (s1 - s0),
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

  // Furniture boxes.
  for (size_t i = 0; i < scene.boxes.size(); ++i) {
    const SceneBox& b = scene.boxes[i];
    const int index = box0 + static_cast<int>(i);
    const Vector3d c = 0.5 * (b.min + b.max), ext = b.max - b.min;
    const int r = RoomContaining(scene, c);
    el.push_back({{"id", Id("box", static_cast<int>(i))}, {"index", index}, {"class", "other"},
                  {"min", {b.min.x(), b.min.y(), b.min.z()}},
                  {"max", {b.max.x(), b.max.y(), b.max.z()}}, {"yaw_deg", b.yaw_deg},
                  {"name", b.name}, {"room", r}});
    mb.Label(PointClass::kOther, index, r);
    const double a = b.yaw_deg * kPi / 180.0;
    const Vector3d ex(std::cos(a), std::sin(a), 0), ey(-std::sin(a), std::cos(a), 0);
    const Vector3d o = c - 0.5 * ext.x() * ex - 0.5 * ext.y() * ey - Vector3d(0, 0, 0.5 * ext.z());
    mb.Box(o, ex * ext.x(), ey * ext.y(), Vector3d(0, 0, ext.z()));
  }

  // The outside world: ground below the lowest floor and far surfaces.
  Eigen::AlignedBox2d bb;
  double zmin = 1e300, zmax = -1e300;
  for (const SceneRoom& room : scene.rooms) {
    for (const auto& v : room.polygon) bb.extend(v);
    zmin = std::min(zmin, room.floor_z);
    zmax = std::max(zmax, room.ceiling_z);
  }
  const double margin = 12.0;
  const Vector2d lo = bb.min() - Vector2d(margin, margin), hi = bb.max() + Vector2d(margin, margin);
  const double gz = zmin - 0.2, tz = zmax + 10.0;
  mb.Label(PointClass::kOther, -1, -1);
  mb.Quad(Vector3d(lo.x(), lo.y(), gz), Vector3d(hi.x(), lo.y(), gz), Vector3d(hi.x(), hi.y(), gz),
          Vector3d(lo.x(), hi.y(), gz));
  const Vector3d c0(lo.x(), lo.y(), 0), c1(hi.x(), lo.y(), 0), c2(hi.x(), hi.y(), 0),
      c3(lo.x(), hi.y(), 0);
  const Vector3d corners[4] = {c0, c1, c2, c3};
  for (int k = 0; k < 4; ++k) {
    Vector3d a = corners[k], b = corners[(k + 1) % 4];
    mb.Quad(a + Vector3d(0, 0, gz), b + Vector3d(0, 0, gz), b + Vector3d(0, 0, tz),
            a + Vector3d(0, 0, tz));
  }
  return model;
}

}  // namespace scan2bim::sim::internal
