// Candidate rectangles, their fitting and the doorway / window rules of
// paper 000 §4.3-4.4.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "internal/openings_raster.h"

namespace scan2bim::internal {
namespace {

// Cells of a strip: column iu over rows [a, b], or row iv over columns [a, b].
// wall counts the points on the face outside any plane (the reveal's first
// centimetres) too: they close a growing opening at its jamb; open is the
// cells without wall inliers.
struct Strip {
  int cells = 0, wall = 0, open = 0, gap = 0, shadow = 0, shadow_only = 0;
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
void GrowSide(const WallRaster& r, const OpeningOptions& o, int side, uint32_t seen_by,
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
    unseen = s.shadow > 0 ? 0 : unseen + 1;
    if (unseen > max_unseen) {
      inside = false;  // an unexplained hole beside the opening: not enclosed
      break;
    }
    if (side == 0) --g.iu0;
    if (side == 1) ++g.iu1;
    if (side == 2) --g.iv0;
    if (side == 3) ++g.iv1;
  }
  if (!inside) return;  // ran off the wall: not enclosed
  const Strip end = strip(g, 1, &inside);
  const bool ceiling = side == 3 && end.open == 0 && end.wall == 0;
  // Shadowed cells of the closing strip are unknown, neither wall nor opening.
  if ((end.Known() > 0 && end.wall >= o.opening_enclosed_ratio * end.Known()) || ceiling) *c = g;
}

// 8-connected components of the cells where cand is set; comp gets their ids.
int Components(const WallRaster& r, const std::vector<char>& cand, std::vector<int>* comp,
               std::vector<CellRect>* rects) {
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
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) {
          const int ju = iu + du, jv = iv + dv;
          if (ju < 0 || ju >= r.nu || jv < 0 || jv >= r.nv) continue;
          const int j = r.Index(ju, jv);
          if (cand[j] && (*comp)[j] < 0) (*comp)[j] = n, stack.push_back(j);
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
  constexpr double kInf = 1e300, kSameColumn = 0.005;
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

}  // namespace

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
  std::vector<CellRect> rects;
  Components(r, cand, &seen_comp, &rects);
  std::vector<int> host(rects.size(), -1);
  for (size_t i = 0; i < cand.size(); ++i)
    if (seen_comp[i] >= 0) host[seen_comp[i]] = gap_comp[i];
  auto count = [&](const CellRect& c, const std::vector<char>& set) {
    int n = 0;
    for (int iv = c.iv0; iv <= c.iv1; ++iv)
      for (int iu = c.iu0; iu <= c.iu1; ++iu) n += set[r.Index(iu, iv)] != 0;
    return n;
  };
  std::vector<char> wall(r.wall.size());
  for (size_t i = 0; i < wall.size(); ++i) wall[i] = r.wall[i] > 0;
  auto cells = [](const CellRect& c) { return (c.iu1 - c.iu0 + 1) * (c.iv1 - c.iv0 + 1); };
  auto walled = [&](const CellRect& c) {
    return count(c, wall) < o.opening_max_fill_ratio * cells(c);
  };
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
  // Specks (fewer seen cells than the smallest opening's side) are noise, not parts.
  const int min_seen = static_cast<int>(std::ceil(o.window_min_width_m / r.cell));
  for (size_t k = rects.size(); k-- > 0;) {
    rects[k] = trim(rects[k]);
    if (count(rects[k], cand) < min_seen) {
      rects.erase(rects.begin() + k);
      host.erase(host.begin() + k);
    }
  }
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t a = 0; a < rects.size() && !changed; ++a)
      for (size_t b = a + 1; b < rects.size() && !changed; ++b) {
        if (host[a] != host[b] || host[a] < 0) continue;
        CellRect u{std::min(rects[a].iu0, rects[b].iu0), std::max(rects[a].iu1, rects[b].iu1),
                   std::min(rects[a].iv0, rects[b].iv0), std::max(rects[a].iv1, rects[b].iv1),
                   rects[a].support + rects[b].support};
        u = trim(u);
        if (!walled(u) || count(u, cand) < o.opening_min_seen_ratio * cells(u)) continue;
        rects[a] = u;
        rects.erase(rects.begin() + b);
        host.erase(host.begin() + b);
        changed = true;
      }
  }
  std::vector<CellRect> out;
  for (const CellRect& c : rects)
    if (count(c, cand) >= o.opening_min_seen_ratio * cells(c)) out.push_back(c);
  return out;
}

