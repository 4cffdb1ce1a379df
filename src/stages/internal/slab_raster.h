// Binary rasters for the slab outlines: a grid of square cells over the
// floor plan, square dilation, 4-connected floods and components.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <vector>

namespace scan2bim::stages::internal {

using Mask = std::vector<char>;

// A w x h raster of cells of side `cell`, cell (i, j) covering
// [i * cell, (i + 1) * cell) x [j * cell, (j + 1) * cell), i from i0, j from j0.
struct Grid {
  double cell = 0;
  int i0 = 0, j0 = 0, w = 0, h = 0;
  size_t size() const { return size_t(w) * h; }
  size_t Index(int i, int j) const { return size_t(j - j0) * w + (i - i0); }
  bool In(int i, int j) const { return i >= i0 && j >= j0 && i < i0 + w && j < j0 + h; }
  int Col(double x) const { return int(std::floor(x / cell)); }
  // The cell holding p, or -1 outside the raster.
  long At(const Eigen::Vector2d& p) const {
    const int i = Col(p.x()), j = Col(p.y());
    return In(i, j) ? long(Index(i, j)) : -1;
  }
  Eigen::Vector2d Centre(size_t k) const {
    return {(i0 + int(k % w) + 0.5) * cell, (j0 + int(k / w) + 0.5) * cell};
  }
};

// Square dilation by r cells; cells beyond the raster count as empty.
Mask Dilate(const Grid& g, const Mask& m, int r);
Mask Not(const Mask& m);
// Cells 4-connected to `seeds` through cells where `pass` is set.
Mask Flood(const Grid& g, const Mask& pass, const std::vector<size_t>& seeds);
// The raster's border cells.
std::vector<size_t> Border(const Grid& g);
// 4-connected components of `m`: a label per cell (-1 outside m); returns the count.
int Components(const Grid& g, const Mask& m, std::vector<int>* label);
// Cells whose centre lies inside the polygon.
Mask PolygonCells(const Grid& g, const std::vector<Eigen::Vector2d>& poly);

}  // namespace scan2bim::stages::internal
