// refine-openings' second plane finder (paper 001 section 5.2): MLESAC under
// the orthogonality constraint. Every frame plane's normal is one of the
// local axes, so a plane is one number, its offset along that axis: a
// hypothesis is one point's coordinate, scored by the negative
// log-likelihood of a Gaussian-inlier / uniform-outlier mixture (Torr and
// Zisserman's MLESAC, the mixing share by EM), and the best is peeled off,
// split into connected pieces, until no plane of plane_min_points is left.
#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <utility>

#include "internal/refine.h"
#include "scan2bim/core/math.h"

namespace scan2bim::pipeline::internal {
namespace {

using Eigen::Vector3d;

// Hypotheses per peel and the points scoring them (a fixed-seed sample:
// the same crop gives the same planes).
constexpr int kHypotheses = 200;
constexpr size_t kScorePoints = 4000;
constexpr int kEmIterations = 5;
// Inlier noise: half the plane distance (the distance is about 2 sigma).
constexpr double kSigmaShare = 0.5;
// Pieces of one offset further apart than about two cells are two planes
// (region growing's coplanar merge bridges 10 cm gaps).
constexpr double kPieceCellM = 0.05;
constexpr int kMaxPlanesPerAxis = 24;

// MLESAC's cost of offset h over the coordinates c (smaller is better).
double MixtureCost(const std::vector<double>& c, double h, double sigma, double range) {
  const double norm = 1.0 / (std::sqrt(2 * M_PI) * sigma), outlier = 1.0 / range;
  double gamma = 0.5;
  std::vector<double> in(c.size());
  for (size_t i = 0; i < c.size(); ++i) {
    const double e = (c[i] - h) / sigma;
    in[i] = norm * std::exp(-0.5 * e * e);
  }
  for (int it = 0; it < kEmIterations; ++it) {
    double z = 0;
    for (double p : in) z += gamma * p / (gamma * p + (1 - gamma) * outlier);
    gamma = z / c.size();
  }
  double cost = 0;
  for (double p : in) cost -= std::log(gamma * p + (1 - gamma) * outlier);
  return cost;
}

// The best offset for the coordinates `c` along one axis.
double BestOffset(const std::vector<double>& c, double sigma, std::mt19937* rng) {
  const size_t step = std::max<size_t>(1, c.size() / kScorePoints);
  std::vector<double> sample;
  for (size_t i = 0; i < c.size(); i += step) sample.push_back(c[i]);
  const auto [lo, hi] = std::minmax_element(sample.begin(), sample.end());
  const double range = std::max(*hi - *lo, 10 * sigma);
  double best = sample[0], best_cost = INFINITY;
  for (int t = 0; t < kHypotheses; ++t) {
    const double h = sample[(*rng)() % sample.size()];
    const double cost = MixtureCost(sample, h, sigma, range);
    if (cost < best_cost) best_cost = cost, best = h;
  }
  return best;
}

// Splits inliers (local points, plane on `axis`) into pieces connected on a
// kPieceCellM grid over the other two axes (8-neighbours).
std::vector<std::vector<int>> Pieces(const std::vector<Vector3d>& local,
                                     const std::vector<int>& inliers, int axis) {
  const int a = (axis + 1) % 3, b = (axis + 2) % 3;
  std::map<std::pair<int, int>, std::vector<int>> cells;
  for (int i : inliers)
    cells[{static_cast<int>(std::floor(local[i][a] / kPieceCellM)),
           static_cast<int>(std::floor(local[i][b] / kPieceCellM))}]
        .push_back(i);
  std::map<std::pair<int, int>, int> piece;
  std::vector<std::vector<int>> out;
  for (const auto& [key, pts] : cells) {
    if (piece.count(key)) continue;
    const int id = static_cast<int>(out.size());
    out.emplace_back();
    std::vector<std::pair<int, int>> stack = {key};
    piece[key] = id;
    while (!stack.empty()) {
      const auto [x, y] = stack.back();
      stack.pop_back();
      const std::vector<int>& here = cells.at({x, y});
      out[id].insert(out[id].end(), here.begin(), here.end());
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy) {
          const std::pair<int, int> n{x + dx, y + dy};
          if (cells.count(n) && !piece.count(n)) piece[n] = id, stack.push_back(n);
        }
    }
  }
  return out;
}

}  // namespace

FramePlane AxisPlane(const std::vector<Vector3d>& local, const std::vector<int>& pts, int axis,
                     int sign, double extent_trim) {
  FramePlane fp;
  fp.axis = axis;
  fp.sign = sign;
  fp.points = pts.size();
  std::vector<double> coord[3];
  for (int i : pts)
    for (int k = 0; k < 3; ++k) coord[k].push_back(local[i][k]);
  fp.offset_m = Quantile(coord[axis], 0.5);
  for (int k = 0; k < 3; ++k) {
    fp.lo[k] = Quantile(coord[k], extent_trim);
    fp.hi[k] = Quantile(coord[k], 1 - extent_trim);
  }
  return fp;
}

std::vector<FramePlane> MlesacPlanes(const std::vector<Vector3d>& local,
                                     const std::vector<Vector3d>& normals, const RefineOptions& o,
                                     double extent_trim) {
  const double cos_snap = std::cos(Radians(o.snap_deg)), sigma = kSigmaShare * o.plane_distance_m;
  std::mt19937 rng(1);
  std::vector<FramePlane> out;
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {1, -1}) {
      std::vector<int> group;  // points facing along sign * axis
      for (size_t i = 0; i < local.size(); ++i)
        if (sign * normals[i][axis] >= cos_snap) group.push_back(static_cast<int>(i));
      for (int n = 0;
           n < kMaxPlanesPerAxis && group.size() >= static_cast<size_t>(o.plane_min_points); ++n) {
        std::vector<double> c;
        for (int i : group) c.push_back(local[i][axis]);
        double h = BestOffset(c, sigma, &rng);
        // Least squares on its inliers, once: the hypothesis is one noisy point.
        double sum = 0;
        int count = 0;
        for (double v : c)
          if (std::abs(v - h) < o.plane_distance_m) sum += v, ++count;
        if (count) h = sum / count;
        std::vector<int> inliers, rest;
        for (size_t j = 0; j < group.size(); ++j)
          (std::abs(c[j] - h) < o.plane_distance_m ? inliers : rest).push_back(group[j]);
        if (inliers.size() < static_cast<size_t>(o.plane_min_points)) break;
        for (const std::vector<int>& piece : Pieces(local, inliers, axis))
          if (piece.size() >= static_cast<size_t>(o.plane_min_points))
            out.push_back(AxisPlane(local, piece, axis, sign, extent_trim));
        group.swap(rest);
      }
    }
  return out;
}

}  // namespace scan2bim::pipeline::internal
