// Window panes and the rules that tell a window-like hole from no window.
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "internal/openings_windows.h"

namespace scan2bim::stages::internal {
namespace {

// Share of [w.ul, w.ur] under the samples above the window's top (up to its
// storey's ceiling), each covering the alpha radius around it as the wall's
// alpha shape does.
double ShareAbove(const std::vector<const std::vector<Eigen::Vector2d>*>& sets,
                  const WindowCells& w, double radius) {
  std::vector<double> us;
  for (const auto* samples : sets)
    for (const Eigen::Vector2d& p : *samples)
      if (p.y() > w.vt && p.y() <= w.ceiling_z + radius && p.x() >= w.ul - radius &&
          p.x() <= w.ur + radius)
        us.push_back(p.x());
  std::sort(us.begin(), us.end());
  double covered = 0, reach = w.ul;  // covered up to reach
  for (double u : us) {
    const double lo = std::max(reach, u - radius), hi = std::min(w.ur, u + radius);
    if (hi > lo) covered += hi - lo;
    reach = std::max(reach, hi);
  }
  return w.ur > w.ul ? covered / (w.ur - w.ul) : 0;
}

// Cells of the window with points standing on the face within the wall's depth.
int CoveredCells(const WallRaster& r, const WindowCells& w) {
  int n = 0;
  for (int iv = w.iv0; iv <= w.iv1; ++iv)
    for (int iu = w.iu0; iu <= w.iu1; ++iu) n += r.cover[r.Index(iu, iv)] > 0;
  return n;
}

}  // namespace

int WindowPanes(const WallRaster& r, const WindowCells& w, const OpeningOptions& o) {
  const int rows = w.iv1 - w.iv0 + 1, cols = w.iu1 - w.iu0 + 1;
  // A pane is at least a window's minimum width: bars closer to the edge are
  // the outer frame, bar columns closer together are one bar.
  const int min_pane = static_cast<int>(std::ceil(o.window_min_width_m / r.cell));
  int bars = 0, last_bar = -min_pane - 1;
  for (int k = min_pane; k < cols - min_pane; ++k) {
    int hit = 0;
    for (int iv = w.iv0; iv <= w.iv1; ++iv) hit += r.frame[r.Index(w.iu0 + k, iv)] > 0;
    if (hit < o.window_bar_min_ratio * rows) continue;
    if (k - last_bar > min_pane) ++bars;
    last_bar = k;
  }
  return bars + 1;
}

void AddDarkCells(const WallRaster& r, const std::vector<int>& gap_comp, int min_seen,
                  std::vector<char>* cand, std::vector<char>* added) {
  int n = 0;
  for (int c : gap_comp) n = std::max(n, c + 1);
  std::vector<int> seen(n, 0);
  for (size_t i = 0; i < gap_comp.size(); ++i)
    if (gap_comp[i] >= 0) seen[gap_comp[i]] += (*cand)[i] != 0;
  const std::vector<char>& c = *cand;
  auto dark = [&](int i) {
    return gap_comp[i] >= 0 && !c[i] && r.wall[i] == 0 && r.edge[i] == 0 && r.face[i] == 0 &&
           r.through[i] == 0 && r.shadow[i] == 0 && r.near[i] == 0 && r.cover[i] == 0;
  };
  auto face = [&](int i) { return r.OnFace(i); };
  // A virtual viewpoint's line of sight to a point far behind the face is a
  // guess (the point may have been seen from the other side); one to a
  // reveal, within the wall's depth, can only have passed the opening.
  auto through = [&](int i) {
    return c[i] && gap_comp[i] >= 0 && seen[gap_comp[i]] >= min_seen &&
           (!r.virtual_views || (r.through_from[i] & WallRaster::kReveal));
  };
  // The station that saw through cell t lies on the side of t towards cell
  // f (along the row or column): t is the far reveal or sill seen past f.
  auto beyond = [&](int t, int f, bool row) {
    const bool up = row ? f % r.nu > t % r.nu : f / r.nu > t / r.nu;
    const uint8_t side = row ? (up ? WallRaster::kFromRight : WallRaster::kFromLeft)
                             : (up ? WallRaster::kFromAbove : WallRaster::kFromBelow);
    return (r.through_from[t] & side) != 0;
  };
  std::vector<char> add(c.size(), 0);
  // Runs of dark cells along a row or column, cell k at index(k).
  auto runs = [&](int len, bool row, auto index) {
    for (int k = 0; k < len;) {
      if (!dark(index(k))) {
        ++k;
        continue;
      }
      int e = k;
      while (e + 1 < len && dark(index(e + 1))) ++e;
      if (k > 0 && e + 1 < len) {
        const int lo = index(k - 1), hi = index(e + 1);
        if ((through(lo) && through(hi)) || (through(lo) && face(hi) && beyond(lo, hi, row)) ||
            (face(lo) && through(hi) && beyond(hi, lo, row)))
          for (int j = k; j <= e; ++j) add[index(j)] = 1;
      }
      k = e + 1;
    }
  };
  for (int iv = 0; iv < r.nv; ++iv) runs(r.nu, true, [&](int k) { return r.Index(k, iv); });
  for (int iu = 0; iu < r.nu; ++iu) runs(r.nv, false, [&](int k) { return r.Index(iu, k); });
  for (size_t i = 0; i < add.size(); ++i) (*cand)[i] |= add[i];
  *added = std::move(add);
}

std::vector<CellRect> SplitAtFace(const WallRaster& r, const CellRect& c, const OpeningOptions& o) {
  std::vector<CellRect> out;
  const int rows = c.iv1 - c.iv0 + 1;
  int start = -1;  // first column of the current piece
  for (int iu = c.iu0; iu <= c.iu1 + 1; ++iu) {
    bool face = iu > c.iu1;
    if (!face) {
      int n = 0;
      for (int iv = c.iv0; iv <= c.iv1; ++iv) n += r.OnFace(r.Index(iu, iv));
      face = n >= o.opening_enclosed_ratio * rows;
    }
    if (!face && start < 0) start = iu;
    if (face && start >= 0) {
      CellRect p = c;
      p.iu0 = start, p.iu1 = iu - 1;
      p.support = 0;
      for (int iv = c.iv0; iv <= c.iv1; ++iv)
        for (int ju = p.iu0; ju <= p.iu1; ++ju) p.support += r.through[r.Index(ju, iv)];
      out.push_back(p);
      start = -1;
    }
  }
  return out;
}

bool NoWindow(const WallRaster& r, const WindowCells& w, const std::array<bool, 4>& closed,
              const OpeningOptions& o) {
  const int cells = (w.iu1 - w.iu0 + 1) * (w.iv1 - w.iv0 + 1);
  if (CoveredCells(r, w) >= o.opening_enclosed_ratio * cells) return true;
  const double radius = o.opening_alpha_radius_m;
  // The ceiling band above an opening is no gap by construction, so growing
  // counts it as closed: only points on the face there make a lintel (a
  // narrow one at the ceiling is mostly unassigned points: their normals tilt
  // towards the reveal and the ceiling).
  if (ShareAbove({&r.wall_uv, &r.edge_uv}, w, radius) >= o.opening_enclosed_ratio) return false;
  // Without a lintel: the ceiling seen passing over the wall's line above it
  // (the wall stops short of the ceiling there), or an open jamb.
  const double over = std::min(ShareAbove({&r.ceiling_front_uv}, w, radius),
                               ShareAbove({&r.ceiling_behind_uv}, w, radius));
  return over >= o.opening_enclosed_ratio || !(closed[0] && closed[1]);
}

}  // namespace scan2bim::stages::internal
