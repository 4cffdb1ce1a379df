// Candidate rectangles, their fitting and the doorway / window rules of
// paper 000 §4.3-4.4.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "internal/openings_raster.h"
#include "internal/openings_windows.h"
#include "scan2bim/core/math.h"

namespace scan2bim::stages::internal {
namespace {

// The wall around an opening: a strip this wide on each side (a few of the
// sparsest sample spacings of a far 1-degree scan, 20-30 cm) ...
constexpr double kSurroundM = 0.3;
// ... whose density of wall points the opening's inside stays below this
// share of: a real opening holds (almost) no face points, while a sparsely
// sampled wall, whose gaps between scan lines exceed the alpha radius and let
// virtual viewpoints' lines of sight through, is as dense inside as around.
constexpr double kMaxInsideDensityShare = 0.1;

// Wall points per cell inside [iu0, iu1] x [iv0, iv1] and in the strip
// around it (cells of the raster only); false when no wall point lies around.
bool InsideAndAround(const WallRaster& r, int iu0, int iu1, int iv0, int iv1, double* inside,
                     double* around) {
  const int k = std::max(1, static_cast<int>(std::lround(kSurroundM / r.cell)));
  int64_t in_pts = 0, in_cells = 0, out_pts = 0, out_cells = 0;
  for (int iv = std::max(0, iv0 - k); iv <= std::min(r.nv - 1, iv1 + k); ++iv)
    for (int iu = std::max(0, iu0 - k); iu <= std::min(r.nu - 1, iu1 + k); ++iu) {
      const bool in = iu >= iu0 && iu <= iu1 && iv >= iv0 && iv <= iv1;
      (in ? in_pts : out_pts) += r.wall[r.Index(iu, iv)];
      ++(in ? in_cells : out_cells);
    }
  *inside = in_cells ? static_cast<double>(in_pts) / in_cells : 0;
  *around = out_cells ? static_cast<double>(out_pts) / out_cells : 0;
  return out_pts > 0;
}

// Cells [iu0, iu1] x [iv0, iv1] hold few wall points: in fewer than
// opening_max_fill_ratio of the cells (paper 000) and, where wall points lie
// around, at most kMaxInsideDensityShare of the density around.
bool FewWallPoints(const WallRaster& r, int iu0, int iu1, int iv0, int iv1,
                   const OpeningOptions& o) {
  int64_t walled = 0;
  for (int iv = iv0; iv <= iv1; ++iv)
    for (int iu = iu0; iu <= iu1; ++iu) walled += r.wall[r.Index(iu, iv)] > 0;
  const int64_t cells = static_cast<int64_t>(iu1 - iu0 + 1) * (iv1 - iv0 + 1);
  if (walled >= o.opening_max_fill_ratio * cells) return false;
  double inside = 0, around = 0;
  return !InsideAndAround(r, iu0, iu1, iv0, iv1, &inside, &around) ||
         inside < kMaxInsideDensityShare * around;
}

// Cells of a strip: column iu over rows [a, b], or row iv over columns [a, b].
// wall counts the points on the face outside any plane (the reveal's first
// centimetres) too: they close a growing opening at its jamb; open is the
// cells without wall inliers.
struct Strip {
  int cells = 0, wall = 0, open = 0, gap = 0, shadow = 0, shadow_only = 0, seen = 0;
  int Known() const { return cells - shadow_only; }  // shadowed cells are unknown
};

// Only shadows cast for the stations that saw through the opening (seen_by)
// hide its continuation: another room's station sees another part of the wall.
void Count(const WallRaster& r, int i, uint32_t seen_by, Strip* s) {
  const bool wall = r.wall[i] > 0 || r.edge[i] > 0;
  const bool shadow = (r.shadow_by[i] & seen_by) != 0;
  ++s->cells;
  s->wall += wall;
  s->open += r.wall[i] == 0;
  s->gap += r.gap[i] != 0;
  s->shadow += shadow;
  s->seen += r.through[i] > 0;
  s->shadow_only += shadow && !wall && r.through[i] == 0;
}

Strip Column(const WallRaster& r, int iu, int a, int b, uint32_t seen_by) {
  Strip s;
  for (int iv = a; iv <= b; ++iv) Count(r, r.Index(iu, iv), seen_by, &s);
  return s;
}

Strip Row(const WallRaster& r, int iv, int a, int b, uint32_t seen_by) {
  Strip s;
  for (int iu = a; iu <= b; ++iu) Count(r, r.Index(iu, iv), seen_by, &s);
  return s;
}

// Grows one side of the rectangle over gap cells without wall points (shadowed
// or unseen); keeps the growth only when it ends at a strip mostly of wall
// points (or, at the top, at the ceiling strip).
bool GrowSide(const WallRaster& r, const OpeningOptions& o, int side, uint32_t seen_by,
              CellRect* c) {
  CellRect g = *c;
  auto strip = [&](const CellRect& x, int k, bool* inside) {
    const bool col = side < 2;
    const int idx = side == 0   ? x.iu0 - k
                    : side == 1 ? x.iu1 + k
                    : side == 2 ? x.iv0 - k
                                : x.iv1 + k;
    *inside = idx >= 0 && idx < (col ? r.nu : r.nv);
    if (!*inside) return Strip{};
    return col ? Column(r, idx, x.iv0, x.iv1, seen_by) : Row(r, idx, x.iu0, x.iu1, seen_by);
  };
  // Unseen strips are crossed only within the alpha radius (the boundary's
  // own inaccuracy next to the wall points); beyond, a shadow must explain them.
  const int max_unseen = static_cast<int>(std::ceil(o.opening_alpha_radius_m / r.cell));
  bool inside = true;
  for (int unseen = 0;;) {
    Strip s = strip(g, 1, &inside);
    // Sparse but present wall (grazing view) is alpha-covered: not a gap. A
    // strip mostly of face points closes the opening (its jamb).
    if (!inside || s.open < s.cells || s.gap < o.opening_enclosed_ratio * s.cells ||
        (s.Known() > 0 && s.wall >= o.opening_enclosed_ratio * s.Known()))
      break;
    unseen = s.shadow > 0 || s.seen > 0 ? 0 : unseen + 1;
    if (unseen > max_unseen) {
      inside = false;  // an unexplained hole beside the opening: not enclosed
      break;
    }
    if (side == 0) --g.iu0;
    if (side == 1) ++g.iu1;
    if (side == 2) --g.iv0;
    if (side == 3) ++g.iv1;
  }
  if (!inside) return false;  // ran off the wall: not enclosed
  const Strip end = strip(g, 1, &inside);
  const bool ceiling = side == 3 && end.open == 0 && end.wall == 0;
  // Shadowed cells of the closing strip are unknown, neither wall nor opening.
  if ((end.Known() > 0 && end.wall >= o.opening_enclosed_ratio * end.Known()) || ceiling) {
    *c = g;
    return true;
  }
  // Not grown: closed by the wall's face (its alpha shape) next to it.
  const Strip next = strip(*c, 1, &inside);
  return inside && next.cells - next.gap >= o.opening_enclosed_ratio * next.cells;
}

// Components of the cells where cand is set; comp gets their ids. Cells up
// to reach apart in a row or a column join when the cells between are gap
// cells too (reach 1: 8-connected): rays seen through a far wall cross it a
// sample spacing apart, every second cell, not side by side.
int Components(const WallRaster& r, const std::vector<char>& cand, std::vector<int>* comp,
               std::vector<CellRect>* rects, int reach = 1) {
  comp->assign(cand.size(), -1);
  std::vector<int> stack;
  int n = 0;
  for (size_t s = 0; s < cand.size(); ++s) {
    if (!cand[s] || (*comp)[s] >= 0) continue;
    CellRect c{r.nu, -1, r.nv, -1, 0};
    stack = {static_cast<int>(s)};
    (*comp)[s] = n;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      const int iu = i % r.nu, iv = i / r.nu;
      c.iu0 = std::min(c.iu0, iu), c.iu1 = std::max(c.iu1, iu);
      c.iv0 = std::min(c.iv0, iv), c.iv1 = std::max(c.iv1, iv);
      c.support += r.through[i];
      for (int dv = -reach; dv <= reach; ++dv)
        for (int du = -reach; du <= reach; ++du) {
          const int ju = iu + du, jv = iv + dv;
          if (ju < 0 || ju >= r.nu || jv < 0 || jv >= r.nv) continue;
          const int j = r.Index(ju, jv);
          if (!cand[j] || (*comp)[j] >= 0) continue;
          const bool near = std::abs(du) <= 1 && std::abs(dv) <= 1;
          if (!near && du != 0 && dv != 0) continue;  // skips along a row or column only
          if (near || r.gap[r.Index(iu + du / 2, iv + dv / 2)]) (*comp)[j] = n, stack.push_back(j);
        }
    }
    if (rects) rects->push_back(c);
    ++n;
  }
  return n;
}

// One edge of an opening from the samples next to it (the raster is
// coarser). Per row (column) of the rectangle: the wall sample nearest the
// opening and the first ray seen through beyond it bracket the edge, so their
// midpoint is unbiased; without a ray, half the wall's own sample spacing
// there is added. The median over the rows is the edge; sigma, the median
// half-bracket, tells how well this face saw it (grazing views sample sparsely).
struct SideFit {
  double edge, sigma;
};

SideFit FitSide(const WallRaster& r, const double grid[4], int side) {
  const double cell = r.cell;
  // In q the opening lies towards +q: q = u (left), -u (right), v (bottom), -v (top).
  const bool horizontal = side < 2;
  const double sign = side % 2 == 0 ? 1 : -1;
  const double ref = sign * grid[side];
  const double centre = sign * 0.5 * (horizontal ? grid[0] + grid[1] : grid[2] + grid[3]);
  const double lo_across = horizontal ? grid[2] : grid[0];
  const int lines =
      static_cast<int>(std::lround(((horizontal ? grid[3] - grid[2] : grid[1] - grid[0])) / cell));
  constexpr double kSameColumn = 0.005;
  std::vector<double> last(lines, -kInf), next(lines, -kInf), seen(lines, kInf);
  auto line_of = [&](const Eigen::Vector2d& p) {
    const int k = static_cast<int>(std::floor(((horizontal ? p.y() : p.x()) - lo_across) / cell));
    return k >= 0 && k < lines ? k : -1;
  };
  auto q_of = [&](const Eigen::Vector2d& p) { return sign * (horizontal ? p.x() : p.y()); };
  const double q_lo = ref - 2 * cell, q_hi = std::min(ref + cell, centre);
  for (const auto* samples : {&r.wall_uv, &r.edge_uv})
    for (const Eigen::Vector2d& p : *samples) {
      const int k = line_of(p);
      const double q = q_of(p);
      if (k >= 0 && q >= q_lo && q <= q_hi) last[k] = std::max(last[k], q);
    }
  for (const auto* samples : {&r.wall_uv, &r.edge_uv})
    for (const Eigen::Vector2d& p : *samples) {
      const int k = line_of(p);
      const double q = q_of(p);
      if (k >= 0 && q >= ref - 4 * cell && q < last[k] - kSameColumn)
        next[k] = std::max(next[k], q);
    }
  for (const Eigen::Vector2d& p : r.through_uv) {
    const int k = line_of(p);
    const double q = q_of(p);
    if (k >= 0 && q > last[k] && q < last[k] + 2 * cell) seen[k] = std::min(seen[k], q);
  }
  std::vector<double> est, sig;
  for (int k = 0; k < lines; ++k) {
    if (last[k] <= -kInf) {
      sig.push_back(2 * cell);
      continue;
    }
    if (seen[k] < kInf) {
      est.push_back(0.5 * (last[k] + seen[k]));
      sig.push_back(0.5 * (seen[k] - last[k]));
    } else if (next[k] > -kInf) {
      const double half = std::min(0.5 * (last[k] - next[k]), cell);
      est.push_back(last[k] + half);
      sig.push_back(half);
    } else {
      est.push_back(last[k]);
      sig.push_back(cell);
    }
  }
  auto median = [](std::vector<double>& v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  SideFit f{grid[side], 2 * cell};
  if (!est.empty()) f.edge = sign * median(est);
  if (!sig.empty()) f.sigma = median(sig);
  return f;
}

// Wall face between two parts of a gap side by side (or one above the
// other): a column (row) of the cells between them mostly covered by the
// wall's alpha shape (samples: or holding wall points, for parts grown over
// dark cells, where a pier may be sampled a column at a time). A sparsely
// sampled wall between two windows is as free of points as a frame bar, but
// its alpha shape covers it.
bool FaceBetween(const WallRaster& r, const CellRect& a, const CellRect& b, const OpeningOptions& o,
                 bool samples) {
  auto face = [&](int iu, int iv) {
    const int i = r.Index(iu, iv);
    return samples ? r.OnFace(i) : !r.gap[i];
  };
  const CellRect& l = a.iu1 < b.iu0 ? a : b;
  const CellRect& h = a.iu1 < b.iu0 ? b : a;
  const int v0 = std::max(a.iv0, b.iv0), v1 = std::min(a.iv1, b.iv1);
  if (l.iu1 < h.iu0 && v0 <= v1)
    for (int iu = l.iu1 + 1; iu < h.iu0; ++iu) {
      int n = 0;
      for (int iv = v0; iv <= v1; ++iv) n += face(iu, iv);
      if (n >= o.opening_enclosed_ratio * (v1 - v0 + 1)) return true;
    }
  const CellRect& lo = a.iv1 < b.iv0 ? a : b;
  const CellRect& hi = a.iv1 < b.iv0 ? b : a;
  const int u0 = std::max(a.iu0, b.iu0), u1 = std::min(a.iu1, b.iu1);
  if (lo.iv1 < hi.iv0 && u0 <= u1)
    for (int iv = lo.iv1 + 1; iv < hi.iv0; ++iv) {
      int n = 0;
      for (int iu = u0; iu <= u1; ++iu) n += face(iu, iv);
      if (n >= o.opening_enclosed_ratio * (u1 - u0 + 1)) return true;
    }
  return false;
}

}  // namespace

// A blind doorway's cells fill this share of its rectangle ...
constexpr double kBlindMinFill = 0.6;
// ... and at most this share of them was seen through or shadowed, or has
// points within 1 m before or behind (an open leaf at its jamb, noise).
constexpr double kBlindMaxEvidence = 0.1;

// Candidate rectangles: the seen-through parts of each gap (or, without any
// ray evidence on this wall, the gaps themselves: the size rules alone
// decide). Parts of one gap separated by frame bars or shadows are joined
// while their common rectangle stays nearly free of wall points.
std::vector<CellRect> Candidates(const WallRaster& r, const OpeningOptions& o) {
  const bool rays = std::any_of(r.through.begin(), r.through.end(), [](int32_t c) { return c; }) ||
                    std::any_of(r.shadow.begin(), r.shadow.end(), [](int32_t c) { return c; });
  std::vector<int> gap_comp, seen_comp;
  Components(r, r.gap, &gap_comp, nullptr);
  std::vector<char> cand(r.gap.size());
  // Seen through: rays crossed the face there, not just the noise tail of
  // those ending on it (a depth camera puts a few of a poster's points behind).
  for (size_t i = 0; i < cand.size(); ++i)
    cand[i] =
        r.gap[i] &&
        (!rays || (r.through[i] > 0 && r.through[i] >= o.opening_through_min_ratio * r.face[i]));
  // Specks (fewer seen cells than the smallest opening's side) are noise, not parts.
  const int min_seen = static_cast<int>(std::ceil(o.window_min_width_m / r.cell));
  std::vector<char> dark(cand.size(), 0);
  if (rays && r.sky_rays) AddDarkCells(r, gap_comp, min_seen, &cand, &dark);
  std::vector<CellRect> comp_rects;
  const int reach = std::max(1, static_cast<int>(std::ceil(o.opening_alpha_radius_m / r.cell)));
  Components(r, cand, &seen_comp, &comp_rects, reach);
  std::vector<int> comp_host(comp_rects.size(), -1);
  for (size_t i = 0; i < cand.size(); ++i)
    if (seen_comp[i] >= 0) comp_host[seen_comp[i]] = gap_comp[i];
  // Only parts grown over dark cells may span piers.
  std::vector<char> grown(comp_rects.size(), 0);
  for (size_t i = 0; i < cand.size(); ++i)
    if (seen_comp[i] >= 0 && dark[i]) grown[seen_comp[i]] = 1;
  std::vector<CellRect> rects;
  std::vector<int> host;
  std::vector<char> sky;  // per rect: grown over dark cells
  for (size_t k = 0; k < comp_rects.size(); ++k)
    for (const CellRect& p :
         grown[k] ? SplitAtFace(r, comp_rects[k], o) : std::vector<CellRect>{comp_rects[k]}) {
      rects.push_back(p);
      host.push_back(comp_host[k]);
      sky.push_back(grown[k]);
    }
  auto count = [&](const CellRect& c, const std::vector<char>& set) {
    int n = 0;
    for (int iv = c.iv0; iv <= c.iv1; ++iv)
      for (int iu = c.iu0; iu <= c.iu1; ++iu) n += set[r.Index(iu, iv)] != 0;
    return n;
  };
  std::vector<char> wall(r.wall.size());
  for (size_t i = 0; i < wall.size(); ++i) wall[i] = r.wall[i] > 0;
  auto cells = [](const CellRect& c) { return (c.iu1 - c.iu0 + 1) * (c.iv1 - c.iv0 + 1); };
  auto walled = [&](const CellRect& c) { return FewWallPoints(r, c.iu0, c.iu1, c.iv0, c.iv1, o); };
  // A component's cells may reach a little into the wall around it (jagged
  // boundary): border strips mostly of wall points are trimmed off.
  auto trim = [&](CellRect c) {
    auto strip_walled = [&](int u0, int u1, int v0, int v1) {
      const CellRect sc{u0, u1, v0, v1, 0};
      return count(sc, wall) >= o.opening_enclosed_ratio * cells(sc);
    };
    for (bool again = true; again && c.iu0 < c.iu1 && c.iv0 < c.iv1;) {
      again = false;
      if (strip_walled(c.iu0, c.iu0, c.iv0, c.iv1)) ++c.iu0, again = true;
      if (c.iu0 < c.iu1 && strip_walled(c.iu1, c.iu1, c.iv0, c.iv1)) --c.iu1, again = true;
      if (c.iv0 < c.iv1 && strip_walled(c.iu0, c.iu1, c.iv0, c.iv0)) ++c.iv0, again = true;
      if (c.iv0 < c.iv1 && strip_walled(c.iu0, c.iu1, c.iv1, c.iv1)) --c.iv1, again = true;
    }
    return c;
  };
  for (size_t k = rects.size(); k-- > 0;) {
    rects[k] = trim(rects[k]);
    if (count(rects[k], cand) < min_seen) {
      rects.erase(rects.begin() + k);
      host.erase(host.begin() + k);
      sky.erase(sky.begin() + k);
    }
  }
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t a = 0; a < rects.size() && !changed; ++a)
      for (size_t b = a + 1; b < rects.size() && !changed; ++b) {
        if (host[a] != host[b] || host[a] < 0 ||
            FaceBetween(r, rects[a], rects[b], o, sky[a] || sky[b]))
          continue;
        CellRect u{std::min(rects[a].iu0, rects[b].iu0), std::max(rects[a].iu1, rects[b].iu1),
                   std::min(rects[a].iv0, rects[b].iv0), std::max(rects[a].iv1, rects[b].iv1),
                   rects[a].support + rects[b].support};
        u = trim(u);
        if (!walled(u) || count(u, cand) < o.opening_min_seen_ratio * cells(u)) continue;
        rects[a] = u;
        sky[a] = sky[a] || sky[b];
        rects.erase(rects.begin() + b);
        host.erase(host.begin() + b);
        sky.erase(sky.begin() + b);
        changed = true;
      }
  }
  std::vector<CellRect> out;
  for (const CellRect& c : rects)
    if (count(c, cand) >= o.opening_min_seen_ratio * cells(c)) out.push_back(c);
  return out;
}

