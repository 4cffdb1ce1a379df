// Window panes and the rules that tell a window-like hole from no window.
#include <algorithm>
#include <cmath>
#include <vector>

#include "internal/openings_windows.h"

namespace scan2bim::stages::internal {
namespace {

// Share of [w.ul, w.ur] under face points above the window's top (up to its
// storey's ceiling), each covering the alpha radius around it as the wall's
// alpha shape does: a lintel, however sparsely sampled. The unassigned points
// on the face count: a narrow lintel at the ceiling is mostly such (its
// normals tilt towards the reveal and the ceiling).
double WallAboveShare(const WallRaster& r, const WindowCells& w, double radius) {
  std::vector<double> us;
  for (const auto* samples : {&r.wall_uv, &r.edge_uv})
    for (const Eigen::Vector2d& p : *samples)
      if (p.y() > w.vt && p.y() <= w.ceiling_z && p.x() >= w.ul - radius && p.x() <= w.ur + radius)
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

bool NoWindow(const WallRaster& r, const WindowCells& w, const std::array<bool, 4>& closed,
              const OpeningOptions& o) {
  const int cells = (w.iu1 - w.iu0 + 1) * (w.iv1 - w.iv0 + 1);
  if (CoveredCells(r, w) >= o.opening_enclosed_ratio * cells) return true;
  // The ceiling band above an opening is no gap by construction, so growing
  // counts it as closed: only wall points there make a lintel.
  const bool lintel = WallAboveShare(r, w, o.opening_alpha_radius_m) >= o.opening_enclosed_ratio;
  return !lintel && !(closed[0] && closed[1]);
}

}  // namespace scan2bim::stages::internal
