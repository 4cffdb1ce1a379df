// IfcRelSpaceBoundary, first level: where each IfcSpace meets the walls,
// doors, windows, floor slab and ceiling covering that bound it. Each
// boundary carries its face as an IfcCurveBoundedPlane in the space's
// coordinates, its normal pointing out of the space; a wall face has the
// doors and windows in it as holes, each with a boundary of its own.
#include <algorithm>
#include <cmath>

#include "internal/ifc_model.h"

namespace scan2bim::formats::internal::ifc {
namespace {

// A footprint edge runs along a wall when it is within ~10 degrees of the
// wall's axis (sine of the angle) ...
constexpr double kParallelSin = 0.17;
// ... and lies between the axis and this far beyond the wall face: room
// footprints are traced a few cm off the detected faces.
constexpr double kFaceSlackM = 0.1;
// A shorter shared stretch is a corner touching, not a boundary.
constexpr double kMinSharedM = 0.05;

// A planar face in space coordinates: outer polygon, holes, outward normal.
struct Face {
  std::vector<Eigen::Vector3d> outer;
  std::vector<std::vector<Eigen::Vector3d>> holes;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
};

// Where a footprint edge (p, q) runs along a wall: parameters s0 < s1 along
// the wall axis from its start; sp, sq are the edge ends' parameters.
struct Stretch {
  int wall = -1;
  Eigen::Vector2d p, q;
  double sp = 0, sq = 0, s0 = 0, s1 = 0;
};

Eigen::Vector2d Dir(const Wall& w) { return (w.end - w.start) / w.length(); }

// The edge's point at wall parameter s.
Eigen::Vector2d OnEdge(const Stretch& st, double s) {
  return st.p + (s - st.sp) / (st.sq - st.sp) * (st.q - st.p);
}

bool AlongWall(const Wall& w, const Eigen::Vector2d& p, const Eigen::Vector2d& q, Stretch* st) {
  const double len = w.length(), elen = (q - p).norm();
  if (len <= 0 || elen < kMinSharedM) return false;
  const Eigen::Vector2d u = Dir(w), d = (q - p) / elen;
  if (std::abs(u.x() * d.y() - u.y() * d.x()) > kParallelSin) return false;
  st->wall = -1;
  st->p = p;
  st->q = q;
  st->sp = (p - w.start).dot(u);
  st->sq = (q - w.start).dot(u);
  st->s0 = std::max(std::min(st->sp, st->sq), 0.0);
  st->s1 = std::min(std::max(st->sp, st->sq), len);
  if (st->s1 - st->s0 < kMinSharedM) return false;
  // The wall's axis must lie outside the room (the footprint is
  // counter-clockwise: outward is the edge direction turned clockwise),
  // at most half a thickness plus the slack from the edge.
  const Eigen::Vector2d out(d.y(), -d.x());
  const Eigen::Vector2d m = OnEdge(*st, 0.5 * (st->s0 + st->s1));
  const Eigen::Vector2d axis_point = w.start + (m - w.start).dot(u) * u;
  const double depth = (axis_point - m).dot(out);
  return depth >= -kFaceSlackM && depth <= 0.5 * w.thickness_m + kFaceSlackM;
}

// The stretches of the room's footprint along the walls standing over at
// least half of its height.
std::vector<Stretch> WallStretches(const BuildingModel& m, const Room& room) {
  std::vector<Stretch> out;
  const double h = room.ceiling_z - room.floor_z;
  const auto& fp = room.footprint;
  for (size_t k = 0; k < fp.size(); ++k)
    for (size_t wi = 0; wi < m.walls.size(); ++wi) {
      const Wall& w = m.walls[wi];
      if (std::min(w.top_z, room.ceiling_z) - std::max(w.bottom_z, room.floor_z) < 0.5 * h)
        continue;
      Stretch st;
      if (!AlongWall(w, fp[k], fp[(k + 1) % fp.size()], &st)) continue;
      st.wall = static_cast<int>(wi);
      out.push_back(st);
    }
  return out;
}

// A vertical rectangle on the stretch's edge: wall parameters [a, b],
// heights [z0, z1] (space coordinates), counter-clockwise seen from outside.
std::vector<Eigen::Vector3d> Rect(const Stretch& st, double a, double b, double z0, double z1) {
  Eigen::Vector2d pa = OnEdge(st, a), pb = OnEdge(st, b);
  if (st.sq < st.sp) std::swap(pa, pb);  // along the edge
  return {{pa.x(), pa.y(), z0}, {pb.x(), pb.y(), z0}, {pb.x(), pb.y(), z1}, {pa.x(), pa.y(), z1}};
}

Eigen::Vector3d Outward(const Stretch& st) {
  const Eigen::Vector2d d = (st.q - st.p).normalized();
  return {d.y(), -d.x(), 0.0};
}

// IfcConnectionSurfaceGeometry of an IfcCurveBoundedPlane on the face: the
// plane's origin at the first outer point, its z the face normal; the
// boundaries in the plane's 2D coordinates.
int Surface(Writer* w, const Face& face) {
  const Eigen::Vector3d n = face.normal.normalized(), o = face.outer.front();
  const Eigen::Vector3d x = std::abs(n.z()) > 0.9
                                ? Eigen::Vector3d::UnitX()
                                : Eigen::Vector3d(Eigen::Vector3d::UnitZ().cross(n).normalized());
  const Eigen::Vector3d y = n.cross(x);
  auto curve = [&](const std::vector<Eigen::Vector3d>& poly) {
    std::vector<Eigen::Vector2d> uv;
    for (const auto& p : poly) uv.push_back({(p - o).dot(x), (p - o).dot(y)});
    return w->ClosedPolyline(uv);
  };
  int plane = w->f.Add("IFCPLANE", Ref(w->Axes(o, n, x)));
  int outer = curve(face.outer);
  std::vector<int> inner;
  for (const auto& h : face.holes) inner.push_back(curve(h));
  int bounded = w->f.Add("IFCCURVEBOUNDEDPLANE", Ref(plane) + "," + Ref(outer) + "," +
                                                     (inner.empty() ? "()" : RefList(inner)));
  return w->f.Add("IFCCONNECTIONSURFACEGEOMETRY", Ref(bounded) + ",$");
}

void Boundary(Writer* w, const std::string& key, int space, int element, const Face& face,
              const char* internal) {
  w->f.Add("IFCRELSPACEBOUNDARY", w->Gid("boundary:" + key) + ",$,'1stLevel',$," + Ref(space) +
                                      "," + Ref(element) + "," + Ref(Surface(w, face)) +
                                      ",.PHYSICAL.," + internal);
}

// The openings of the stretch's wall inside it: a hole in the wall face and
// a boundary of their own with their door or window.
void OpeningBoundaries(Writer* w, const BuildingModel& m, const Stretch& st, double floor_z,
                       double z0, double z1, int space, const std::string& stretch_key,
                       const char* internal, Face* wall_face) {
  const Wall& wall = m.walls[st.wall];
  for (size_t k = 0; k < m.openings.size(); ++k) {
    const Opening& o = m.openings[k];
    if (o.host_wall != st.wall || w->opening_ids[k].empty()) continue;
    const double c = (o.center.head<2>() - wall.start).dot(Dir(wall));
    const double a = std::max(c - 0.5 * o.width_m, st.s0), b = std::min(c + 0.5 * o.width_m, st.s1);
    const double bottom = wall.bottom_z + o.bottom_m - floor_z;
    const double lo = std::max(bottom, z0), hi = std::min(bottom + o.height_m, z1);
    if (b - a < kMinSharedM || hi - lo < kMinSharedM) continue;
    Face f;
    f.outer = Rect(st, a, b, lo, hi);
    f.normal = Outward(st);
    wall_face->holes.emplace_back(f.outer.rbegin(), f.outer.rend());  // holes run clockwise
    const std::string& id = w->opening_ids[k];
    Boundary(w, stretch_key + ":" + id, space, w->product.at(id), f, internal);
  }
}

}  // namespace

void WriteSpaceBoundaries(Writer* w, const BuildingModel& m) {
  // The sides of each wall (bit 1: its normal's, bit 2: the other) with a room.
  std::vector<std::vector<Stretch>> stretches(m.rooms.size());
  std::vector<int> wall_sides(m.walls.size(), 0);
  for (size_t r = 0; r < m.rooms.size(); ++r) {
    stretches[r] = WallStretches(m, m.rooms[r]);
    for (const Stretch& st : stretches[r])
      wall_sides[st.wall] |= Outward(st).head<2>().dot(m.walls[st.wall].normal) < 0 ? 1 : 2;
  }
  for (size_t r = 0; r < m.rooms.size(); ++r) {
    const Room& room = m.rooms[r];
    if (r >= w->room_ids.size() || !w->product.count(w->room_ids[r])) continue;
    const std::string& key = w->room_ids[r];
    const int space = w->product.at(key);
    const double h = room.ceiling_z - room.floor_z;
    for (size_t k = 0; k < stretches[r].size(); ++k) {
      const Stretch& st = stretches[r][k];
      const Wall& wall = m.walls[st.wall];
      // A wall with detected rooms on both sides is internal; one with rooms
      // on one side may face outside or an unscanned room.
      const char* internal = wall_sides[st.wall] == 3 ? ".INTERNAL." : ".NOTDEFINED.";
      const double z0 = std::max(wall.bottom_z - room.floor_z, 0.0);
      const double z1 = std::min(wall.top_z - room.floor_z, h);
      Face face;
      face.outer = Rect(st, st.s0, st.s1, z0, z1);
      face.normal = Outward(st);
      // A wall may bound the room along several footprint edges, an
      // opening be in more than one of them: the keys hold the edge.
      const std::string& wall_id = w->wall_ids.at(st.wall);
      const std::string stretch_key = key + ":" + wall_id + ":" + std::to_string(k);
      OpeningBoundaries(w, m, st, room.floor_z, z0, z1, space, stretch_key, internal, &face);
      Boundary(w, stretch_key, space, w->product.at(wall_id), face, internal);
    }
    // Floor and ceiling: the footprint at the space's bottom and top.
    for (size_t s = 0; s < m.slabs.size(); ++s) {
      const Slab& slab = m.slabs[s];
      if (slab.room != static_cast<int>(r) || !w->product.count(w->slab_ids.at(s))) continue;
      const bool floor = slab.cls == PointClass::kFloor;
      Face face;
      for (const auto& p : room.footprint) face.outer.push_back({p.x(), p.y(), floor ? 0.0 : h});
      if (floor) std::reverse(face.outer.begin(), face.outer.end());  // seen from below
      face.normal = Eigen::Vector3d(0.0, 0.0, floor ? -1.0 : 1.0);
      const std::string& id = w->slab_ids[s];
      Boundary(w, key + ":" + id, space, w->product.at(id), face, ".NOTDEFINED.");
    }
  }
}

}  // namespace scan2bim::formats::internal::ifc
