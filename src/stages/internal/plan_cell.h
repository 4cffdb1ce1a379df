// Cells of a horizontal (plan) grid packed into one 64-bit key: the one
// packing of the stages that bucket points by plan cell (wall_side.h,
// classify_floors.cc).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>

namespace scan2bim::stages::internal {

// Cell (i, j): i in the high 32 bits, j's two's complement in the low ones,
// shifted as unsigned (a negative i has no left shift before C++20). Unique
// for |i|, |j| < 2^31, which any indoor scan's cells are.
inline int64_t PlanCellKey(int i, int j) {
  return static_cast<int64_t>(static_cast<uint64_t>(int64_t(i)) << 32) ^ uint32_t(j);
}

// The cell of side `cell` metres holding q's xy.
inline int64_t PlanCellKey(const Eigen::Vector3f& q, double cell) {
  return PlanCellKey(int(std::floor(q.x() / cell)), int(std::floor(q.y() / cell)));
}

// The indices of a key's cell (two's complement back to signed).
inline int PlanCellI(int64_t key) { return int32_t(uint32_t(uint64_t(key) >> 32)); }
inline int PlanCellJ(int64_t key) { return int32_t(uint32_t(uint64_t(key))); }

}  // namespace scan2bim::stages::internal
