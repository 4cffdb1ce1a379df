// Point -> room of a mesh scene.
#include "internal/mesh_rooms.h"

#include <algorithm>
#include <cmath>

namespace scan2bim::sim::internal {
namespace {

constexpr double kCellM = 1.0;  // grid cell of the footprint index
constexpr double kZToleranceM =
    0.03;  // floors / ceilings measured to a few mm; surfaces sit on the bounds

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  return (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
}

}  // namespace

bool InTriangle2(const std::array<Eigen::Vector2d, 3>& t, const Eigen::Vector2d& p) {
  const double d0 = Cross(t[0], t[1], p), d1 = Cross(t[1], t[2], p), d2 = Cross(t[2], t[0], p);
  const double eps = 1e-12;
  const bool neg = d0 < -eps || d1 < -eps || d2 < -eps;
  const bool pos = d0 > eps || d1 > eps || d2 > eps;
  return !(neg && pos);
}

RoomLocator::RoomLocator(const MeshScene& m, std::vector<int> rooms)
    : m_(m), rooms_(std::move(rooms)) {
  for (size_t k = 0; k < rooms_.size(); ++k) {
    const MeshRoom& r = m_.rooms[rooms_[k]];
    for (size_t t = 0; t < r.footprint.size(); ++t) {
      Eigen::Vector2d lo = r.footprint[t][0], hi = lo;
      for (const auto& v : r.footprint[t]) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
      for (long long i = std::floor(lo.x() / kCellM); i <= std::floor(hi.x() / kCellM); ++i)
        for (long long j = std::floor(lo.y() / kCellM); j <= std::floor(hi.y() / kCellM); ++j)
          cells_[Key(i, j)].push_back({static_cast<int>(k), static_cast<int>(t)});
    }
  }
}

int RoomLocator::Find(const Eigen::Vector3d& p) const {
  auto it = cells_.find(Key(std::floor(p.x() / kCellM), std::floor(p.y() / kCellM)));
  if (it == cells_.end()) return -1;
  int best = -1;
  for (const Entry& e : it->second) {
    if (best >= 0 && e.room >= best) continue;
    const MeshRoom& r = m_.rooms[rooms_[e.room]];
    if (p.z() < r.floor_z - kZToleranceM || p.z() > std::max(r.top_z, r.ceiling_z) + kZToleranceM)
      continue;
    if (InTriangle2(r.footprint[e.tri], p.head<2>())) best = e.room;
  }
  return best;
}

}  // namespace scan2bim::sim::internal
