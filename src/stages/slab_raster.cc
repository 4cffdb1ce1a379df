#include "internal/slab_raster.h"

#include <algorithm>

namespace scan2bim::stages::internal {
namespace {

// The 4-neighbours of cell k inside the raster; returns how many.
int Neighbours(const Grid& g, size_t k, size_t out[4]) {
  const int i = int(k % g.w), j = int(k / g.w);
  int n = 0;
  if (i + 1 < g.w) out[n++] = k + 1;
  if (i > 0) out[n++] = k - 1;
  if (j + 1 < g.h) out[n++] = k + g.w;
  if (j > 0) out[n++] = k - g.w;
  return n;
}

}  // namespace

Mask Dilate(const Grid& g, const Mask& m, int r) {
  if (r <= 0) return m;
  // Rows, then columns: a cell is set when its window [c - r, c + r] holds a set cell.
  auto pass = [r](const Mask& in, Mask* out, int n, int lines, size_t step, size_t stride) {
    for (int l = 0; l < lines; ++l) {
      int last = -(1 << 30);
      for (int t = 0; t < n + r; ++t) {
        if (t < n && in[l * stride + t * step]) last = t;
        const int c = t - r;
        if (c >= 0 && c < n && last >= c - r) (*out)[l * stride + c * step] = 1;
      }
    }
  };
  Mask rows(g.size(), 0), out(g.size(), 0);
  pass(m, &rows, g.w, g.h, 1, size_t(g.w));
  pass(rows, &out, g.h, g.w, size_t(g.w), 1);
  return out;
}

Mask Not(const Mask& m) {
  Mask out(m.size());
  for (size_t k = 0; k < m.size(); ++k) out[k] = !m[k];
  return out;
}

Mask Flood(const Grid& g, const Mask& pass, const std::vector<size_t>& seeds) {
  Mask seen(g.size(), 0);
  std::vector<size_t> stack;
  for (size_t s : seeds)
    if (pass[s] && !seen[s]) seen[s] = 1, stack.push_back(s);
  size_t nb[4];
  while (!stack.empty()) {
    const size_t k = stack.back();
    stack.pop_back();
    for (int t = 0, n = Neighbours(g, k, nb); t < n; ++t)
      if (pass[nb[t]] && !seen[nb[t]]) seen[nb[t]] = 1, stack.push_back(nb[t]);
  }
  return seen;
}

std::vector<size_t> Border(const Grid& g) {
  std::vector<size_t> b;
  for (int i = 0; i < g.w; ++i) b.push_back(size_t(i)), b.push_back(size_t(g.h - 1) * g.w + i);
  for (int j = 0; j < g.h; ++j)
    b.push_back(size_t(j) * g.w), b.push_back(size_t(j) * g.w + g.w - 1);
  return b;
}

int Components(const Grid& g, const Mask& m, std::vector<int>* label) {
  label->assign(g.size(), -1);
  std::vector<size_t> stack;
  size_t nb[4];
  int count = 0;
  for (size_t k0 = 0; k0 < g.size(); ++k0) {
    if (!m[k0] || (*label)[k0] >= 0) continue;
    (*label)[k0] = count;
    stack.push_back(k0);
    while (!stack.empty()) {
      const size_t k = stack.back();
      stack.pop_back();
      for (int t = 0, n = Neighbours(g, k, nb); t < n; ++t)
        if (m[nb[t]] && (*label)[nb[t]] < 0) (*label)[nb[t]] = count, stack.push_back(nb[t]);
    }
    ++count;
  }
  return count;
}

Mask PolygonCells(const Grid& g, const std::vector<Eigen::Vector2d>& poly) {
  Mask m(g.size(), 0);
  if (poly.size() < 3) return m;
  // Even-odd rule along each row of cell centres.
  std::vector<double> xs;
  for (int j = 0; j < g.h; ++j) {
    const double y = (g.j0 + j + 0.5) * g.cell;
    xs.clear();
    for (size_t a = 0, b = poly.size() - 1; a < poly.size(); b = a++) {
      const Eigen::Vector2d &p = poly[a], &q = poly[b];
      if ((p.y() > y) != (q.y() > y))
        xs.push_back(p.x() + (y - p.y()) * (q.x() - p.x()) / (q.y() - p.y()));
    }
    std::sort(xs.begin(), xs.end());
    for (size_t t = 0; t + 1 < xs.size(); t += 2)
      for (int i = std::max(0, g.Col(xs[t] - 0.5 * g.cell) - g.i0);
           i < g.w && (g.i0 + i + 0.5) * g.cell < xs[t + 1]; ++i)
        if ((g.i0 + i + 0.5) * g.cell > xs[t]) m[size_t(j) * g.w + i] = 1;
  }
  return m;
}

}  // namespace scan2bim::stages::internal
