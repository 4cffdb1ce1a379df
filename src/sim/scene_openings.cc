// The wall faces of a polygon scene: one per room edge, paired across wall
// solids, their exterior parts, and the doors and windows placed on them
// (cut into every face they pass through).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "internal/polygon.h"
#include "internal/scene_mesh.h"
#include "scan2bim/core/error.h"

namespace scan2bim::sim::internal {
namespace {

using Eigen::Vector2d;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g", v);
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

// The inner face of every room polygon edge, numbered after the rooms,
// floors and ceilings.
std::vector<WallFace> RoomFaces(const Scene& scene) {
  const int R = static_cast<int>(scene.rooms.size());
  std::vector<WallFace> faces;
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
      f.element = 3 * R + static_cast<int>(faces.size());
      faces.push_back(f);
    }
  }
  return faces;
}

// Uncovered parts of [0, length] given the sorted covered intervals; gaps
// up to one wall thickness t between covered parts are wall junctions
// (solid), not exterior.
std::vector<std::pair<double, double>> UncoveredParts(
    const std::vector<std::pair<double, double>>& covered, double length, double t) {
  std::vector<std::pair<double, double>> open;
  double s = 0;
  bool first = true;
  for (const auto& c : covered) {
    if (c.first > s + (first ? 1e-3 : t + 0.011)) open.emplace_back(s, c.first);
    s = std::max(s, c.second);
    first = false;
  }
  if (length > s + 1e-3) open.emplace_back(s, length);
  return open;
}

// Pairs face i with the opposite face overlapping it most, and adds the
// outer faces of its exterior (uncovered) parts, mitred at the corners.
void PairFace(const Scene& scene, int i, double t, ResolvedScene* rs) {
  WallFace& a = rs->faces[i];
  double best = 0;
  std::vector<std::pair<double, double>> covered;
  for (size_t j = 0; j < rs->faces.size(); ++j) {
    if (static_cast<int>(j) == i) continue;
    double lo, hi;
    if (!OppositeOverlap(a, rs->faces[j], t, &lo, &hi)) continue;
    covered.emplace_back(lo, hi);
    if (hi - lo > best) {
      best = hi - lo;
      a.paired = static_cast<int>(j);
    }
  }
  std::sort(covered.begin(), covered.end());
  const auto open = UncoveredParts(covered, a.length, t);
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
    if (o.s1 - o.s0 > 1e-3) rs->outer.push_back(o);
  }
}

// A door or window of the scene as given: kind, index and position name it
// in errors; room (may be empty) restricts its host to that room's faces.
struct OpeningSpec {
  const char* kind;
  size_t index;
  Vector2d at;
  std::string room;
  double width, bottom, height;
  std::string Where() const {
    return std::string(kind) + " " + std::to_string(index) + " at (" + Fmt(at.x()) + ", " +
           Fmt(at.y()) + ")";
  }
};

// The index of the room named spec.room, -1 when none is named.
int RoomFilter(const Scene& scene, const OpeningSpec& spec, const std::string& source) {
  if (spec.room.empty()) return -1;
  int room_filter = -1;
  for (int r = 0; r < static_cast<int>(scene.rooms.size()); ++r)
    if (scene.rooms[r].name == spec.room) room_filter = r;
  if (room_filter < 0)
    throw Error("simulate", source, spec.Where() + ": unknown room \"" + spec.room + "\"");
  return room_filter;
}

// The face nearest the opening (of room_filter if >= 0); throws when it is
// more than 0.5 m away, or when an equally near face of another room lies on
// another storey.
int HostFace(const Scene& scene, const ResolvedScene& rs, const OpeningSpec& spec, int room_filter,
             const std::string& source) {
  const int F = static_cast<int>(rs.faces.size());
  const std::string where = spec.Where();
  int host = -1;
  double best = kInf;
  for (int i = 0; i < F; ++i) {
    if (room_filter >= 0 && rs.faces[i].room != room_filter) continue;
    double dist = PointSegmentDistance(spec.at, rs.faces[i].a, rs.faces[i].b);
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
    double dist = PointSegmentDistance(spec.at, f.a, f.b);
    if (dist < best + 1e-6 && f.room != h.room && (f.z0 >= h.z1 || f.z1 <= h.z0))
      throw Error("simulate", source,
                  where + " is ambiguous: walls of rooms \"" + scene.rooms[h.room].name +
                      "\" and \"" + scene.rooms[f.room].name +
                      "\" on different storeys; set \"room\"");
  }
  return host;
}

