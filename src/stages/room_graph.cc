// Room adjacency: free interfaces between labels and doors between rooms.
#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "internal/rooms_graph.h"

namespace scan2bim::stages::internal::rooms {
namespace {

bool InWall(const WallTest& t, const Eigen::Vector2d& mid, const Eigen::Vector2d& axis) {
  for (const WallLine& w : t.walls) {
    if (std::abs(w.n.dot(axis)) < t.cos_angle) continue;
    if (std::abs(w.n.dot(mid) - w.d) > t.gap_m) continue;
    Eigen::Vector2d lo = w.lo.array() - t.margin_m, hi = w.hi.array() + t.margin_m;
    if ((mid.array() >= lo.array()).all() && (mid.array() <= hi.array()).all()) return true;
  }
  return false;
}

int LabelAt(const VoxelGrid& g, const Eigen::Vector3d& p, double voxel_m) {
  const Voxel* v = g.Find(int(std::floor(p.x() / voxel_m)), int(std::floor(p.y() / voxel_m)),
                          int(std::floor(p.z() / voxel_m)));
  return v && v->state == kEmpty ? v->label : -1;
}

// Whether interface f joins its labels into one room: wide and mostly off
// walls, or wider off walls than a doorway.
bool Merges(const Interface& f, double voxel_m, double min_interface_m2, double max_wall_ratio,
            double free_area_m2) {
  const double area = f.faces * voxel_m * voxel_m;
  const double free_area = (f.faces - f.wall_faces) * voxel_m * voxel_m;
  return (area >= min_interface_m2 && f.wall_faces <= max_wall_ratio * f.faces) ||
         free_area >= free_area_m2;
}

// Union-find root with path halving.
int Root(std::vector<int>* parent, int x) {
  while ((*parent)[x] != x) x = (*parent)[x] = (*parent)[(*parent)[x]];
  return x;
}

}  // namespace

std::vector<Interface> FindInterfaces(const VoxelGrid& g, const std::vector<Key>& voxels,
                                      double voxel_m, const WallTest& test) {
  std::map<std::pair<int, int>, Interface> found;
  for (Key key : voxels) {
    int c[3];
    Unpack(key, &c[0], &c[1], &c[2]);
    const Voxel* v = g.Find(c[0], c[1], c[2]);
    if (v->label < 0) continue;
    const int la = v->label;
    for (int axis = 0; axis < 3; ++axis) {  // the +axis face only: each face once
      int n[3] = {c[0], c[1], c[2]};
      ++n[axis];
      const Voxel* w = g.Find(n[0], n[1], n[2]);
      if (!w || w->state != kEmpty || w->label < 0 || w->label == la) continue;
      auto id = std::minmax(la, w->label);
      Interface& f = found[{id.first, id.second}];
      f.a = id.first;
      f.b = id.second;
      ++f.faces;
      if (axis == 2) continue;  // horizontal faces are never in a wall
      Eigen::Vector2d mid((c[0] + 0.5) * voxel_m, (c[1] + 0.5) * voxel_m);
      mid[axis] += 0.5 * voxel_m;
      f.wall_faces += InWall(test, mid, Eigen::Vector2d::Unit(axis));
    }
  }
  std::vector<Interface> out;
  for (const auto& kv : found) out.push_back(kv.second);
  return out;
}

std::vector<int> MergeFragments(int first_pass, int labels,
                                const std::vector<Interface>& interfaces,
                                const std::vector<char>& crosses_wall, double voxel_m,
                                double min_interface_m2, double max_wall_ratio,
                                double free_area_m2) {
  std::vector<int> parent(labels);
  for (int l = 0; l < labels; ++l) parent[l] = l;
  std::vector<const Interface*> mixed;  // a first-pass label and a small-room one
  for (const Interface& f : interfaces) {
    if (!Merges(f, voxel_m, min_interface_m2, max_wall_ratio, free_area_m2)) continue;
    if ((f.a < first_pass) != (f.b < first_pass))
      mixed.push_back(&f);
    else
      parent[Root(&parent, f.a)] = Root(&parent, f.b);
  }
  // A set of small-room labels through a wall joins the first-pass group it
  // shares the most free faces with; any other joins all its groups.
  std::map<int, std::map<int, int>> free_faces;  // small set -> first-pass group -> faces
  std::map<int, bool> through_wall;              // small set -> a label crosses a wall
  for (const Interface* f : mixed)
    free_faces[Root(&parent, f->b)][Root(&parent, f->a)] += f->faces - f->wall_faces;
  for (int l = first_pass; l < labels; ++l)
    if (crosses_wall[l]) through_wall[Root(&parent, l)] = true;
  for (const auto& [set, groups] : free_faces) {
    auto best = groups.begin();
    for (auto it = groups.begin(); it != groups.end(); ++it)
      if (it->second > best->second) best = it;
    if (through_wall.count(set)) {
      parent[set] = best->first;  // set is a root: the first-pass roots stay roots
      continue;
    }
    for (const auto& group : groups) parent[Root(&parent, group.first)] = Root(&parent, set);
  }
  // Number the groups by their smallest label (deterministic, order preserving).
  std::map<int, int> number_of_root;
  std::vector<int> out(labels);
  for (int l = 0; l < labels; ++l) {
    auto it = number_of_root.emplace(Root(&parent, l), int(number_of_root.size())).first;
    out[l] = it->second;
  }
  return out;
}

std::vector<RoomAdjacency> DoorAdjacency(const VoxelGrid& g, double voxel_m,
                                         const std::vector<int>& room_of_label,
                                         const std::vector<Opening>& doors,
                                         const std::vector<Plane>& planes, double probe_m,
                                         std::vector<Room>* rooms) {
  std::map<int, const Plane*> by_id;
  for (const Plane& p : planes) by_id[p.id] = &p;
  std::vector<RoomAdjacency> edges;
  for (size_t d = 0; d < doors.size(); ++d) {
    const Opening& door = doors[d];
    auto it = by_id.find(door.host_plane);
    if (it == by_id.end()) continue;
    Eigen::Vector3d n(it->second->normal.x(), it->second->normal.y(), 0);
    if (n.norm() == 0) continue;
    n.normalize();
    // Walk outwards on both sides until a labelled voxel: the leaf or the
    // reveals may hide the first layers.
    // The majority room over [probe/2, 3 probe/2] on each side: the labels
    // of two rooms meet somewhere in the doorway, and the leaf or the
    // reveals may hide the first layers.
    int side_room[2] = {-1, -1};
    for (int s = 0; s < 2; ++s) {
      const double sign = s == 0 ? 1.0 : -1.0;
      std::map<int, int> votes;
      for (double t = 0.5 * probe_m; t <= 1.5 * probe_m + 1e-9; t += 0.5 * voxel_m) {
        int l = LabelAt(g, door.center + sign * t * n, voxel_m);
        if (l >= 0 && l < int(room_of_label.size())) ++votes[room_of_label[l]];
      }
      int best = 0;
      for (const auto& kv : votes)
        if (kv.second > best) best = kv.second, side_room[s] = kv.first;
    }
    for (int s = 0; s < 2; ++s) {
      int r = side_room[s];
      if (r < 0) continue;
      auto& list = (*rooms)[r].doors;
      if (std::find(list.begin(), list.end(), int(d)) == list.end()) list.push_back(int(d));
    }
    if (side_room[0] >= 0 && side_room[1] >= 0 && side_room[0] != side_room[1]) {
      RoomAdjacency e;
      e.a = std::min(side_room[0], side_room[1]);
      e.b = std::max(side_room[0], side_room[1]);
      e.door = int(d);
      edges.push_back(e);
    }
  }
  std::sort(edges.begin(), edges.end(), [](const RoomAdjacency& x, const RoomAdjacency& y) {
    return std::tie(x.a, x.b, x.door) < std::tie(y.a, y.b, y.door);
  });
  return edges;
}

}  // namespace scan2bim::stages::internal::rooms
