// Stage "rooms": small-room labels that pass through a doorway (see
// internal/rooms_graph.h).
#include <algorithm>

#include "internal/rooms_graph.h"

namespace scan2bim::stages::internal::rooms {
namespace {

// Whether the free voxel (i, j, k) lies under something inside its storey's
// band (a door's head), not open up to the ceiling: a doorway, not the
// free strip behind a face whose far side no ray reached.
bool UnderAHead(const VoxelGrid& g, const std::vector<Storey>& storeys, int i, int j, int k) {
  for (const Storey& st : storeys) {
    if (k < st.band_lo || k > st.band_hi) continue;
    for (int kk = k + 1; kk < st.band_hi; ++kk) {
      const Voxel* w = g.Find(i, j, kk);
      if (w && w->state == kOccupied) return true;
    }
  }
  return false;
}

// Reach of the sides of a wall looked at for a core through its doorway
// (metres from the face): a core larger than a doorway's surroundings may
// pass a wall's end, not through it.
constexpr double kDoorwaySideM = 1.0;

}  // namespace

std::vector<char> LabelsThroughWalls(const VoxelGrid& g, const std::vector<Key>& inside,
                                     const std::vector<Storey>& storeys, const WallTest& walls,
                                     int first_pass, int labels, const RoomOptions& o) {
  const double v = o.room_voxel_m;
  const size_t n_walls = walls.walls.size();
  std::vector<uint8_t> sides(size_t(labels - first_pass) * n_walls, 0);
  for (Key key : inside) {
    int i, j, k;
    Unpack(key, &i, &j, &k);
    const int l = g.Find(i, j, k)->label;
    if (l < first_pass) continue;
    const Eigen::Vector2d c((i + 0.5) * v, (j + 0.5) * v);
    for (size_t w = 0; w < n_walls; ++w) {
      const WallLine& wall = walls.walls[w];
      if ((c.array() < wall.lo.array() - o.room_wall_margin_m).any() ||
          (c.array() > wall.hi.array() + o.room_wall_margin_m).any())
        continue;
      const double ahead = wall.n.dot(c) - wall.d;
      if (ahead > kDoorwaySideM || ahead < -o.room_wall_gap_m - kDoorwaySideM) continue;
      uint8_t& s = sides[size_t(l - first_pass) * n_walls + w];
      if (ahead > 0.5 * v || ahead < -o.room_wall_gap_m) {
        s |= ahead > 0 ? 1 : 2;
        continue;
      }
      if (ahead > -0.5 * v) continue;  // the face's own column
      // In the wall's thickness: a doorway only between its ends (the face
      // spans the head over it), not past one.
      const Eigen::Vector2d t(-wall.n.y(), wall.n.x());
      const double along = t.dot(c), a = t.dot(wall.lo), b = t.dot(wall.hi);
      if (along >= std::min(a, b) && along <= std::max(a, b) && UnderAHead(g, storeys, i, j, k))
        s |= 4;
    }
  }
  std::vector<char> out(labels, 0);
  for (int l = first_pass; l < labels; ++l)
    for (size_t w = 0; w < n_walls && !out[l]; ++w)
      out[l] = sides[size_t(l - first_pass) * n_walls + w] == 7;
  return out;
}

}  // namespace scan2bim::stages::internal::rooms