// The opening on its host face; throws when it does not fit the face or
// overlaps another opening there.
Opening PlaceOnHost(const Scene& scene, const ResolvedScene& rs, const OpeningSpec& spec, int host,
                    const std::string& source) {
  const std::string where = spec.Where();
  const WallFace& h = rs.faces[host];
  Opening o;
  o.host = host;
  double sc = std::clamp(h.u.dot(spec.at - h.a), 0.0, h.length);
  o.s0 = sc - 0.5 * spec.width;
  o.s1 = sc + 0.5 * spec.width;
  o.z0 = h.z0 + spec.bottom;
  o.z1 = o.z0 + spec.height;
  if (o.s0 < -1e-9 || o.s1 > h.length + 1e-9)
    throw Error("simulate", source,
                where + ": the opening (" + Fmt(spec.width) +
                    " m wide) does not fit in its wall face (" + Fmt(h.length) +
                    " m long) of room \"" + scene.rooms[h.room].name + "\"");
  if (spec.bottom < 0 || o.z1 > h.z1 + 1e-9)
    throw Error("simulate", source,
                where + ": the opening does not fit between floor and ceiling of room \"" +
                    scene.rooms[h.room].name + "\"");
  for (const Hole& x : h.holes)
    if (x.s0 < o.s1 && o.s0 < x.s1 && x.z0 < o.z1 && o.z0 < x.z1)
      throw Error("simulate", source, where + " overlaps another opening");
  return o;
}

// Cuts the opening into its host, the faces on the other side of the wall,
// and the exterior faces; lists the inner faces cut in o->cut_faces.
void CutFaces(double t, Opening* o, ResolvedScene* rs) {
  const int host = o->host;
  const WallFace& h = rs->faces[host];
  const Vector2d p0 = h.a + o->s0 * h.u, p1 = h.a + o->s1 * h.u;
  rs->faces[host].holes.push_back({o->s0, o->s1, o->z0, o->z1});
  o->cut_faces.push_back(host);
  for (size_t j = 0; j < rs->faces.size(); ++j) {
    if (static_cast<int>(j) == host) continue;
    double lo, hi;
    if (!OppositeOverlap(h, rs->faces[j], t, &lo, &hi)) continue;
    if (hi <= o->s0 || lo >= o->s1) continue;
    WallFace& f = rs->faces[j];
    double a0 = f.u.dot(p0 - f.a), a1 = f.u.dot(p1 - f.a);
    f.holes.push_back({std::min(a0, a1), std::max(a0, a1), o->z0, o->z1});
    o->cut_faces.push_back(static_cast<int>(j));
  }
  for (OuterFace& of : rs->outer)
    if (of.host == host && of.s0 < o->s1 && o->s0 < of.s1)
      of.holes.push_back({o->s0, o->s1, o->z0, o->z1});
}

Opening Resolve(const Scene& scene, const OpeningSpec& spec, const std::string& source,
                ResolvedScene* rs) {
  const int room_filter = RoomFilter(scene, spec, source);
  const int host = HostFace(scene, *rs, spec, room_filter, source);
  Opening o = PlaceOnHost(scene, *rs, spec, host, source);
  CutFaces(scene.wall_thickness_m, &o, rs);
  return o;
}

}  // namespace

ResolvedScene ResolveOpenings(const Scene& scene, const std::string& source) {
  ResolvedScene rs;
  rs.faces = RoomFaces(scene);
  // Pairing and exterior parts.
  for (size_t i = 0; i < rs.faces.size(); ++i)
    PairFace(scene, static_cast<int>(i), scene.wall_thickness_m, &rs);
  // Openings.
  for (size_t i = 0; i < scene.doors.size(); ++i) {
    const SceneDoor& d = scene.doors[i];
    rs.doors.push_back(
        Resolve(scene, {"door", i, d.at, d.room, d.width_m, d.bottom_m, d.height_m}, source, &rs));
  }
  for (size_t i = 0; i < scene.windows.size(); ++i) {
    const SceneWindow& w = scene.windows[i];
    rs.windows.push_back(
        Resolve(scene, {"window", i, w.at, w.room, w.width_m, w.sill_m, w.height_m}, source, &rs));
  }
  return rs;
}

}  // namespace scan2bim::sim::internal
