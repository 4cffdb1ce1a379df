// merge: walls re-joined across part borders, overlap duplicates removed,
// rooms and slabs cut by a border united, then meshes and the usual outputs.
#include "scan2bim/pipeline/merge.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <numeric>
#include <set>

#include "scan2bim/core/atomic_file.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/log.h"
#include "scan2bim/core/math.h"
#include "scan2bim/core/options.h"
#include "scan2bim/pipeline/convert.h"

// Boost.Geometry's rescale policy trips GCC 12's -Wmaybe-uninitialized in
// its own code once inlined here (a known false positive).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/geometry.hpp>

namespace scan2bim {

void MergeOptions::Check() const { CheckOptionRanges("merge", *this); }

namespace {

namespace bg = boost::geometry;
using BgPoint = bg::model::d2::point_xy<double>;
using BgPolygon = bg::model::polygon<BgPoint, false>;  // counter-clockwise
using BgMulti = bg::model::multi_polygon<BgPolygon>;

BgPolygon ToBg(const std::vector<Eigen::Vector2d>& poly) {
  BgPolygon out;
  for (const auto& p : poly) out.outer().emplace_back(p.x(), p.y());
  bg::correct(out);
  return out;
}

// The largest piece of the union of the polygons (a room or slab cut by a border).
std::vector<Eigen::Vector2d> Union(const std::vector<const std::vector<Eigen::Vector2d>*>& polys) {
  BgMulti acc;
  for (const auto* p : polys) {
    BgMulti next;
    bg::union_(acc, ToBg(*p), next);
    acc = std::move(next);
  }
  const BgPolygon* best = nullptr;
  for (const BgPolygon& p : acc)
    if (!best || bg::area(p) > bg::area(*best)) best = &p;
  std::vector<Eigen::Vector2d> out;
  if (best)
    for (size_t i = 0; i + 1 < best->outer().size(); ++i)  // the ring repeats its first point
      out.emplace_back(best->outer()[i].x(), best->outer()[i].y());
  if (out.size() >= 3) return out;
  // Boost.Geometry gives nothing for self-touching footprints: keep the largest piece.
  const std::vector<Eigen::Vector2d>* largest = polys[0];
  for (const auto* p : polys)
    if (std::abs(PolygonArea(*p)) > std::abs(PolygonArea(*largest))) largest = p;
  return *largest;
}

double OverlapShare(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b) {
  BgMulti inter;
  bg::intersection(ToBg(a), ToBg(b), inter);
  const double smaller = std::min(std::abs(PolygonArea(a)), std::abs(PolygonArea(b)));
  return smaller > 0 ? bg::area(inter) / smaller : 0.0;
}

struct UnionFind {
  std::vector<int> up;
  explicit UnionFind(size_t n) : up(n) { std::iota(up.begin(), up.end(), 0); }
  int Find(int i) { return up[i] == i ? i : up[i] = Find(up[i]); }
  void Unite(int a, int b) { up[Find(a)] = Find(b); }
};

// Items of every part flattened, with the part each came from.
template <class T>
struct Flat {
  std::vector<const T*> item;
  std::vector<int> part;
  std::vector<std::vector<int>> index;  // [part][local] -> flat index
};

template <class T, class Get>
Flat<T> Flatten(const std::vector<PartModel>& parts, Get get) {
  Flat<T> f;
  f.index.resize(parts.size());
  for (size_t p = 0; p < parts.size(); ++p)
    for (const T& t : get(parts[p].model)) {
      f.index[p].push_back(static_cast<int>(f.item.size()));
      f.item.push_back(&t);
      f.part.push_back(static_cast<int>(p));
    }
  return f;
}

// Groups of items from different parts that `same` says are one; returns
// flat index -> group, and the groups in order of their first item.
template <class T, class Same>
std::vector<int> Group(const Flat<T>& f, Same same, int* groups) {
  UnionFind uf(f.item.size());
  for (size_t i = 0; i < f.item.size(); ++i)
    for (size_t j = i + 1; j < f.item.size(); ++j)
      if (f.part[i] != f.part[j] && same(*f.item[i], *f.item[j])) uf.Unite(i, j);
  std::map<int, int> id;
  std::vector<int> g(f.item.size());
  for (size_t i = 0; i < f.item.size(); ++i) {
    const int root = uf.Find(i);
    auto it = id.emplace(root, static_cast<int>(id.size())).first;
    g[i] = it->second;
  }
  *groups = static_cast<int>(id.size());
  return g;
}

bool WallsJoin(const Wall& a, const Wall& b, const MergeOptions& o) {
  if (a.length() <= 0 || b.length() <= 0) return false;
  const Eigen::Vector2d ua = (a.end - a.start) / a.length(), ub = (b.end - b.start) / b.length();
  if (std::abs(ua.x() * ub.y() - ua.y() * ub.x()) > std::sin(o.wall_angle_deg * kDeg)) return false;
  const Eigen::Vector2d na(-ua.y(), ua.x());
  if (std::abs(na.dot(0.5 * (b.start + b.end) - a.start)) > o.wall_offset_m) return false;
  if (std::abs(a.thickness_m - b.thickness_m) > o.wall_thickness_tol_m) return false;
  if (std::abs(a.bottom_z - b.bottom_z) > o.level_tol_m ||
      std::abs(a.top_z - b.top_z) > o.level_tol_m)
    return false;
  const double s0 = ua.dot(b.start - a.start), s1 = ua.dot(b.end - a.start);
  const double gap = std::max(std::min(s0, s1) - a.length(), -std::max(s0, s1));
  return gap <= o.wall_gap_m;
}

// One wall from collinear pieces: the longest one's line over all their ends.
Wall JoinWalls(const std::vector<const Wall*>& pieces) {
  const Wall* ref = pieces[0];
  for (const Wall* w : pieces) {
    if (w->length() > ref->length()) ref = w;
  }
  Wall out = *ref;
  const Eigen::Vector2d u = (ref->end - ref->start).normalized();
  double lo = 0, hi = ref->length();
  for (const Wall* w : pieces) {
    for (const Eigen::Vector2d& p : {w->start, w->end}) {
      lo = std::min(lo, u.dot(p - ref->start));
      hi = std::max(hi, u.dot(p - ref->start));
    }
    if (w->thickness_measured && !out.thickness_measured) {
      out.thickness_m = w->thickness_m;
      out.thickness_measured = true;
    }
  }
  out.start = ref->start + lo * u;
  out.end = ref->start + hi * u;
  out.face_length_m = ref->face_length_m + (hi - lo) - ref->length();
  return out;
}

// The item of a group to keep: the first whose part's core holds its point.
template <class T, class Where>
std::vector<int> Keepers(const Flat<T>& f, const std::vector<int>& g, int groups,
                         const std::vector<PartModel>& parts, Where where) {
  std::vector<int> keep(groups, -1);
  for (size_t i = 0; i < f.item.size(); ++i) {
    const bool core = parts[f.part[i]].InCore(where(*f.item[i]));
    if (keep[g[i]] < 0 || (core && !parts[f.part[keep[g[i]]]].InCore(where(*f.item[keep[g[i]]]))))
      keep[g[i]] = static_cast<int>(i);
  }
  return keep;
}

// Rooms or slabs: united across parts when they overlap.
template <class T, class Poly, class Same>
std::vector<int> UnitePolygons(const Flat<T>& f, Poly poly, Same same, const MergeOptions& o,
                               std::vector<std::vector<Eigen::Vector2d>>* polygons, int* groups) {
  std::vector<int> g = Group(
      f,
      [&](const T& a, const T& b) {
        return same(a, b) && OverlapShare(poly(a), poly(b)) >= o.overlap_share;
      },
      groups);
  std::vector<std::vector<const std::vector<Eigen::Vector2d>*>> members(*groups);
  for (size_t i = 0; i < f.item.size(); ++i) members[g[i]].push_back(&poly(*f.item[i]));
  polygons->resize(*groups);
  for (int k = 0; k < *groups; ++k)
    (*polygons)[k] = members[k].size() == 1 ? *members[k][0] : Union(members[k]);
  return g;
}

}  // namespace

namespace {

// The merge in steps; each maps a part's local indices to merged ones.
struct Merger {
  Merger(const std::vector<PartModel>& p, const MergeOptions& opt) : parts(p), o(opt) {}
  const std::vector<PartModel>& parts;
  const MergeOptions& o;
  BuildingModel m;
  Flat<Room> rooms;
  Flat<Wall> walls;
  Flat<Opening> ops;
  Flat<Slab> slabs;
  std::vector<int> room_g, wall_g, op_g, op_host;
  int rejoined = 0;

