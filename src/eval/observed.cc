// Observed truth walls and rooms (doors and windows: observed_openings.cc).
#include "scan2bim/eval/observed.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "internal/plan_buckets.h"
#include "scan2bim/core/point_cloud.h"

namespace scan2bim::eval {

namespace {

constexpr double kBucketM = 1.0;  // xy buckets of the point index

using internal::PlanBuckets;

// The points of the classes `keep` accepts (all when there are no classes).
PlanBuckets BucketPoints(const std::vector<Eigen::Vector3d>& points,
                         const std::vector<int32_t>& truth_class, bool (*keep)(int32_t)) {
  return PlanBuckets(points, kBucketM,
                     [&](size_t i) { return i >= truth_class.size() || keep(truth_class[i]); });
}

bool WallClass(int32_t c) { return c == static_cast<int32_t>(PointClass::kWall); }

bool SlabClass(int32_t c) {
  return c == static_cast<int32_t>(PointClass::kFloor) ||
         c == static_cast<int32_t>(PointClass::kCeiling);
}

using Cell = std::pair<int, int>;

// Square dilation by r cells of a w x h mask (cells beyond it count as empty).
std::vector<char> DilateMask(const std::vector<char>& m, int w, int h, int r) {
  std::vector<char> rows(m.size(), 0), out(m.size(), 0);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      for (int d = std::max(0, i - r); d <= std::min(w - 1, i + r) && !rows[j * w + i]; ++d)
        rows[j * w + i] = m[j * w + d];
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      for (int d = std::max(0, j - r); d <= std::min(h - 1, j + r) && !out[j * w + i]; ++d)
        out[j * w + i] = rows[d * w + i];
  return out;
}

// Cells of the morphological closing of `cells` by r cells, holes filled
// (a desk's or a cupboard's shadow on both slabs, enclosed by seen slab).
size_t ClosedCount(const std::set<Cell>& cells, int r) {
  int i0 = cells.begin()->first, i1 = i0, j0 = cells.begin()->second, j1 = j0;
  for (const Cell& c : cells) {
    i0 = std::min(i0, c.first), i1 = std::max(i1, c.first);
    j0 = std::min(j0, c.second), j1 = std::max(j1, c.second);
  }
  const int pad = r + 1, w = i1 - i0 + 1 + 2 * pad, h = j1 - j0 + 1 + 2 * pad;
  std::vector<char> m(size_t(w) * h, 0);
  for (const Cell& c : cells) m[size_t(c.second - j0 + pad) * w + (c.first - i0 + pad)] = 1;
  std::vector<char> grown = DilateMask(m, w, h, r);
  for (char& x : grown) x = !x;
  const std::vector<char> open = DilateMask(grown, w, h, r);  // not in the closing
  // Flood the open cells from the border (it is open: padded); the rest is observed.
  std::vector<char> reached(open.size(), 0);
  std::vector<int> stack = {0};
  reached[0] = 1;
  while (!stack.empty()) {
    const int k = stack.back(), i = k % w, j = k / w;
    stack.pop_back();
    const int next[4][2] = {{i - 1, j}, {i + 1, j}, {i, j - 1}, {i, j + 1}};
    for (const auto& q : next) {
      if (q[0] < 0 || q[1] < 0 || q[0] >= w || q[1] >= h) continue;
      const int n = q[1] * w + q[0];
      if (open[n] && !reached[n]) reached[n] = 1, stack.push_back(n);
    }
  }
  return size_t(std::count(reached.begin(), reached.end(), 0));
}

}  // namespace

std::vector<std::vector<char>> ObservedWallBins(const std::vector<Wall>& walls,
                                                const std::vector<Eigen::Vector3d>& points,
                                                const std::vector<int32_t>& truth_class,
                                                double min_density_per_m2, double bin_m,
                                                double depth_m) {
  const PlanBuckets buckets = BucketPoints(points, truth_class, WallClass);
  std::vector<std::vector<char>> out(walls.size());
  for (size_t w = 0; w < walls.size(); ++w) {
    const Wall& wall = walls[w];
    const double len = wall.Length();
    if (!(len > 0)) continue;
    const Eigen::Vector2d u = (wall.end - wall.start) / len, n(-u.y(), u.x());
    const int bins = std::max(1, static_cast<int>(std::ceil(len / bin_m)));
    std::vector<int> count(bins, 0);
    const Eigen::Vector2d c = 0.5 * (wall.start + wall.end);
    buckets.ForNear(c, 0.5 * len + depth_m, [&](int32_t idx) {
      const Eigen::Vector3d& p = points[idx];
      const Eigen::Vector2d d = p.head<2>() - wall.start;
      const double t = d.dot(u);
      if (std::abs(d.dot(n)) > depth_m || t < 0 || t >= len) return;
      if (wall.HasHeight() && (p.z() < wall.bottom_z || p.z() > wall.top_z)) return;
      ++count[std::min(bins - 1, static_cast<int>(t / bin_m))];
    });
    const double height = wall.HasHeight() ? wall.Height() : 1.0;
    out[w].resize(bins);
    for (int b = 0; b < bins; ++b) {
      const double piece = std::min(bin_m, len - b * bin_m);
      out[w][b] = count[b] >= min_density_per_m2 * piece * height;
    }
  }
  return out;
}

std::map<int32_t, double> ObservedRoomArea(const std::vector<Eigen::Vector3d>& points,
                                           const std::vector<int32_t>& truth_class,
                                           const std::vector<int32_t>& truth_room, double cell_m,
                                           double close_m) {
  std::map<int32_t, std::set<Cell>> cells;
  const size_t n = std::min({points.size(), truth_class.size(), truth_room.size()});
  for (size_t i = 0; i < n; ++i)
    if (truth_room[i] >= 0 && SlabClass(truth_class[i]))
      cells[truth_room[i]].emplace(int(std::floor(points[i].x() / cell_m)),
                                   int(std::floor(points[i].y() / cell_m)));
  std::map<int32_t, double> area;
  const int r = std::max(0, int(std::lround(close_m / cell_m)));
  for (const auto& [room, set] : cells) area[room] = ClosedCount(set, r) * cell_m * cell_m;
  return area;
}

}  // namespace scan2bim::eval
