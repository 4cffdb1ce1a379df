// Truth points bucketed in plan (xy) cells, for the evaluation's searches
// along walls and around openings.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace scan2bim::eval::internal {

class PlanBuckets {
 public:
  // Buckets the points whose index `keep` accepts, in cells of side cell_m.
  template <class Keep>
  PlanBuckets(const std::vector<Eigen::Vector3d>& points, double cell_m, Keep keep)
      : cell_(cell_m) {
    for (size_t i = 0; i < points.size(); ++i)
      if (keep(i)) cells_[Key(Cell(points[i].x()), Cell(points[i].y()))].push_back(int32_t(i));
  }

  // Calls f(index) for the points bucketed within `reach` of c (a superset).
  template <class F>
  void ForNear(const Eigen::Vector2d& c, double reach, F f) const {
    for (int64_t i = Cell(c.x() - reach); i <= Cell(c.x() + reach); ++i)
      for (int64_t j = Cell(c.y() - reach); j <= Cell(c.y() + reach); ++j) {
        auto it = cells_.find(Key(i, j));
        if (it == cells_.end()) continue;
        for (int32_t idx : it->second) f(idx);
      }
  }

 private:
  int64_t Cell(double v) const { return static_cast<int64_t>(std::floor(v / cell_)); }
  // Shifted as unsigned: a negative i has no left shift before C++20.
  static int64_t Key(int64_t i, int64_t j) {
    return static_cast<int64_t>(static_cast<uint64_t>(i) << 32) ^ (j & 0xffffffff);
  }
  double cell_;
  std::unordered_map<int64_t, std::vector<int32_t>> cells_;
};

}  // namespace scan2bim::eval::internal