  int RoomOf(int part, int local) const {
    return local < 0 ? -1 : room_g[rooms.index[part][local]];
  }
  int OpeningOf(int part, int local) const { return local < 0 ? -1 : op_g[ops.index[part][local]]; }
  void Rooms();
  void Walls();
  void Openings();
  void Slabs();
  void Links();
};

void Merger::Rooms() {
  rooms = Flatten<Room>(
      parts, [](const BuildingModel& b) -> const auto& { return b.rooms; });
  int n = 0;
  std::vector<std::vector<Eigen::Vector2d>> polys;
  room_g = UnitePolygons(
      rooms, [](const Room& r) -> const auto& { return r.footprint; },
      [&](const Room& a, const Room& b) {
        return std::abs(a.floor_z - b.floor_z) <= o.level_tol_m;
      },
      o, &polys, &n);
  m.rooms.resize(n);
  std::vector<int> members(n, 0);
  for (size_t i = 0; i < rooms.item.size(); ++i) {
    if (members[room_g[i]]++ > 0) continue;
    m.rooms[room_g[i]] = *rooms.item[i];
    m.rooms[room_g[i]].doors.clear();  // part-local indices; set by Links()
  }
  for (int k = 0; k < n; ++k) {
    Room& r = m.rooms[k];
    r.name = "room_" + std::to_string(k);
    if (members[k] < 2) continue;
    r.footprint = polys[k];
    r.area_m2 = std::abs(PolygonArea(polys[k]));
    r.volume_m3 = r.area_m2 * (r.ceiling_z - r.floor_z);
  }
}

void Merger::Walls() {
  walls = Flatten<Wall>(
      parts, [](const BuildingModel& b) -> const auto& { return b.walls; });
  int n = 0;
  wall_g = Group(
      walls, [&](const Wall& a, const Wall& b) { return WallsJoin(a, b, o); }, &n);
  std::vector<std::vector<const Wall*>> pieces(n);
  std::vector<std::set<int>> wall_rooms(n);
  for (size_t i = 0; i < walls.item.size(); ++i) {
    pieces[wall_g[i]].push_back(walls.item[i]);
    for (int r : walls.item[i]->rooms) wall_rooms[wall_g[i]].insert(RoomOf(walls.part[i], r));
  }
  for (int k = 0; k < n; ++k) {
    m.walls.push_back(JoinWalls(pieces[k]));
    m.walls.back().rooms.assign(wall_rooms[k].begin(), wall_rooms[k].end());
    rejoined += pieces[k].size() > 1;
  }
}

// One door / window per merged wall and place: the copy from the part whose core holds it.
void Merger::Openings() {
  ops = Flatten<Opening>(
      parts, [](const BuildingModel& b) -> const auto& { return b.openings; });
  op_host.resize(ops.item.size());
  for (size_t i = 0; i < ops.item.size(); ++i)
    op_host[i] = wall_g[walls.index[ops.part[i]][ops.item[i]->host_wall]];
  UnionFind uf(ops.item.size());
  for (size_t i = 0; i < ops.item.size(); ++i)
    for (size_t j = i + 1; j < ops.item.size(); ++j)
      if (ops.part[i] != ops.part[j] && op_host[i] == op_host[j] &&
          ops.item[i]->cls == ops.item[j]->cls &&
          (ops.item[i]->center - ops.item[j]->center).norm() <= o.opening_dup_m)
        uf.Unite(i, j);
  std::map<int, int> id;
  op_g.resize(ops.item.size());
  for (size_t i = 0; i < ops.item.size(); ++i)
    op_g[i] = id.emplace(uf.Find(i), static_cast<int>(id.size())).first->second;
  const int n = static_cast<int>(id.size());
  const std::vector<int> keep =
      Keepers(ops, op_g, n, parts, [](const Opening& op) { return op.center; });
  for (int k = 0; k < n; ++k) {
    m.openings.push_back(*ops.item[keep[k]]);
    m.openings.back().host_wall = op_host[keep[k]];
  }
}

void Merger::Slabs() {
  slabs = Flatten<Slab>(
      parts, [](const BuildingModel& b) -> const auto& { return b.slabs; });
  int n = 0;
  std::vector<std::vector<Eigen::Vector2d>> polys;
  const std::vector<int> g = UnitePolygons(
      slabs, [](const Slab& s) -> const auto& { return s.polygon; },
      [&](const Slab& a, const Slab& b) {
        return a.cls == b.cls && std::abs(a.z - b.z) <= o.level_tol_m;
      },
      o, &polys, &n);
  m.slabs.resize(n);
  std::vector<bool> set(n, false);
  for (size_t i = 0; i < slabs.item.size(); ++i) {
    const int k = g[i];
    if (set[k]) continue;
    set[k] = true;
    m.slabs[k] = *slabs.item[i];
    m.slabs[k].polygon = polys[k];
    m.slabs[k].room = RoomOf(slabs.part[i], slabs.item[i]->room);
    m.slabs[k].plane = -1;
  }
}

// The room graph: every part's links in merged indices, a door link
// replacing a passage between the same rooms; the rooms' doors.
void Merger::Links() {
  std::set<std::tuple<int, int, int>> links;
  for (size_t p = 0; p < parts.size(); ++p)
    for (const RoomLink& l : parts[p].model.room_links) {
      int a = RoomOf(p, l.a), b = RoomOf(p, l.b);
      if (a == b) continue;
      if (a > b) std::swap(a, b);
      links.insert({a, b, OpeningOf(p, l.opening)});
    }
  std::set<std::pair<int, int>> by_door;
  for (const auto& [a, b, d] : links)
    if (d >= 0) by_door.insert({a, b});
  for (const auto& [a, b, d] : links) {
    if (d < 0 && by_door.count({a, b})) continue;
    m.room_links.push_back({a, b, d});
    if (d >= 0) {
      m.rooms[a].doors.push_back(d);
      m.rooms[b].doors.push_back(d);
    }
  }
  // Doors to unscanned space are in no link: keep each part's room doors too.
  for (size_t i = 0; i < rooms.item.size(); ++i)
    for (int d : rooms.item[i]->doors) {
      const int k = OpeningOf(rooms.part[i], d);
      if (k >= 0) m.rooms[room_g[i]].doors.push_back(k);
    }
  for (Room& r : m.rooms) {
    std::sort(r.doors.begin(), r.doors.end());
    r.doors.erase(std::unique(r.doors.begin(), r.doors.end()), r.doors.end());
  }
}

}  // namespace

BuildingModel MergeModels(const std::vector<PartModel>& parts, const MergeOptions& o,
                          nlohmann::json* summary) {
  o.Check();
  Merger g(parts, o);
  g.m.frame = parts.at(0).model.frame;
  g.Rooms();  // first: walls, slabs and openings refer to them
  g.Walls();
  g.Openings();
  g.Slabs();
  g.Links();
  if (summary) {
    *summary = {{"parts", parts.size()},
                {"walls_in", g.walls.item.size()},
                {"walls_out", g.m.walls.size()},
                {"walls_rejoined", g.rejoined},
                {"openings_in", g.ops.item.size()},
                {"openings_out", g.m.openings.size()},
                {"rooms_in", g.rooms.item.size()},
                {"rooms_out", g.m.rooms.size()},
                {"slabs_in", g.slabs.item.size()},
                {"slabs_out", g.m.slabs.size()}};
  }
  return std::move(g.m);
}

}  // namespace scan2bim
