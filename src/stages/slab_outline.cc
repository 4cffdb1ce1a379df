#include "internal/slab_outline.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "internal/rooms_footprint.h"
#include "internal/slab_raster.h"

namespace scan2bim::stages::internal {
namespace {

// Own points covering less than this share of the room's footprint are a
// cropped floor or ceiling: the footprint stands in for them.
constexpr double kMinOwnCover = 0.3;
// A further part of a room's slab (a wall between, rooms merged without
// sensor origins) must hold at least this much area of own points and lie
// this much inside the room's own footprint (not in the margin around it).
constexpr double kMinPartArea = 1.0;
constexpr double kMinPartInside = 0.8;
// A ring of walls around most of a room's footprint and at most this much
// larger bounds its slab, also where the footprint stops short of the walls
// (space hidden behind a door leaf); a larger one holds other rooms too.
constexpr double kEnclosureSlack = 1.25;
// Slab edges this many cells from a wall face are moved onto it.
constexpr double kSnapCells = 2.0;
constexpr double kSnapAngleDeg = 10.0;
// Wall faces are searched this far beyond their ends when snapping.
constexpr double kSnapMargin = 0.3;

// Cells whose centre lies in a wall's solid grown by half a cell (so that no
// 4-connected path slips between the cells of a slanted wall): the index of
// the wall in `walls`, -1 elsewhere.
std::vector<int> WallCells(const Grid& g, const std::vector<const Wall*>& walls) {
  std::vector<int> m(g.size(), -1);
  for (size_t k = 0; k < walls.size(); ++k) {
    const Wall* w = walls[k];
    const double len = w->length();
    if (len <= 0) continue;
    const Eigen::Vector2d u = (w->end - w->start) / len, n(-u.y(), u.x());
    const double half = 0.5 * w->thickness_m + 0.5 * g.cell, grow = 0.5 * g.cell;
    Eigen::Vector2d lo = w->start, hi = w->start;
    for (double s : {-grow, len + grow})
      for (double r : {-half, half}) {
        const Eigen::Vector2d q = w->start + s * u + r * n;
        lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
      }
    for (int j = std::max(g.j0, g.Col(lo.y())); j <= std::min(g.j0 + g.h - 1, g.Col(hi.y())); ++j)
      for (int i = std::max(g.i0, g.Col(lo.x())); i <= std::min(g.i0 + g.w - 1, g.Col(hi.x()));
           ++i) {
        const Eigen::Vector2d c((i + 0.5) * g.cell, (j + 0.5) * g.cell);
        const double s = u.dot(c - w->start), r = n.dot(c - w->start);
        if (s >= -grow && s <= len + grow && std::abs(r) <= half) m[g.Index(i, j)] = int(k);
      }
  }
  return m;
}

// Closes the gap between the slab and the face of a wall in front of it (the
// foot of a wall hidden by furniture): along each face, the cells from the
// face to the first slab cell within `depth`.
void FillToWalls(const Grid& g, const std::vector<const Wall*>& walls, double depth, Mask* slab) {
  const double step = 0.5 * g.cell;
  std::vector<size_t> run;
  for (const Wall* w : walls) {
    const double len = w->length();
    if (len <= 0) continue;
    const Eigen::Vector2d u = (w->end - w->start) / len;
    for (double side : {1.0, -1.0}) {
      const Eigen::Vector2d n = side * w->normal;
      for (double s = 0; s <= len; s += step) {
        const Eigen::Vector2d foot = w->start + s * u + 0.5 * w->thickness_m * n;
        run.clear();
        for (double r = step; r <= depth; r += step) {
          const long k = g.At(foot + r * n);
          if (k < 0) break;
          if ((*slab)[k]) {
            for (size_t c : run) (*slab)[c] = 1;
            break;
          }
          run.push_back(size_t(k));
        }
      }
    }
  }
}

// Where no wall was joined, a wall's line still bounds the room: each free end
// continued as a wall piece while its line runs over the slab, up to
// `length` and the wall's own length (a short piece of wall tells little
// about a line across the room); the slab then stops at the wall's line
// instead of running on through an opening next to the wall's end.
std::vector<Wall> FreeEndExtensions(const Grid& g, const Mask& slab,
                                    const std::vector<const Wall*>& walls, double length) {
  std::vector<Wall> out;
  for (const Wall* w : walls) {
    const double len = w->length();
    if (len <= 0 || length <= 0) continue;
    const Eigen::Vector2d u = (w->end - w->start) / len;
    for (int end = 0; end < 2; ++end) {
      const Eigen::Vector2d e = end ? w->end : w->start;
      bool joined = false;
      for (const Wall* o : walls) {
        if (o == w || o->length() <= 0) continue;
        const Eigen::Vector2d ou = (o->end - o->start).normalized();
        const double s = std::clamp(ou.dot(e - o->start), 0.0, o->length());
        joined = joined || (o->start + s * ou - e).norm() <= 0.5 * o->thickness_m + 1e-3;
      }
      if (joined) continue;
      const Eigen::Vector2d dir = (end ? 1.0 : -1.0) * u;
      double reach = 0;
      for (double r = 0; r <= std::min(length, len); r += 0.5 * g.cell) {
        const long k = g.At(e + r * dir);
        if (k < 0 || !slab[k]) break;
        reach = r;
      }
      if (reach <= 0) continue;
      Wall x = *w;
      x.start = e;
      x.end = e + reach * dir;
      out.push_back(x);
    }
  }
  return out;
}

// The parts of `keep` that make the slab: the component with most own cells,
// and the components next to it across a wall that was seen from their side
// too (a two-sided wall, or one facing them), inside the footprint and
// holding kMinPartArea of own points. A part behind a wall seen only from
// the main part was seen through an opening.
std::vector<Mask> SlabParts(const Grid& g, const Mask& keep, const Mask& own, const Mask& footprint,
                            const std::vector<int>& wall, const std::vector<const Wall*>& bounds) {
  std::vector<int> label;
  const int count = Components(g, keep, &label);
  if (count == 0) return {};
  std::vector<size_t> n_own(count, 0), n_all(count, 0), n_in(count, 0);
  for (size_t k = 0; k < g.size(); ++k)
    if (label[k] >= 0) {
      ++n_all[label[k]];
      n_own[label[k]] += own[k] ? 1 : 0;
      n_in[label[k]] += footprint[k] ? 1 : 0;
    }
  int main = 0;
  for (int l = 1; l < count; ++l)
    if (n_own[l] > n_own[main] || (n_own[l] == n_own[main] && n_all[l] > n_all[main])) main = l;
  // Per wall: the parts its cells touch, and on which side of it.
  std::vector<std::set<int>> touches(bounds.size());
  std::set<std::pair<int, int>> faced;  // (wall, part) with the part on the wall's seen side
  for (size_t k = 0; k < g.size(); ++k) {
    if (wall[k] < 0) continue;
    const int i = int(k % g.w), j = int(k / g.w);
    const int ni[4] = {i + 1, i - 1, i, i}, nj[4] = {j, j, j + 1, j - 1};
    for (int t = 0; t < 4; ++t) {
      if (ni[t] < 0 || nj[t] < 0 || ni[t] >= g.w || nj[t] >= g.h) continue;
      const size_t n = size_t(nj[t]) * g.w + ni[t];
      if (label[n] < 0) continue;
      const Wall* w = bounds[wall[k]];
      touches[wall[k]].insert(label[n]);
      if (w->normal.dot(g.Centre(n) - w->start) > 0) faced.insert({wall[k], label[n]});
    }
  }
  std::vector<char> kept(count, 0);
  kept[main] = 1;
  const size_t min_own = size_t(kMinPartArea / (g.cell * g.cell));
  for (size_t w = 0; w < bounds.size(); ++w) {
    if (!touches[w].count(main)) continue;
    for (int l : touches[w])
      if (l != main && n_own[l] >= min_own && n_in[l] >= kMinPartInside * n_all[l] &&
          (bounds[w]->thickness_measured || faced.count({int(w), l})))
        kept[l] = 1;
  }
  std::vector<Mask> parts;
  for (int l = 0; l < count; ++l) {
    if (!kept[l]) continue;
    Mask m(g.size(), 0);
    for (size_t k = 0; k < g.size(); ++k) m[k] = label[k] == l;
    parts.push_back(std::move(m));
  }
  return parts;
}

// Adds to `room` the space enclosed by walls that holds most of the room's
// footprint, unless it is more than kEnclosureSlack times larger.
void AddEnclosure(const Grid& g, const Mask& footprint, const Mask& open, const Mask& solid,
                  Mask* room) {
  Mask enclosed(g.size(), 0);
  size_t n_foot = 0;
  for (size_t k = 0; k < g.size(); ++k) {
    enclosed[k] = !open[k] && !solid[k];
    n_foot += footprint[k] ? 1 : 0;
  }
  std::vector<int> label;
  const int count = Components(g, enclosed, &label);
  std::vector<size_t> n_all(count, 0), n_in(count, 0);
  for (size_t k = 0; k < g.size(); ++k)
    if (label[k] >= 0) ++n_all[label[k]], n_in[label[k]] += footprint[k] ? 1 : 0;
  for (int l = 0; l < count; ++l) {
    if (2 * n_in[l] < n_foot || n_all[l] > kEnclosureSlack * n_foot) continue;
    for (size_t k = 0; k < g.size(); ++k)
      if (label[k] == l) (*room)[k] = 1;
  }
}

std::vector<rooms::WallLine> FaceLines(const std::vector<const Wall*>& walls) {
  std::vector<rooms::WallLine> lines;
  for (const Wall* w : walls) {
    for (double side : {1.0, -1.0}) {
      rooms::WallLine l;
      l.n = side * w->normal;
      l.d = l.n.dot(w->start) + 0.5 * w->thickness_m;
      l.lo = w->start.cwiseMin(w->end).array() - 0.5 * w->thickness_m;
      l.hi = w->start.cwiseMax(w->end).array() + 0.5 * w->thickness_m;
      lines.push_back(l);
    }
  }
  return lines;
}

// The part's outline, simplified and snapped onto the wall faces.
std::vector<Eigen::Vector2d> Trace(const Grid& g, const Mask& part,
                                   const std::vector<rooms::WallLine>& faces) {
  std::vector<rooms::Cell2> cells;
  for (size_t k = 0; k < g.size(); ++k)
    if (part[k]) cells.emplace_back(g.i0 + int(k % g.w), g.j0 + int(k / g.w));
  std::vector<Eigen::Vector2d> outline = rooms::OutlineOfCells(cells, g.cell);
  outline = rooms::SimplifyClosed(outline, g.cell);
  auto snapped = rooms::SnapEdges(outline, faces, kSnapCells * g.cell,
                                  std::cos(kSnapAngleDeg * M_PI / 180.0), kSnapMargin, 0.0);
  // Snapping may fold a polygon with short edges: keep the cell outline then.
  if (rooms::SignedArea(snapped) > 0.5 * rooms::SignedArea(outline)) outline = snapped;
  return rooms::CleanPolygon(outline);
}

}  // namespace

std::vector<std::vector<Eigen::Vector2d>> SlabOutlines(const std::vector<Eigen::Vector2d>& xy,
                                                       const std::vector<const Wall*>& walls,
                                                       const std::vector<Eigen::Vector2d>& limit,
                                                       const ModelOptions& o) {
  const std::vector<Eigen::Vector2d>& span = limit.empty() ? xy : limit;
  if (span.empty()) return {};
  Grid g;
  g.cell = o.slab_cell_m;
  const int close = int(std::round(o.slab_close_m / g.cell));
  const int margin = int(std::round(o.slab_room_margin_m / g.cell));
  Eigen::Vector2d lo = span[0], hi = span[0];
  for (const auto& p : span) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const int pad = close + margin + 2;
  g.i0 = g.Col(lo.x()) - pad;
  g.j0 = g.Col(lo.y()) - pad;
  g.w = g.Col(hi.x()) + pad + 1 - g.i0;
  g.h = g.Col(hi.y()) + pad + 1 - g.j0;

  Mask own(g.size(), 0), room(g.size(), 1), footprint(g.size(), 1);
  for (const auto& p : xy) {
    const long k = g.At(p);
    if (k >= 0) own[k] = 1;
  }
  // The own points closed over clutter shadows and sparse sampling, holes filled.
  Mask slab = Not(Dilate(g, Not(Dilate(g, own, close)), close));
  const Mask outside = Flood(g, Not(slab), Border(g));
  for (size_t k = 0; k < g.size(); ++k) slab[k] = !outside[k];
  if (!limit.empty()) {
    footprint = PolygonCells(g, limit);
    size_t n_foot = 0, n_slab = 0;
    for (size_t k = 0; k < g.size(); ++k) {
      n_foot += footprint[k];
      n_slab += footprint[k] && slab[k];
    }
    if (n_slab < kMinOwnCover * n_foot) own = slab = footprint;
    room = Dilate(g, footprint, margin);
  }
  FillToWalls(g, walls, 2.0 * o.slab_close_m, &slab);
  // And what a closed ring of walls encloses; never the walls themselves.
  const std::vector<Wall> extensions = FreeEndExtensions(g, slab, walls, o.slab_wall_extension_m);
  std::vector<const Wall*> bounds(walls);
  for (const Wall& x : extensions) bounds.push_back(&x);
  const std::vector<int> wall = WallCells(g, bounds);
  Mask solid(g.size(), 0);
  for (size_t k = 0; k < g.size(); ++k) solid[k] = wall[k] >= 0;
  const Mask open = Flood(g, Not(solid), Border(g));
  if (!limit.empty()) AddEnclosure(g, footprint, open, solid, &room);
  Mask keep(g.size(), 0);
  for (size_t k = 0; k < g.size(); ++k) keep[k] = (slab[k] || !open[k]) && room[k] && !solid[k];
  std::vector<std::vector<Eigen::Vector2d>> out;
  const std::vector<rooms::WallLine> faces = FaceLines(walls);
  for (const Mask& part : SlabParts(g, keep, own, footprint, wall, bounds)) {
    std::vector<Eigen::Vector2d> outline = Trace(g, part, faces);
    if (outline.size() >= 3) out.push_back(std::move(outline));
  }
  return out;
}

}  // namespace scan2bim::stages::internal
