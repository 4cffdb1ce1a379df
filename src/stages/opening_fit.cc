// Fitting one candidate rectangle of a wall raster: the hole test of its
// cells, its growth over shadowed cells up to enclosing wall, and its edges
// from the samples next to them (paper 000 §4.3).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "internal/openings_fit.h"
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

}  // namespace

// Wall points per cell in fewer than opening_max_fill_ratio of the cells and,
// where wall points lie around, at most kMaxInsideDensityShare of the density
// around.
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

namespace {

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

// One edge of an opening from the samples next to it (the raster is
// coarser). Per row (column) of the rectangle: the wall sample nearest the
// opening and the first ray seen through beyond it bracket the edge, so their
// midpoint is unbiased; without a ray, half the wall's own sample spacing
// there is added. The median over the rows is the edge; sigma, the median
// half-bracket, tells how well this face saw it (grazing views sample sparsely).
struct SideFit {
  double edge, sigma;
};

// One side of the rectangle grid (left, right, bottom, top edges in metres)
// in a frame where the opening lies towards +q: q = u (left), -u (right), v
// (bottom), -v (top). Its lines are the rectangle's rows (columns) along it.
struct SideFrame {
  bool horizontal;
  double sign, ref, centre, lo_across, cell;
  int lines;
  SideFrame(double cell_m, const double grid[4], int side)
      : horizontal(side < 2),
        sign(side % 2 == 0 ? 1 : -1),
        ref(sign * grid[side]),
        centre(sign * 0.5 * (horizontal ? grid[0] + grid[1] : grid[2] + grid[3])),
        lo_across(horizontal ? grid[2] : grid[0]),
        cell(cell_m),
        lines(static_cast<int>(
            std::lround(((horizontal ? grid[3] - grid[2] : grid[1] - grid[0])) / cell))) {}
  // The line of sample p, -1 outside the rectangle's span.
  int LineOf(const Eigen::Vector2d& p) const {
    const int k = static_cast<int>(std::floor(((horizontal ? p.y() : p.x()) - lo_across) / cell));
    return k >= 0 && k < lines ? k : -1;
  }
  double QOf(const Eigen::Vector2d& p) const { return sign * (horizontal ? p.x() : p.y()); }
};

// Per line, in q: the wall (or face) sample nearest the opening near the
// grid edge (last), the nearest one before it in another column (next) and
// the first ray seen through beyond last (seen); -inf / +inf when none.
struct SideBrackets {
  std::vector<double> last, next, seen;
};

SideBrackets BracketsOf(const WallRaster& r, const SideFrame& f) {
  const double cell = f.cell, ref = f.ref;
  constexpr double kSameColumn = 0.005;
  SideBrackets b{std::vector<double>(f.lines, -kInf), std::vector<double>(f.lines, -kInf),
                 std::vector<double>(f.lines, kInf)};
  std::vector<double>& last = b.last;
  std::vector<double>& next = b.next;
  std::vector<double>& seen = b.seen;
  const double q_lo = ref - 2 * cell, q_hi = std::min(ref + cell, f.centre);
  for (const auto* samples : {&r.wall_uv, &r.edge_uv})
    for (const Eigen::Vector2d& p : *samples) {
      const int k = f.LineOf(p);
      const double q = f.QOf(p);
      if (k >= 0 && q >= q_lo && q <= q_hi) last[k] = std::max(last[k], q);
    }
  for (const auto* samples : {&r.wall_uv, &r.edge_uv})
    for (const Eigen::Vector2d& p : *samples) {
      const int k = f.LineOf(p);
      const double q = f.QOf(p);
      if (k >= 0 && q >= ref - 4 * cell && q < last[k] - kSameColumn)
        next[k] = std::max(next[k], q);
    }
  for (const Eigen::Vector2d& p : r.through_uv) {
    const int k = f.LineOf(p);
    const double q = f.QOf(p);
    if (k >= 0 && q > last[k] && q < last[k] + 2 * cell) seen[k] = std::min(seen[k], q);
  }
  return b;
}

SideFit FitSide(const WallRaster& r, const double grid[4], int side) {
  const double cell = r.cell;
  const SideFrame f(cell, grid, side);
  const SideBrackets b = BracketsOf(r, f);
  const std::vector<double>& last = b.last;
  const std::vector<double>& next = b.next;
  const std::vector<double>& seen = b.seen;
  std::vector<double> est, sig;
  for (int k = 0; k < f.lines; ++k) {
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
  SideFit fit{grid[side], 2 * cell};
  if (!est.empty()) fit.edge = f.sign * median(est);
  if (!sig.empty()) fit.sigma = median(sig);
  return fit;
}

}  // namespace

GrownRect GrowRect(const WallRaster& r, const CellRect& c, const OpeningOptions& o) {
  uint32_t seen_by = 0;
  for (int iv = c.iv0; iv <= c.iv1; ++iv)
    for (int iu = c.iu0; iu <= c.iu1; ++iu) seen_by |= r.through_by[r.Index(iu, iv)];
  GrownRect g{c, {}};
  for (int pass = 0; pass < 2; ++pass)
    for (int side = 0; side < 4; ++side) g.closed[side] = GrowSide(r, o, side, seen_by, &g.rect);
  return g;
}

FittedRect FitEdges(const WallRaster& r, const CellRect& c, const OpeningOptions& o) {
  const double cell = r.cell;
  const double grid[4] = {r.U(c.iu0), r.U(c.iu1 + 1), r.V(c.iv0), r.V(c.iv1 + 1)};
  FittedRect f{};
  double edge[4];
  for (int side = 0; side < 4; ++side) {
    const SideFit s = FitSide(r, grid, side);
    edge[side] = s.edge;
    f.sigma[side] = s.sigma;
  }
  f.ul = edge[0], f.ur = edge[1], f.vb = edge[2], f.vt = edge[3];
  // The gap search stops above the floor strip: an opening reaching it reaches the floor.
  if (r.V(c.iv0) <= r.floor_z + o.opening_border_m + cell) {
    f.vb = r.floor_z;
    f.sigma[2] = 0;
  }
  r.StoreyAt(f.vb, f.vt, o.door_floor_contact_m, &f.floor_z, &f.ceiling_z);
  // Reaching its storey's floor within contact: the opening stands on it.
  if (f.vb <= f.floor_z + o.door_floor_contact_m) f.vb = f.floor_z;
  return f;
}

}  // namespace scan2bim::stages::internal
