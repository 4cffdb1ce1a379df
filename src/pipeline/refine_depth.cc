// Depth images of refine-openings' coarse search (internal/refine_depth.h).
#include "internal/refine_depth.h"

#include <algorithm>
#include <cmath>

namespace scan2bim::pipeline::internal {

using Eigen::Vector3d;

void Grid::FillAndMarkHole(const Rect& r, double deep) {
  const Grid g = *this;
  for (int j = 0; j < nz; ++j)
    for (int i = 0; i < ns; ++i) {
      const size_t k = static_cast<size_t>(j) * ns + i;
      if (cnt[k]) continue;
      float s = 0, q = 0;
      int n = 0;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di)
          if (g.At(i + di, j + dj, &q)) s += q, ++n;
      const double sc = s0 + (i + 0.5) * cell, zc = z0 + (j + 0.5) * cell;
      if (n)
        sum[k] = lo[k] = hi[k] = s / n, cnt[k] = 1;
      else if (sc > r.s0 + cell && sc < r.s1 - cell && zc > r.z0 + cell && zc < r.z1 - cell)
        sum[k] = lo[k] = hi[k] = static_cast<float>(deep), cnt[k] = 1;
    }
}

// Local depth kept in an image: in front up to front_m, everything deeper
// than the wall's far face (seen through the opening) at one depth.
bool ClampDepth(Vector3d* l, double deep, const RefineOptions& o) {
  if (l->z() > o.front_m) return false;
  if (l->z() < deep) l->z() = deep;
  return true;
}

// The occupied cells of `pts` (local), weighted so that the wall face and the
// relief count half each (the relief locates the opening).
std::vector<Cell> Cells(const std::vector<Vector3d>& pts, double s0, double z0, double cell,
                        double deep, size_t* relief) {
  double smin = 1e9, zmin = 1e9, smax = -1e9, zmax = -1e9;
  for (const Vector3d& l : pts)
    smin = std::min(smin, l.x()), smax = std::max(smax, l.x()), zmin = std::min(zmin, l.y()),
    zmax = std::max(zmax, l.y());
  std::vector<Cell> out;
  *relief = 0;
  if (pts.empty()) return out;
  // Cells on the same lattice as (s0, z0): index offsets are whole cells.
  const int i0 = static_cast<int>(std::floor((smin - s0) / cell));
  const int j0 = static_cast<int>(std::floor((zmin - z0) / cell));
  Grid g(s0 + i0 * cell, z0 + j0 * cell, smax, zmax, cell);
  for (const Vector3d& l : pts) g.Add(l);
  // Empty cells with data on both sides along their row and their column
  // are a hole in what the camera saw (an opening, glass), not out of view.
  std::vector<int> row_lo(g.nz, g.ns), row_hi(g.nz, -1), col_lo(g.ns, g.nz), col_hi(g.ns, -1);
  for (int j = 0; j < g.nz; ++j)
    for (int i = 0; i < g.ns; ++i)
      if (g.cnt[static_cast<size_t>(j) * g.ns + i]) {
        row_lo[j] = std::min(row_lo[j], i), row_hi[j] = std::max(row_hi[j], i);
        col_lo[i] = std::min(col_lo[i], j), col_hi[i] = std::max(col_hi[i], j);
      }
  size_t face = 0;
  for (int j = 0; j < g.nz; ++j)
    for (int i = 0; i < g.ns; ++i) {
      float q = 0;
      if (!g.cnt[static_cast<size_t>(j) * g.ns + i]) {
        if (i <= row_lo[j] || i >= row_hi[j] || j <= col_lo[i] || j >= col_hi[i]) continue;
        q = static_cast<float>(deep);
      } else if (!g.At(i, j, &q)) {
        continue;
      }
      out.push_back({i + i0, j + j0, q, 1.0f});
      (std::abs(q) < kFaceTolM ? face : *relief)++;
    }
  if (!face || !*relief) return out;
  const float wr = static_cast<float>(face) / static_cast<float>(*relief);
  for (Cell& c : out)
    if (std::abs(c.q) >= kFaceTolM) c.weight = wr;
  return out;
}

// Agreement of `cells` shifted by (di, dj) with `tls`: +weight where the
// depths agree (relief only within the opening's band: the relief that
// locates the cloud must be the opening's), -weight where they differ, over
// the total weight; -1 when the cloud's face intrudes into the opening (Inside).
double Score(const Grid& tls, const Band& band, const Inside& inside,
             const std::vector<Cell>& cells, int di, int dj) {
  double num = 0, den = 0;
  size_t intruding = 0;
  for (const Cell& c : cells) {
    den += c.weight;
    float q = 0;
    const int i = c.i + di, j = c.j + dj;
    if (!tls.At(i, j, &q)) continue;
    const bool face = std::abs(c.q) < kFaceTolM;
    if (std::abs(q - c.q) >= kMatchM) {
      num -= c.weight;
      intruding += face && std::abs(q) >= kFaceTolM && inside.In(i, j);
    } else if (face || band.In(i, j)) {
      num += c.weight;
    }
  }
  if (static_cast<double>(intruding) * tls.cell * tls.cell > kMaxIntrusionM2) return -1;
  return den > 0 ? num / den : 0;
}

}  // namespace scan2bim::pipeline::internal
