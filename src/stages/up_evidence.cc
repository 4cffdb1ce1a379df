#include "internal/up_evidence.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <unordered_map>
#include <unordered_set>

namespace scan2bim::stages::internal {
namespace {

constexpr double kHorizontalCos = 0.985;  // normals within 10 deg of the axis
constexpr double kLevelBinM = 0.1;        // height bins of the slab histogram
constexpr double kLevelCellM = 0.25;      // xy cells counted per bin (coverage)
constexpr double kLevelShare = 0.5;       // a slab covers half the largest one (a bed does not)
constexpr int kLevelMinCells = 20;        // ... and at least 1.25 m2
constexpr double kOnLevelM = 0.15;        // points this close to a slab belong to it
constexpr double kTopCellM = 0.1;         // cells of the furniture test
constexpr int kTopRing = 2;               // a wide top fills the 5 x 5 cells around ...
constexpr int kTopMinFilled = 20;  // ... at least this many (door heads, sills, beams are narrower)
constexpr double kTopLowM = 0.3, kTopHighM = 1.2;  // seats, beds, tables, counters above a floor
constexpr double kMinStoreyM = 1.8;                // slabs bounding a room are this far apart
constexpr double kSurfaceGapM = 0.3;               // heights closer than this are one surface
constexpr double kStoreyLowM = 2.1, kStoreyHighM = 3.8;  // floor to ceiling
constexpr double kWallMaxTilt = 0.26;                    // |n.z| of a wall normal (15 deg)
constexpr double kManhattanWindowRad = 10.0 * M_PI / 180.0;
constexpr double kWallCos = 0.906;      // wall points: normals within 25 deg (noisy walls)
constexpr double kWallBinM = 0.05;      // offset bins of the wall planes
constexpr size_t kWallMinPoints = 200;  // sample points of a wall plane
constexpr double kDoorColumnM = 0.1;    // columns along a wall
constexpr double kDoorLowM = 1.7, kDoorHighM = 2.5;  // door heights above the wall's foot
constexpr double kLintelM = 0.2;                     // wall seen above (or below) the gap
constexpr double kDoorMinWidthM = 0.6, kDoorMaxWidthM = 2.5;
constexpr double kDoorWeight = 1.5;  // doorway vote relative to the furniture vote

struct HPoint {
  double a, b, h;
};

int64_t Cell(double a, double b, double size) {
  const int64_t bias = int64_t(1) << 23;
  int64_t i = static_cast<int64_t>(std::floor(a / size)) + bias;
  int64_t j = static_cast<int64_t>(std::floor(b / size)) + bias;
  return (i << 24) | j;
}

// Large horizontal slabs: height bins covering many xy cells.
std::vector<double> SlabLevels(const std::vector<HPoint>& hp) {
  std::unordered_map<int64_t, std::unordered_set<int64_t>> cells;
  std::unordered_map<int64_t, std::vector<double>> heights;
  for (const HPoint& p : hp) {
    int64_t bin = static_cast<int64_t>(std::floor(p.h / kLevelBinM));
    cells[bin].insert(Cell(p.a, p.b, kLevelCellM));
    heights[bin].push_back(p.h);
  }
  size_t most = 0;
  for (const auto& [bin, c] : cells) most = std::max(most, c.size());
  auto coverage = [&](int64_t bin) {
    auto it = cells.find(bin);
    return it == cells.end() ? size_t(0) : it->second.size();
  };
  struct Level {
    double h;
    size_t cover;
  };
  std::vector<Level> found;
  for (const auto& [bin, c] : cells) {
    size_t n = c.size();
    if (n < kLevelMinCells || n < kLevelShare * most) continue;
    if (n < coverage(bin - 1) || n <= coverage(bin + 1)) continue;  // local maximum
    std::vector<double> h = heights[bin];
    std::nth_element(h.begin(), h.begin() + h.size() / 2, h.end());
    found.push_back({h[h.size() / 2], n});
  }
  std::sort(found.begin(), found.end(), [](const Level& x, const Level& y) { return x.h < y.h; });
  std::vector<Level> kept;  // two slabs closer than 0.3 m: the larger one
  for (const Level& l : found) {
    if (!kept.empty() && l.h - kept.back().h < 0.3) {
      if (l.cover > kept.back().cover) kept.back() = l;
      continue;
    }
    kept.push_back(l);
  }
  std::vector<double> levels;
  for (const Level& l : kept) levels.push_back(l.h);
  return levels;
}

bool OnLevel(double h, const std::vector<double>& levels) {
  for (double l : levels)
    if (std::abs(h - l) < kOnLevelM) return true;
  return false;
}

// Wide horizontal patches between the slabs, by their height above the slab
// below and below the slab above.
void FurnitureTops(const std::vector<HPoint>& hp, UpEvidence* e) {
  std::unordered_map<int64_t, std::vector<double>> between;
  for (const HPoint& p : hp)
    if (!OnLevel(p.h, e->levels)) between[Cell(p.a, p.b, kTopCellM)].push_back(p.h);
  std::unordered_map<int64_t, double> median;
  for (auto& [c, h] : between) {
    std::nth_element(h.begin(), h.begin() + h.size() / 2, h.end());
    median[c] = h[h.size() / 2];
  }
  size_t up_cells = 0, down_cells = 0;
  for (const auto& [c, m] : median) {
    int filled = 0;
    for (int64_t di = -kTopRing; di <= kTopRing; ++di)
      for (int64_t dj = -kTopRing; dj <= kTopRing; ++dj) {
        auto it = median.find(c + di * (int64_t(1) << 24) + dj);  // no shift of a negative
        filled += it != median.end() && std::abs(it->second - m) < 0.1;
      }
    if (filled < kTopMinFilled) continue;
    const double* below = nullptr;
    const double* above = nullptr;
    for (const double& l : e->levels) {
      if (l < m) below = &l;
      if (l > m && !above) above = &l;
    }
    // Only between two slabs a room height apart (cropped clouds have none).
    if (!below || !above || *above - *below < kMinStoreyM) continue;
    const bool up = m - *below >= kTopLowM && m - *below <= kTopHighM;
    const bool down = *above - m >= kTopLowM && *above - m <= kTopHighM;
    up_cells += up && !down;
    down_cells += down && !up;
  }
  e->furniture_up = static_cast<double>(up_cells) * kTopCellM * kTopCellM;
  e->furniture_down = static_cast<double>(down_cells) * kTopCellM * kTopCellM;
}

// Doorways: columns of a wall plane empty from its foot up to a door height
// with wall above (a lintel), in runs at least a door wide.
void DoorGaps(const std::vector<Eigen::Vector3f>& points,
              const std::vector<Eigen::Vector3f>& normals, const Eigen::Vector3d& up,
              const Eigen::Vector3d& w, UpEvidence* e) {
  const Eigen::Vector3d along = up.cross(w).normalized();
  struct VPoint {
    double t, s, h;
  };
  std::vector<VPoint> vp;
  for (size_t i = 0; i < points.size(); ++i) {
    if (std::abs(normals[i].cast<double>().dot(w)) < kWallCos) continue;
    const Eigen::Vector3d p = points[i].cast<double>();
    vp.push_back({w.dot(p), along.dot(p), up.dot(p)});
  }
  std::map<int64_t, std::vector<const VPoint*>>
      by_offset;  // ordered: sums do not depend on hashing
  for (const VPoint& p : vp)
    by_offset[static_cast<int64_t>(std::floor(p.t / kWallBinM))].push_back(&p);
  for (const auto& [bin, members] : by_offset) {
    if (members.size() < kWallMinPoints) continue;
    bool peak = true;  // the fullest offset bin of its neighbourhood is the plane
    for (int64_t d = -2; d <= 2 && peak; ++d) {
      auto it = by_offset.find(bin + d);
      if (d != 0 && it != by_offset.end())
        peak = d < 0 ? it->second.size() < members.size() : it->second.size() <= members.size();
    }
    if (!peak) continue;
    std::vector<const VPoint*> wall;
    for (int64_t d = -1; d <= 1; ++d) {
      auto it = by_offset.find(bin + d);
      if (it != by_offset.end()) wall.insert(wall.end(), it->second.begin(), it->second.end());
    }
    std::vector<double> h;
    for (const VPoint* p : wall) h.push_back(p->h);
    std::sort(h.begin(), h.end());
    const double lo = h[h.size() / 50], hi = h[h.size() - 1 - h.size() / 50];
    if (hi - lo < kDoorLowM + 0.3) continue;
    std::map<int64_t, std::pair<double, double>> column;  // lowest and highest point
    for (const VPoint* p : wall) {
      auto [it, fresh] = column.emplace(static_cast<int64_t>(std::floor(p->s / kDoorColumnM)),
                                        std::make_pair(p->h, p->h));
      it->second.first = std::min(it->second.first, p->h);
      it->second.second = std::max(it->second.second, p->h);
    }
    auto runs = [&](bool from_foot) {
      double total = 0;
      int64_t start = 0, prev = 0;
      bool open = false;
      auto close = [&] {
        double width = (prev - start + 1) * kDoorColumnM;
        if (open && width >= kDoorMinWidthM && width <= kDoorMaxWidthM) total += width;
        open = false;
      };
      for (const auto& [c, range] : column) {
        const double gap = from_foot ? range.first - lo : hi - range.second;
        const bool door =
            gap >= kDoorLowM && gap <= kDoorHighM && range.second - range.first >= kLintelM;
        if (door && open && c == prev + 1) {
          prev = c;
          continue;
        }
        close();
        if (door) {
          open = true;
          start = prev = c;
        }
      }
      close();
      return total;
    };
    e->doors_up += runs(true);
    e->doors_down += runs(false);
  }
}

}  // namespace

double UpEvidence::Score() const {
  // Normalised votes, each needing about half a square metre (or metre) to
  // count fully. Doorways weigh more: lamps, bulkheads and ducts hang below
  // ceilings like tops over a floor, while a gap from the top of a wall is rare.
  const double f = (furniture_up - furniture_down) / (furniture_up + furniture_down + 0.5);
  const double d = (doors_up - doors_down) / (doors_up + doors_down + 0.5);
  return f + kDoorWeight * d;
}

std::string UpEvidence::Describe() const {
  char buf[300];
  std::snprintf(buf, sizeof buf,
                "%zu slab levels (%.2f..%.2f m); furniture tops %.2f m2 vs undersides %.2f m2; "
                "doorways %.1f m vs %.1f m",
                levels.size(), levels.empty() ? 0.0 : levels.front(),
                levels.empty() ? 0.0 : levels.back(), furniture_up, furniture_down, doors_up,
                doors_down);
  return buf;
}

double StoreyShare(const std::vector<Eigen::Vector3f>& points,
                   const std::vector<Eigen::Vector3f>& normals, const Eigen::Vector3d& axis) {
  const Eigen::Vector3d e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
  std::unordered_map<int64_t, std::vector<double>> cells;
  for (size_t i = 0; i < points.size(); ++i) {
    if (std::abs(normals[i].cast<double>().dot(axis)) < kHorizontalCos) continue;
    const Eigen::Vector3d p = points[i].cast<double>();
    cells[Cell(e1.dot(p), e2.dot(p), kLevelCellM)].push_back(axis.dot(p));
  }
  size_t used = 0, storey = 0;
  for (auto& [c, h] : cells) {
    if (h.size() < 3) continue;
    ++used;
    std::sort(h.begin(), h.end());
    // Consecutive surfaces of the column (height runs split by kSurfaceGapM
    // or more) a floor-to-ceiling height apart.
    bool found = false;
    for (size_t k = 1; k < h.size() && !found; ++k) {
      const double gap = h[k] - h[k - 1];
      found = gap > kSurfaceGapM && gap >= kStoreyLowM && gap <= kStoreyHighM;
    }
    storey += found;
  }
  return used ? static_cast<double>(storey) / static_cast<double>(used) : 0.0;
}

double RefineManhattanDeg(const std::vector<Eigen::Vector3f>& normals,
                          const Eigen::Matrix3d& rotation, double fallback_deg) {
  std::vector<double> az;
  for (const auto& n : normals) {
    const Eigen::Vector3d w = rotation * n.cast<double>();
    if (std::abs(w.z()) > kWallMaxTilt) continue;
    az.push_back(std::atan2(w.y(), w.x()));
  }
  if (az.size() < 50) return fallback_deg;
  auto mean4 = [&](double centre, double half_width) {
    double c = 0, s = 0;
    for (double a : az) {
      double d = std::remainder(4 * (a - centre), 2 * M_PI);
      if (std::abs(d) > 4 * half_width) continue;
      c += std::cos(4 * a);
      s += std::sin(4 * a);
    }
    return std::atan2(s, c) / 4;
  };
  double m = mean4(0.0, M_PI);  // every wall normal
  for (int it = 0; it < 3; ++it) m = mean4(m, kManhattanWindowRad);
  return m * 180.0 / M_PI;
}

UpEvidence UpSignEvidence(const std::vector<Eigen::Vector3f>& points,
                          const std::vector<Eigen::Vector3f>& normals, const Eigen::Vector3d& up,
                          const std::vector<Eigen::Vector3d>& wall_normals) {
  const Eigen::Vector3d e1 = up.unitOrthogonal(), e2 = up.cross(e1);
  std::vector<HPoint> hp;
  for (size_t i = 0; i < points.size(); ++i) {
    if (std::abs(normals[i].cast<double>().dot(up)) < kHorizontalCos) continue;
    const Eigen::Vector3d p = points[i].cast<double>();
    hp.push_back({e1.dot(p), e2.dot(p), up.dot(p)});
  }
  UpEvidence e;
  e.levels = SlabLevels(hp);
  FurnitureTops(hp, &e);
  for (const Eigen::Vector3d& w : wall_normals) {
    Eigen::Vector3d h = w - up * up.dot(w);
    if (h.norm() > 0.9) DoorGaps(points, normals, up, h.normalized(), &e);
  }
  return e;
}

}  // namespace scan2bim::stages::internal