std::vector<CellRect> BlindDoorways(const WallRaster& r, const OpeningOptions& o) {
  std::vector<CellRect> out;
  const bool rays = std::any_of(r.through.begin(), r.through.end(), [](int32_t c) { return c; }) ||
                    std::any_of(r.shadow.begin(), r.shadow.end(), [](int32_t c) { return c; });
  if (!rays) return out;  // Candidates takes every gap then
  std::vector<int> comp;
  std::vector<CellRect> rects;
  Components(r, r.gap, &comp, &rects);
  std::vector<int64_t> cells(rects.size(), 0), seen(rects.size(), 0), near(rects.size(), 0);
  for (size_t i = 0; i < comp.size(); ++i) {
    if (comp[i] < 0) continue;
    ++cells[comp[i]];
    seen[comp[i]] += r.through[i] > 0 || r.shadow[i] > 0;
    near[comp[i]] += r.near[i] > 0;
  }
  // The gap band's first and last rows (the floor and ceiling strips are no gap).
  const int v_lo = static_cast<int>(std::ceil(o.opening_border_m / r.cell));
  const int v_hi =
      static_cast<int>(std::floor((r.ceiling_z - r.floor_z - o.opening_border_m) / r.cell)) - 1;
  const double min_cells = o.door_min_width_m * o.door_min_height_m / (r.cell * r.cell);
  // A notch of the hole at a corner (a skirting's shadow, a jamb's foot)
  // widens its bounding rectangle: border strips mostly outside the hole are
  // trimmed off.
  auto in_hole = [&](int k, int u0, int u1, int v0, int v1) {
    int n = 0, in = 0;
    for (int iv = v0; iv <= v1; ++iv)
      for (int iu = u0; iu <= u1; ++iu) ++n, in += comp[r.Index(iu, iv)] == k;
    return in >= o.opening_enclosed_ratio * n;
  };
  for (size_t k = 0; k < rects.size(); ++k) {
    CellRect& c = rects[k];
    const int id = static_cast<int>(k);
    for (bool again = true; again && c.iu0 < c.iu1 && c.iv0 < c.iv1;) {
      again = false;
      if (!in_hole(id, c.iu0, c.iu0, c.iv0, c.iv1)) ++c.iu0, again = true;
      if (c.iu0 < c.iu1 && !in_hole(id, c.iu1, c.iu1, c.iv0, c.iv1)) --c.iu1, again = true;
      if (c.iv0 < c.iv1 && !in_hole(id, c.iu0, c.iu1, c.iv1, c.iv1)) --c.iv1, again = true;
    }
    // Enclosed by the wall but for the floor; its cells nearly all of the
    // rectangle (a hole, not a ragged notch) and nothing in or before them.
    if (c.iv0 > v_lo + 1 || c.iv1 >= v_hi || c.iu0 == 0 || c.iu1 == r.nu - 1) continue;
    const int64_t area = static_cast<int64_t>(c.iu1 - c.iu0 + 1) * (c.iv1 - c.iv0 + 1);
    if (cells[k] < min_cells || cells[k] < kBlindMinFill * area) continue;
    if (seen[k] > kBlindMaxEvidence * cells[k] || near[k] > kBlindMaxEvidence * cells[k]) continue;
    out.push_back(c);
  }
  return out;
}

