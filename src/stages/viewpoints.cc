// Virtual viewpoints in the empty space of a cloud without sensor origins.
//
// A laser scanner or depth camera stood in the free space of a room and saw
// its surfaces along free lines of sight. Without the real stations we
// recover stand-ins: candidates are lattice cells in free vertical runs
// between two surfaces (inside a storey, not outdoors) with a free cube
// around them; the most open candidates are taken first, each one kept only
// when it sees a share of a point sample that no earlier viewpoint saw, and
// candidates already in view of a kept one are skipped. Every point then
// takes the nearest viewpoint with a free line of sight.
#include "scan2bim/stages/viewpoints.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "internal/parallel_for.h"
#include "internal/voxel_occupancy.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/log.h"
#include "scan2bim/core/options.h"

namespace scan2bim {

void ViewpointOptions::Check() const { CheckOptionRanges("preprocess", *this); }

namespace {

using stages::internal::VoxelOccupancy;

// Nearest viewpoints tried per point before it counts as unseen: the nearest
// few are in its room or the next; farther ones see it only by chance.
constexpr int kTriedPerPoint = 6;
// A farther view replaces a nearer one as primary only when this much more frontal (|cos|).
constexpr float kFrontalMargin = 0.1f;
// A sample point counts as covered by a viewpoint only when seen at least
// this frontally (|cos| to its normal, 84 deg): a floor seen grazing from
// across a hall still wants a viewpoint of its own.
constexpr float kMinCoverCos = 0.1f;
// Candidates in a viewpoint's line of sight and this close are its own open
// space; farther ones (across a hall) are still tried.
constexpr double kCoverRangeM = 8.0;
// Layers of an occupancy cell seen apart in AssignPoints: half the thinnest
// partition (5-6 cm), over one surface's noise.
constexpr float kLayerStepM = 0.03f;
// Openness score window: free cells within this many metres in plan.
constexpr double kOpennessRadiusM = 1.0;

struct Candidate {
  std::array<int, 3> cell;
  int score = 0;  // free cells around it in plan: room centres first
};

// The lowest floor of the scan: the lowest layer holding at least this share
// of the fullest layer's occupied cells (floors and ceilings are the peaks).
constexpr double kFloorLayerShare = 0.1;

// Index of the lowest floor layer of the grid. Below it lies only what was
// seen through openings (a stairwell landing, the ground outside): a viewpoint
// there would see the floors above from beneath, where the unscanned slab
// leaves no occupied cell to stop the ray.
int LowestFloorLayer(const VoxelOccupancy& g) {
  std::vector<size_t> count(g.n[2], 0);
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) count[k] += g.Occupied(i, j, k);
  const size_t peak = *std::max_element(count.begin(), count.end());
  for (int k = 0; k < g.n[2]; ++k)
    if (count[k] >= kFloorLayerShare * double(peak)) return k;
  return 0;
}

// Lattice cells in free vertical runs (a surface below and above, at least
// min_free_height apart) whose free cube is clear: one per run, mid-height,
// above the lowest floor when any candidate is.
std::vector<Candidate> FindCandidates(const VoxelOccupancy& g, const std::vector<uint8_t>& near,
                                      const ViewpointOptions& o) {
  const int step = std::max(1, int(std::lround(o.viewpoint_spacing_m / g.voxel)));
  const int min_run = std::max(1, int(std::ceil(o.viewpoint_min_free_height_m / g.voxel)));
  const int lowest_floor = g.n[2] > 0 ? LowestFloorLayer(g) : 0;
  std::vector<Candidate> out;
  for (int j = step / 2; j < g.n[1]; j += step)
    for (int i = step / 2; i < g.n[0]; i += step) {
      int below = -1;
      for (int k = 0; k < g.n[2]; ++k) {
        if (!g.Occupied(i, j, k)) continue;
        if (below >= 0 && k - below - 1 >= min_run) {
          // Mid-height first, then up to two cells either way (a lamp, a shelf).
          const int mid = (below + k) / 2;
          for (int dk : {0, 1, -1, 2, -2}) {
            const int kk = mid + dk;
            if (kk <= below || kk >= k || near[g.Index(i, j, kk)]) continue;
            out.push_back({{i, j, kk}, 0});
            break;
          }
        }
        below = k;
      }
    }
  if (std::any_of(out.begin(), out.end(),
                  [&](const Candidate& c) { return c.cell[2] > lowest_floor; }))
    out.erase(std::remove_if(out.begin(), out.end(),
                             [&](const Candidate& c) { return c.cell[2] <= lowest_floor; }),
              out.end());
  const int r = std::max(1, int(std::lround(kOpennessRadiusM / g.voxel)));
  stages::internal::ParallelFor(out.size(), [&](size_t b, size_t e) {
    for (size_t c = b; c < e; ++c) {
      const auto& x = out[c].cell;
      int free = 0;
      for (int dj = -r; dj <= r; ++dj)
        for (int di = -r; di <= r; ++di) {
          const int i = x[0] + di, j = x[1] + dj;
          if (i >= 0 && j >= 0 && i < g.n[0] && j < g.n[1] && !near[g.Index(i, j, x[2])]) ++free;
        }
      out[c].score = free;
    }
  });
  std::stable_sort(out.begin(), out.end(),
                   [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  return out;
}

// How far before a point its own surface may block the ray: a grazing ray
// runs through the surface's cells for a while before it reaches the point.
float EndSkip(const Eigen::Vector3f& dir_unit, const Eigen::Vector3f& normal, float voxel) {
  const float c = std::max(0.12f, std::abs(dir_unit.dot(normal)));
  return std::min(1.5f * voxel / c, 12.5f * voxel);
}

// Greedy choice among the candidates (see the file comment).
std::vector<Eigen::Vector3f> ChooseViewpoints(const VoxelOccupancy& g,
                                              const std::vector<Candidate>& cands,
                                              const std::vector<Eigen::Vector3f>& points,
                                              const std::vector<Eigen::Vector3f>& normals,
                                              const ViewpointOptions& o) {
  std::vector<size_t> sample;
  const size_t stride = std::max<size_t>(1, points.size() / size_t(o.viewpoint_sample_points));
  for (size_t i = 0; i < points.size(); i += stride) sample.push_back(i);
  std::vector<uint8_t> seen(sample.size(), 0), covered(cands.size(), 0);
  const size_t min_gain = std::max<size_t>(20, size_t(o.viewpoint_min_gain * sample.size()));
  const float range2 = float(o.viewpoint_max_range_m * o.viewpoint_max_range_m);
  const float cover_m = float(std::min(o.viewpoint_max_range_m, kCoverRangeM));
  const float cover2 = cover_m * cover_m;
  std::vector<Eigen::Vector3f> chosen;
  std::vector<uint8_t> sees(sample.size());
  for (size_t c = 0; c < cands.size() && int(chosen.size()) < o.viewpoint_max_count; ++c) {
    if (covered[c]) continue;
    const Eigen::Vector3f v = g.Center(cands[c].cell);
    stages::internal::ParallelFor(sample.size(), [&](size_t b, size_t e) {
      for (size_t s = b; s < e; ++s) {
        const Eigen::Vector3f& p = points[sample[s]];
        const Eigen::Vector3f d = p - v;
        const float len2 = d.squaredNorm();
        const Eigen::Vector3f dir = d / std::sqrt(len2);
        sees[s] =
            !seen[s] && len2 < range2 && std::abs(dir.dot(normals[sample[s]])) >= kMinCoverCos &&
            g.LineOfSight(v, p, EndSkip(dir, normals[sample[s]], g.voxel), normals[sample[s]]);
      }
    });
    const size_t gain = std::count(sees.begin(), sees.end(), 1);
    covered[c] = 1;
    if (gain < min_gain) continue;
    for (size_t s = 0; s < sample.size(); ++s) seen[s] |= sees[s];
    chosen.push_back(v);
    // Candidates this viewpoint sees nearby are in its open space: not tried again.
    stages::internal::ParallelFor(cands.size(), [&](size_t b, size_t e) {
      for (size_t k = b; k < e; ++k)
        if (!covered[k] && (g.Center(cands[k].cell) - v).squaredNorm() < cover2 &&
            g.LineOfSight(v, g.Center(cands[k].cell), 0.f))
          covered[k] = 1;
    });
  }
  return chosen;
}

// Splits each run of one cell in `order` (starting at `first`, ended by n)
// into 3 cm layers along its first point's normal, ordered by layer: the two
// faces of a partition thinner than a cell get their own views.
void SplitRunsByLayer(const std::vector<Eigen::Vector3f>& points,
                      const std::vector<Eigen::Vector3f>& normals, const std::vector<size_t>& cell,
                      std::vector<uint32_t>* order_io, std::vector<size_t>* first_io) {
  std::vector<uint32_t>& order = *order_io;
  std::vector<size_t>& first = *first_io;
  const size_t n = order.size();
  std::vector<int32_t> layer(n, 0);
  stages::internal::ParallelFor(first.size() - 1, [&](size_t b, size_t e) {
    for (size_t r = b; r < e; ++r) {
      const uint32_t i0 = order[first[r]];
      for (size_t q = first[r]; q < first[r + 1]; ++q) {
        const uint32_t i = order[q];
        layer[i] = int32_t(std::lround(normals[i0].dot(points[i] - points[i0]) / kLayerStepM));
      }
      std::sort(order.begin() + first[r], order.begin() + first[r + 1],
                [&](uint32_t a, uint32_t c) {
                  return layer[a] < layer[c] || (layer[a] == layer[c] && a < c);
                });
    }
  });
  first.clear();  // runs of one cell and layer
  for (size_t r = 0; r < n; ++r)
    if (r == 0 || cell[order[r]] != cell[order[r - 1]] || layer[order[r]] != layer[order[r - 1]])
      first.push_back(r);
  first.push_back(n);
}

// Every viewpoint among the nearest few that sees each point. Points in one
// occupancy cell and one layer of it share the answer of their first point:
// their lines of sight differ by less than a cell, but the two faces of a
// partition thinner than a cell are seen from opposite sides.
void AssignPoints(const VoxelOccupancy& g, const std::vector<Eigen::Vector3f>& points,
                  const std::vector<Eigen::Vector3f>& normals, const ViewpointOptions& o,
                  bool thin_layers, Viewpoints* vp) {
  const size_t n = points.size();
  std::vector<size_t> cell(n);
  stages::internal::ParallelFor(n, [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) cell[i] = g.CellOf(points[i]);
  });
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  // By cell, then index: the order of a stable sort by cell.
  stages::internal::ParallelSort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    return cell[a] < cell[b] || (cell[a] == cell[b] && a < b);
  });
  std::vector<size_t> first;  // runs of one cell in `order`
  for (size_t r = 0; r < n; ++r)
    if (r == 0 || cell[order[r]] != cell[order[r - 1]]) first.push_back(r);
  first.push_back(n);
  if (thin_layers) SplitRunsByLayer(points, normals, cell, &order, &first);
  const size_t runs = first.size() - 1;
  std::vector<uint8_t> mask(runs, 0);  // bit t: the t-th nearest viewpoint sees the run
  std::vector<std::array<int16_t, kTriedPerPoint>> nearest(runs);
  const float range2 = float(o.viewpoint_max_range_m * o.viewpoint_max_range_m);
  const int m = int(vp->positions.size());
  stages::internal::ParallelFor(runs, [&](size_t b, size_t e) {
    std::vector<std::pair<float, int>> by_dist(m);
    for (size_t r = b; r < e; ++r) {
      const uint32_t i = order[first[r]];
      for (int k = 0; k < m; ++k) by_dist[k] = {(vp->positions[k] - points[i]).squaredNorm(), k};
      const int tried = std::min(m, kTriedPerPoint);
      std::partial_sort(by_dist.begin(), by_dist.begin() + tried, by_dist.end());
      nearest[r].fill(-1);
      uint8_t clear = 0, past_layer = 0;
      for (int t = 0; t < tried && by_dist[t].first < range2; ++t) {
        const Eigen::Vector3f& v = vp->positions[by_dist[t].second];
        nearest[r][t] = int16_t(by_dist[t].second);
        const float skip = EndSkip((points[i] - v).normalized(), normals[i], g.voxel);
        if (!g.LineOfSight(v, points[i], skip, normals[i])) continue;
        if (g.LineOfSight(v, points[i], skip, normals[i], true))
          clear |= uint8_t(1u << t);
        else
          past_layer |= uint8_t(1u << t);
      }
      // Views past a thin layer count only when no view is clear: a point
      // behind an open leaf was seen somehow, one on a partition's far face
      // from the other side.
      mask[r] = clear ? clear : past_layer;
    }
  });
  std::vector<uint8_t> count(n, 0);
  std::vector<uint32_t> run_of(n);
  for (size_t r = 0; r < runs; ++r)
    for (size_t q = first[r]; q < first[r + 1]; ++q) run_of[order[q]] = uint32_t(r);
  vp->of_point.assign(n, -1);
  vp->view_offsets.assign(n + 1, 0);
  for (size_t i = 0; i < n; ++i)
    vp->view_offsets[i + 1] = vp->view_offsets[i] + uint32_t(__builtin_popcount(mask[run_of[i]]));
  vp->views.resize(vp->view_offsets[n]);
  // The primary view is the most frontal one: a grazing line of sight, or
  // one past a surface thinner than a cell (a door leaf), is the likelier false one.
  std::vector<int8_t> primary(runs, -1);
  for (size_t r = 0; r < runs; ++r) {
    const uint32_t i = order[first[r]];
    float best = -1;
    for (int t = 0; t < kTriedPerPoint; ++t) {
      if (!(mask[r] >> t & 1u)) continue;
      const float c =
          std::abs(normals[i].dot((vp->positions[nearest[r][t]] - points[i]).normalized()));
      if (c > best + kFrontalMargin) best = c, primary[r] = int8_t(t);
    }
  }
  for (size_t i = 0; i < n; ++i) {
    const uint32_t r = run_of[i];
    uint32_t w = vp->view_offsets[i];
    if (primary[r] < 0) continue;
    vp->views[w++] = nearest[r][primary[r]];
    for (int t = 0; t < kTriedPerPoint; ++t)
      if ((mask[r] >> t & 1u) && t != primary[r]) vp->views[w++] = nearest[r][t];
    vp->of_point[i] = vp->views[vp->view_offsets[i]];
  }
  vp->unseen = size_t(std::count(vp->of_point.begin(), vp->of_point.end(), -1));
}

}  // namespace