namespace {

// Fits the grown rectangle c and applies the rules.
bool FitRect(const WallRaster& r, const Plane& wall, const CellRect& c, const OpeningOptions& o,
             Opening* out, std::array<double, 4>* sigma_m) {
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
  if (!(w > 0 && h > 0)) return false;

  // Cells inside the fitted rectangle.
  int iu0 = std::max(0, static_cast<int>(std::ceil((ul - r.u0) / cell)));
  int iu1 = std::min(r.nu - 1, static_cast<int>(std::floor((ur - r.u0) / cell)) - 1);
  int iv0 = std::max(0, static_cast<int>(std::ceil((vb - r.floor_z) / cell)));
  int iv1 = std::min(r.nv - 1, static_cast<int>(std::floor((vt - r.floor_z) / cell)) - 1);
  if (iu1 < iu0 || iv1 < iv0) return false;
  int cells = 0, walled = 0, leafed = 0;
  for (int iv = iv0; iv <= iv1; ++iv)
    for (int iu = iu0; iu <= iu1; ++iu) {
      const int i = r.Index(iu, iv);
      ++cells;
      walled += r.wall[i] > 0;
      leafed += r.leaf[i] > 0;
    }
  if (walled >= o.opening_max_fill_ratio * cells) return false;

  const bool door = b <= o.door_floor_contact_m && h >= o.door_min_height_m &&
                    h <= o.door_max_height_m && w >= o.door_min_width_m && w <= o.door_max_width_m;
  const double top_needed = std::min(0.5 * (ceiling_z - floor_z), o.window_min_top_m);
  const bool window = !door && b > o.door_floor_contact_m && w >= o.window_min_width_m &&
                      h >= o.window_min_height_m && vt - floor_z > top_needed;
  if (!door && !window) return false;
  Opening op;
  op.cls = door ? PointClass::kDoor : PointClass::kWindow;
  op.host_plane = wall.id;
  op.center = r.ToWorld(0.5 * (ul + ur), 0.5 * (vb + vt));
  op.width_m = w;
  op.height_m = h;
  op.bottom_m = b;
  op.state = door && leafed >= o.door_closed_min_ratio * cells ? "closed" : "open";
  if (window) {
    // Panes: vertical frame bars between the outer frames.
    const int win_rows = iv1 - iv0 + 1, win_cols = iu1 - iu0 + 1;
    // A pane is at least a window's minimum width: bars closer to the edge are
    // the outer frame, bar columns closer together are one bar.
    const int min_pane = static_cast<int>(std::ceil(o.window_min_width_m / cell));
    int bars = 0, last_bar = -min_pane - 1;
    for (int k = min_pane; k < win_cols - min_pane; ++k) {
      int hit = 0;
      for (int iv = iv0; iv <= iv1; ++iv) hit += r.frame[r.Index(iu0 + k, iv)] > 0;
      const bool bar = hit >= o.window_bar_min_ratio * win_rows;
      if (!bar) continue;
      if (k - last_bar > min_pane) ++bars;
      last_bar = k;
    }
    op.parts = bars + 1;
  }
  *out = op;
  return true;
}

}  // namespace

bool FitOpening(const WallRaster& r, const Plane& wall, CellRect c, const OpeningOptions& o,
                Opening* out, std::array<double, 4>* sigma_m) {
  uint32_t seen_by = 0;
  for (int iv = c.iv0; iv <= c.iv1; ++iv)
    for (int iu = c.iu0; iu <= c.iu1; ++iu) seen_by |= r.through_by[r.Index(iu, iv)];
  CellRect g = c;
  // Twice: a side grown first may let another grow further.
  for (int pass = 0; pass < 2; ++pass)
    for (int side = 0; side < 4; ++side) GrowSide(r, o, side, seen_by, &g);
  return FitRect(r, wall, g, o, out, sigma_m);
}

}  // namespace scan2bim::internal