namespace {

// Sides of a window that wall (its alpha shape) must close: two (a window
// in a corner or under the eaves has wall on two sides only).
constexpr int kWindowMinClosedSides = 2;

// Fits the grown rectangle c and applies the rules.
bool FitRect(const WallRaster& r, const Plane& wall, const CellRect& c,
             const std::array<bool, 4>& closed, const OpeningOptions& o, Opening* out,
             std::array<double, 4>* sigma_m, const char** why) {
  const double cell = r.cell;
  const double grid[4] = {r.U(c.iu0), r.U(c.iu1 + 1), r.V(c.iv0), r.V(c.iv1 + 1)};
  double edge[4];
  for (int side = 0; side < 4; ++side) {
    const SideFit f = FitSide(r, grid, side);
    edge[side] = f.edge;
    if (sigma_m) (*sigma_m)[side] = f.sigma;
  }
  double ul = edge[0], ur = edge[1], vb = edge[2], vt = edge[3];
  // The gap search stops above the floor strip: an opening reaching it reaches the floor.
  if (r.V(c.iv0) <= r.floor_z + o.opening_border_m + cell) {
    vb = r.floor_z;
    if (sigma_m) (*sigma_m)[2] = 0;
  }
  double floor_z, ceiling_z;
  r.StoreyAt(vb, vt, o.door_floor_contact_m, &floor_z, &ceiling_z);
  // Reaching its storey's floor within contact: the opening stands on it.
  if (vb <= floor_z + o.door_floor_contact_m) vb = floor_z;
  const double w = ur - ul, h = vt - vb, b = vb - floor_z;
  *why = "empty fit";
  if (!(w > 0 && h > 0)) return false;

  // Cells inside the fitted rectangle.
  int iu0 = std::max(0, static_cast<int>(std::ceil((ul - r.u0) / cell)));
  int iu1 = std::min(r.nu - 1, static_cast<int>(std::floor((ur - r.u0) / cell)) - 1);
  int iv0 = std::max(0, static_cast<int>(std::ceil((vb - r.floor_z) / cell)));
  int iv1 = std::min(r.nv - 1, static_cast<int>(std::floor((vt - r.floor_z) / cell)) - 1);
  if (iu1 < iu0 || iv1 < iv0) return false;
  int cells = 0, leafed = 0;
  for (int iv = iv0; iv <= iv1; ++iv)
    for (int iu = iu0; iu <= iu1; ++iu) {
      ++cells;
      leafed += r.leaf[r.Index(iu, iv)] > 0;
    }
  *why = "wall points inside";
  if (!FewWallPoints(r, iu0, iu1, iv0, iv1, o)) return false;

  const bool door = b <= o.door_floor_contact_m && h >= o.door_min_height_m &&
                    h <= o.door_max_height_m && w >= o.door_min_width_m && w <= o.door_max_width_m;
  const double top_needed = std::min(0.5 * (ceiling_z - floor_z), o.window_min_top_m);
  const bool window = !door && b > o.door_floor_contact_m && w >= o.window_min_width_m &&
                      h >= o.window_min_height_m && vt - floor_z > top_needed;
  *why = "size";
  if (!door && !window) return false;
  // A window is a hole in the wall: a glimpse through a doorway past what
  // hides its foot, with no wall seen beside, above or below it, is none.
  // One as high and wide as a doorway may be a doorway's upper part seen
  // past its own open leaf (AttachDoorLeaves decides, as below).
  const bool door_like = vt - floor_z >= o.door_min_height_m &&
                         vt - floor_z <= o.door_max_height_m && w >= o.door_min_width_m &&
                         w <= o.door_max_width_m;
  const bool few_closed = std::count(closed.begin(), closed.end(), true) < kWindowMinClosedSides;
  *why = "window with fewer than two closed sides";
  if (window && few_closed && !door_like) return false;
  const WindowCells win{iu0, iu1, iv0, iv1, ul, ur, vt, ceiling_z};
  *why = "no window (covered, no lintel or open jamb)";
  if (window && NoWindow(r, win, closed, o)) return false;
  if (window && few_closed && sigma_m) (*sigma_m)[2] = std::max((*sigma_m)[2], b);
  // A sill neither wall closes nor a shadow explains (furniture below a
  // window) is unknown: the opening may be a doorway whose foot nobody saw
  // (see AttachDoorLeaves).
  if (window && !closed[2] && sigma_m && c.iv0 > 0) {
    int shadowed = 0;
    for (int iu = c.iu0; iu <= c.iu1; ++iu) shadowed += r.shadow[r.Index(iu, c.iv0 - 1)] > 0;
    // ... anywhere down to the floor.
    if (shadowed < o.opening_enclosed_ratio * (c.iu1 - c.iu0 + 1))
      (*sigma_m)[2] = std::max((*sigma_m)[2], b);
  }
  Opening op;
  op.cls = door ? PointClass::kDoor : PointClass::kWindow;
  op.host_plane = wall.id;
  op.center = r.ToWorld(0.5 * (ul + ur), 0.5 * (vb + vt));
  op.width_m = w;
  op.height_m = h;
  op.bottom_m = b;
  op.state = door && leafed >= o.door_closed_min_ratio * cells ? "closed" : "open";
  if (window) op.parts = WindowPanes(r, win, o);
  *out = op;
  return true;
}

}  // namespace

bool FitOpening(const WallRaster& r, const Plane& wall, CellRect c, const OpeningOptions& o,
                Opening* out, std::array<double, 4>* sigma_m, std::string* why) {
  uint32_t seen_by = 0;
  for (int iv = c.iv0; iv <= c.iv1; ++iv)
    for (int iu = c.iu0; iu <= c.iu1; ++iu) seen_by |= r.through_by[r.Index(iu, iv)];
  CellRect g = c;
  // Twice: a side grown first may let another grow further.
  std::array<bool, 4> closed{};
  for (int pass = 0; pass < 2; ++pass)
    for (int side = 0; side < 4; ++side) closed[side] = GrowSide(r, o, side, seen_by, &g);
  const char* reason = "";
  const bool ok = FitRect(r, wall, g, closed, o, out, sigma_m, &reason);
  if (why) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "grown u %.2f..%.2f v %.2f..%.2f closed %d%d%d%d: %s",
                  r.U(g.iu0), r.U(g.iu1 + 1), r.V(g.iv0), r.V(g.iv1 + 1), closed[0], closed[1],
                  closed[2], closed[3], ok ? "kept" : reason);
    *why = buf;
  }
  return ok;
}

}  // namespace scan2bim::stages::internal