Viewpoints PlaceViewpoints(const std::vector<Eigen::Vector3f>& points,
                           const std::vector<Eigen::Vector3f>& normals,
                           const ViewpointOptions& options, bool thin_layers) {
  options.Check();
  Viewpoints vp;
  if (points.empty()) return vp;
  Timer timer;
  VoxelOccupancy grid(points, options.viewpoint_voxel_m, thin_layers ? &normals : nullptr);
  const int r = int(std::ceil(options.viewpoint_clearance_m / grid.voxel));
  const std::vector<uint8_t> near = grid.Dilated(r);
  const std::vector<Candidate> cands = FindCandidates(grid, near, options);
  const double t_candidates = timer.Seconds();
  vp.positions = ChooseViewpoints(grid, cands, points, normals, options);
  const double t_choose = timer.Seconds();
  AssignPoints(grid, points, normals, options, thin_layers, &vp);
  LogVerbose("preprocess: viewpoints: grid + candidates " + std::to_string(t_candidates) +
             " s, choice " + std::to_string(t_choose - t_candidates) + " s, lines of sight " +
             std::to_string(timer.Seconds() - t_choose) + " s");
  LogVerbose("preprocess: " + std::to_string(vp.positions.size()) + " virtual viewpoints from " +
             std::to_string(cands.size()) + " candidates (grid " + std::to_string(grid.voxel) +
             " m); " + std::to_string(vp.unseen) + " of " + std::to_string(points.size()) +
             " points seen from none");
  return vp;
}

}  // namespace scan2bim
