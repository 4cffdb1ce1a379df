// Stage "rooms": footprint cells completed by the shadows a room encloses and
// trimmed at the wall faces (see internal/rooms_cells.h).
#include <algorithm>
#include <cmath>
#include <map>

#include "internal/rooms_cells.h"

namespace scan2bim::stages::internal::rooms {
namespace {

// Owners of a plan raster cell besides a room index.
enum : int { kFreeCell = -1, kBarrierCell = -2, kOutCell = -3, kSharedCell = -4 };

// A room encloses an unobserved part when at least this share of the part's
// border with rooms is its own: a wall corner that no ray reached may let a
// shadow touch the next room at a cell or two; a part between rooms (the
// unseen end of a corridor behind a door) borders both at length.
constexpr double kEnclosingShare = 0.8;

struct Raster {
  int i0 = 0, j0 = 0, w = 0, h = 0;
  std::vector<int> owner;
  bool In(int i, int j) const { return i >= i0 && j >= j0 && i < i0 + w && j < j0 + h; }
  int& At(int i, int j) { return owner[size_t(j - j0) * w + (i - i0)]; }
};

// Raster over the inside cells plus a one-cell border, outside everywhere.
// The wall face facing room cell c that passes between it and free cell f
// (behind the face, c in front of it or holding it): the room lies behind a
// wall there whose other side was not seen (a face's extent is the part
// observed; its line goes on); -1 if none.
int AcrossFace(const std::vector<WallLine>& faces, double cos_angle, double cell_m, const Cell2& f,
               const Cell2& c) {
  const Eigen::Vector2d step(c.first - f.first, c.second - f.second);
  const Eigen::Vector2d pf = cell_m * Eigen::Vector2d(f.first + 0.5, f.second + 0.5);
  const Eigen::Vector2d pc = pf + cell_m * step;
  for (size_t k = 0; k < faces.size(); ++k) {
    const WallLine& w = faces[k];
    if (w.n.dot(step) >= cos_angle && w.n.dot(pf) - w.d < 0 && w.n.dot(pc) - w.d >= -0.5 * cell_m)
      return int(k);
  }
  return -1;
}

Raster RasterOver(const std::vector<Cell2>& inside) {
  Raster r;
  int i1 = inside[0].first, j1 = inside[0].second;
  r.i0 = i1, r.j0 = j1;
  for (const Cell2& c : inside) {
    r.i0 = std::min(r.i0, c.first), r.j0 = std::min(r.j0, c.second);
    i1 = std::max(i1, c.first), j1 = std::max(j1, c.second);
  }
  r.i0 -= 1, r.j0 -= 1;
  r.w = i1 - r.i0 + 2, r.h = j1 - r.j0 + 2;
  r.owner.assign(size_t(r.w) * r.h, kOutCell);
  return r;
}

}  // namespace

std::vector<Cell2> StoreyPlanCells(const std::vector<Key>& keys, const Storey& st, bool occupied,
                                   double v) {
  std::vector<Cell2> out;
  for (Key key : keys) {
    int i, j, k;
    Unpack(key, &i, &j, &k);
    const double zc = (k + 0.5) * v;
    if (occupied ? zc > st.floor_z + v && zc < st.ceiling_z - v
                 : k >= st.band_lo && k <= st.band_hi)
      out.emplace_back(i, j);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<Cell2> DoorwayCells(const std::vector<Plane>& planes, const std::vector<Opening>& doors,
                                double depth, double v) {
  std::map<int, const Plane*> plane_by_id;
  for (const Plane& p : planes) plane_by_id[p.id] = &p;
  std::vector<Cell2> out;
  for (const Opening& d : doors) {
    auto it = plane_by_id.find(d.host_plane);
    if (it == plane_by_id.end()) continue;
    Eigen::Vector2d n(it->second->normal.x(), it->second->normal.y());
    if (n.norm() < 1e-6) continue;
    n.normalize();
    const Eigen::Vector2d t(-n.y(), n.x()), c = d.center.head<2>();
    const double reach = 0.5 * d.width_m + depth;
    for (int i = CellOf(c.x() - reach, v); i <= CellOf(c.x() + reach, v); ++i)
      for (int j = CellOf(c.y() - reach, v); j <= CellOf(c.y() + reach, v); ++j) {
        const Eigen::Vector2d q = Eigen::Vector2d((i + 0.5) * v, (j + 0.5) * v) - c;
        if (std::abs(t.dot(q)) <= 0.5 * d.width_m && std::abs(n.dot(q)) <= depth)
          out.emplace_back(i, j);
      }
  }
  return out;
}

size_t FillShadows(const std::vector<Cell2>& inside, const std::vector<Cell2>& barrier,
                   const std::vector<WallLine>& faces, const std::vector<double>& thickness,
                   double cos_angle, double cell_m, const std::vector<char>& kept,
                   std::vector<std::set<Cell2>*> rooms) {
  if (inside.empty()) return 0;
  Raster r = RasterOver(inside);
  for (const Cell2& c : inside) r.At(c.first, c.second) = kFreeCell;
  for (size_t l = 0; l < rooms.size(); ++l)
    for (const Cell2& c : *rooms[l]) {
      if (!r.In(c.first, c.second)) continue;
      int& o = r.At(c.first, c.second);
      o = o >= 0 && o != int(l) ? kSharedCell : int(l);
    }
  // A wall seen at a grazing angle leaves empty voxels between its points:
  // its column still bounds the rooms on either side.
  for (const Cell2& c : barrier)
    if (r.In(c.first, c.second) && r.At(c.first, c.second) != kOutCell)
      r.At(c.first, c.second) = kBarrierCell;
  const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
  size_t added = 0;
  std::vector<Cell2> part;
  for (int j = r.j0; j < r.j0 + r.h; ++j)
    for (int i = r.i0; i < r.i0 + r.w; ++i) {
      if (r.At(i, j) != kFreeCell) continue;
      // One part of free cells; the rooms around it, by cell sides shared.
      part.assign(1, {i, j});
      r.At(i, j) = kBarrierCell;  // visited
      std::map<int, int> sides;
      std::set<int> crossed;  // faces between the part and a room behind them
      int total = 0;
      for (size_t q = 0; q < part.size(); ++q)
        for (int t = 0; t < 4; ++t) {
          const int a = part[q].first + di[t], b = part[q].second + dj[t];
          const int o = r.In(a, b) ? r.At(a, b) : kOutCell;
          if (o == kFreeCell) {
            r.At(a, b) = kBarrierCell;
            part.emplace_back(a, b);
          } else if (o >= 0) {  // (cells of several rooms, one above the other, count not)
            const int face = AcrossFace(faces, cos_angle, cell_m, part[q], {a, b});
            if (face >= 0) crossed.insert(face);
            if (face < 0) ++sides[o], ++total;
          }
        }
      int owner = -1;
      for (const auto& [l, n] : sides)
        if (n >= kEnclosingShare * total) owner = l;
      if (owner < 0 || !kept[owner]) continue;
      // The part ends at the faces it met: the cells behind one, less than its
      // wall's thickness deep, are that wall.
      for (const Cell2& c : part) {
        const Eigen::Vector2d p = cell_m * Eigen::Vector2d(c.first + 0.5, c.second + 0.5);
        bool in_wall = false;
        for (int k : crossed) {
          const double ahead = faces[k].n.dot(p) - faces[k].d;
          in_wall = in_wall || (ahead < 0 && -ahead < thickness[k]);
        }
        if (!in_wall) added += rooms[owner]->insert(c).second;
      }
    }
  return added;
}

std::vector<double> FaceThickness(const std::vector<WallLine>& walls, double max_m,
                                  double cos_parallel) {
  std::vector<double> t(walls.size(), -1), found;
  for (size_t f = 0; f < walls.size(); ++f) {
    const WallLine& a = walls[f];
    for (const WallLine& b : walls) {
      if (a.n.dot(b.n) > -cos_parallel) continue;
      const double behind = a.d - a.n.dot(0.5 * (b.lo + b.hi));
      if (behind <= 0 || behind > max_m) continue;
      // The two faces of one wall: their extents overlap once grown across it.
      if ((a.lo.array() - max_m > b.hi.array()).any() ||
          (b.lo.array() > a.hi.array() + max_m).any())
        continue;
      t[f] = t[f] < 0 ? behind : std::min(t[f], behind);
    }
    if (t[f] > 0) found.push_back(t[f]);
  }
  double fallback = max_m;
  if (!found.empty()) {
    std::nth_element(found.begin(), found.begin() + found.size() / 2, found.end());
    fallback = found[found.size() / 2];
  }
  for (double& x : t)
    if (x < 0) x = fallback;
  return t;
}

std::vector<Cell2> FaceCells(const std::vector<WallLine>& walls, double cell_m) {
  std::vector<Cell2> out;
  for (const WallLine& w : walls) {
    const double half = 0.5 * cell_m * (std::abs(w.n.x()) + std::abs(w.n.y()));
    const int i0 = int(std::floor(w.lo.x() / cell_m)), i1 = int(std::floor(w.hi.x() / cell_m));
    const int j0 = int(std::floor(w.lo.y() / cell_m)), j1 = int(std::floor(w.hi.y() / cell_m));
    for (int i = i0; i <= i1; ++i)
      for (int j = j0; j <= j1; ++j) {
        const Eigen::Vector2d c((i + 0.5) * cell_m, (j + 0.5) * cell_m);
        if (std::abs(w.n.dot(c) - w.d) <= half) out.emplace_back(i, j);
      }
  }
  return out;
}

size_t DropWallCells(const std::vector<WallLine>& walls, const std::vector<double>& thickness,
                     double cell_m, double margin_m, std::set<Cell2>* cells) {
  size_t dropped = 0;
  for (auto it = cells->begin(); it != cells->end();) {
    const Eigen::Vector2d p((it->first + 0.5) * cell_m, (it->second + 0.5) * cell_m);
    bool in_wall = false;
    for (size_t f = 0; f < walls.size() && !in_wall; ++f) {
      const WallLine& w = walls[f];
      const double ahead = w.n.dot(p) - w.d;  // < 0 behind the face
      in_wall = ahead < 0 && -ahead < thickness[f] &&
                (p.array() >= w.lo.array() - margin_m).all() &&
                (p.array() <= w.hi.array() + margin_m).all();
    }
    if (in_wall) {
      it = cells->erase(it);
      ++dropped;
    } else {
      ++it;
    }
  }
  return dropped;
}

}  // namespace scan2bim::stages::internal::rooms
