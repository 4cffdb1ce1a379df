#include "scan2bim/stages/preprocess.h"

#include <algorithm>
#include <cmath>

#include "internal/point_ops.h"
#include "internal/surface_noise.h"
#include "internal/two_faced_normals.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/log.h"
#include "scan2bim/core/math.h"
#include "scan2bim/core/options.h"

namespace scan2bim {

void PreprocessOptions::Check() const {
  CheckOptionRanges("preprocess", *this);  // the viewpoint options too
}

namespace {

// The most surface noise (SurfaceNoiseM) at which virtual lines of sight
// stop at thin layers (2.5 cm, in viewpoints.cc): the quick IFC bench's TLS
// scans measure 1.9-2.2 mm, its Kinect sweeps 4.0-8.8 mm.
constexpr double kThinLayerMaxNoiseM = 0.003;

constexpr uint64_t kNoKey = ~uint64_t(0);  // keys use 63 bits
// A 64-bit finaliser (splitmix64): neighbouring voxels' keys differ in few bits.
inline uint64_t Mix(uint64_t x) {
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Input points per parallel block of the voxel grid (32 bytes of scratch each,
// 2 MB: the voxel grid is the peak of memory on small clouds).
constexpr size_t kVoxelBlock = size_t(1) << 16;
// Hash slots are looked up this many points ahead (their cache line fetched).
constexpr size_t kPrefetchAhead = 16;

// Voxel centroids with the map from every input point to its voxel. CGAL's
// grid_simplify_point_set keeps one input point per cell but no such map,
// which the per-point labels of the output need.
void VoxelGrid(const PointCloud& in, const Frame& frame, double voxel, WorkingCloud* out) {
  struct Cell {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int count = 0;
  };
  // Open addressing (linear probing, at most half full): std::unordered_map's
  // node per voxel made this loop a second of the preprocess stage.
  size_t slots = 1024;
  while (slots < in.size() / 2) slots *= 2;
  std::vector<uint64_t> slot_key(slots, kNoKey);
  std::vector<int32_t> slot_cell(slots);
  std::vector<Cell> cells;
  auto find_or_add = [&](uint64_t key) -> std::pair<int32_t, bool> {
    for (size_t h = Mix(key) & (slots - 1);; h = (h + 1) & (slots - 1)) {
      if (slot_key[h] == key) return {slot_cell[h], false};
      if (slot_key[h] != kNoKey) continue;
      slot_key[h] = key;
      slot_cell[h] = static_cast<int32_t>(cells.size());
      return {slot_cell[h], true};
    }
  };
  auto grow = [&] {
    std::vector<uint64_t> prev_key(slots * 2, kNoKey);
    std::vector<int32_t> prev_cell(slots * 2);
    prev_key.swap(slot_key);  // slot_* are now the doubled, empty table
    prev_cell.swap(slot_cell);
    slots *= 2;
    for (size_t h = 0; h < prev_key.size(); ++h) {
      if (prev_key[h] == kNoKey) continue;
      size_t g = Mix(prev_key[h]) & (slots - 1);
      while (slot_key[g] != kNoKey) g = (g + 1) & (slots - 1);
      slot_key[g] = prev_key[h];
      slot_cell[g] = prev_cell[h];
    }
  };
  out->of_input.resize(in.size());
  const double inv = 1.0 / voxel;
  Progress progress("preprocess: voxel grid", in.size());
  // Positions and keys on all cores, a block at a time (bounded scratch);
  // the cells in input order on one, the table slots prefetched ahead.
  std::vector<Eigen::Vector3d> pos(std::min(in.size(), kVoxelBlock));
  std::vector<uint64_t> keys(pos.size());
  for (size_t b0 = 0; b0 < in.size(); b0 += kVoxelBlock) {
    const size_t nb = std::min(kVoxelBlock, in.size() - b0);
    stages::internal::ParallelFor(nb, [&](size_t b, size_t e) {
      for (size_t m = b; m < e; ++m) {
        pos[m] = frame.ToWorking(in.points[b0 + m].cast<double>() + in.offset);
        // 21 bits per axis: +-20 km at 2 cm, far beyond one building.
        auto key_of = [&](double x) {
          return static_cast<uint64_t>(std::floor(x * inv) + (1 << 20)) & 0x1FFFFF;
        };
        keys[m] = key_of(pos[m].x()) | (key_of(pos[m].y()) << 21) | (key_of(pos[m].z()) << 42);
      }
    });
    for (size_t m = 0; m < nb; ++m) {
      const size_t i = b0 + m;
      if ((i & 0xFFFFF) == 0) progress.Update(i);
      if (m + kPrefetchAhead < nb)
        __builtin_prefetch(&slot_key[Mix(keys[m + kPrefetchAhead]) & (slots - 1)]);
      if (2 * (cells.size() + 1) > slots) grow();
      const auto [cell, inserted] = find_or_add(keys[m]);
      if (inserted) {
        cells.emplace_back();
        const Eigen::Vector3f* o = in.OriginOf(i);
        int32_t oi = o ? (in.origin_index.empty() ? 0 : in.origin_index[i]) : -1;
        out->origin_index.push_back(oi);
      }
      Cell& c = cells[cell];
      c.sum += pos[m];
      ++c.count;
      out->of_input[i] = cell;
    }
  }
  out->points.resize(cells.size());
  for (size_t k = 0; k < cells.size(); ++k)
    out->points[k] = (cells[k].sum / cells[k].count).cast<float>();
}

// Statistical outlier removal on the voxel centroids (paper 000 §3.1): the
// points whose mean distance to their k nearest lies above mean + ratio sigma
// (that limit in *limit_m).
std::vector<uint8_t> Inliers(const stages::internal::NeighbourTable& table, int k, double std_ratio,
                             double* limit_m) {
  const std::vector<float> mean = table.MeanDistance(k);
  double s = 0, ss = 0;
  for (float m : mean) {
    s += m;
    ss += double(m) * m;
  }
  double n = static_cast<double>(mean.size());
  double mu = s / n, sigma = std::sqrt(std::max(0.0, ss / n - mu * mu));
  double limit = mu + std_ratio * sigma;
  *limit_m = limit;
  std::vector<uint8_t> keep(mean.size());
  for (size_t i = 0; i < mean.size(); ++i) keep[i] = mean[i] <= limit;
  return keep;
}

// Drops the points without keep[i] (their input points map to none; those
// with a kept voxel near[i] >= 0 get it in near_of_removed).
void Compact(const std::vector<uint8_t>& keep, const std::vector<int32_t>& near,
             WorkingCloud* cloud) {
  std::vector<int32_t> remap(cloud->size(), -1);
  size_t kept = 0;
  for (size_t i = 0; i < cloud->size(); ++i) {
    if (!keep[i]) continue;
    remap[i] = static_cast<int32_t>(kept);
    cloud->points[kept] = cloud->points[i];
    cloud->origin_index[kept] = cloud->origin_index[i];
    ++kept;
  }
  LogVerbose("preprocess: removed " + std::to_string(cloud->size() - kept) + " outliers");
  cloud->points.resize(kept);
  cloud->origin_index.resize(kept);
  if (kept < keep.size()) cloud->near_of_removed.assign(cloud->of_input.size(), -1);
  for (size_t i = 0; i < cloud->of_input.size(); ++i) {
    int32_t& v = cloud->of_input[i];
    if (v < 0) continue;
    if (!keep[v] && near[v] >= 0) cloud->near_of_removed[i] = remap[near[v]];
    v = remap[v];
  }
}

// Outlier removal and PCA normals on one kd-tree and one query per point.
void OutliersAndNormals(const PreprocessOptions& o, const std::string& path, WorkingCloud* out) {
  const int k = o.outlier_k;
  const bool remove = k > 0 && out->size() > static_cast<size_t>(k) + 1;
  std::vector<uint8_t> keep;
  std::vector<int32_t> near;
  std::vector<Eigen::Vector3f> normals;
  std::vector<float> curvature;
  std::vector<uint32_t> offsets;
  std::vector<int32_t> neighbors;
  {
    stages::internal::NeighbourTable table(out->points, std::max(remove ? k + 1 : 0, o.normal_k));
    double limit_m = 0;
    if (remove) keep = Inliers(table, k, o.outlier_std_ratio, &limit_m);
    const size_t kept = remove ? size_t(std::count(keep.begin(), keep.end(), 1)) : out->size();
    if (kept < 3)
      throw Error("preprocess", path,
                  std::to_string(kept) + " voxels of " + std::to_string(o.voxel_size_m) +
                      " m left after the voxel grid and outlier removal, at least 3 needed (is "
                      "the cloud smaller than a few voxels, or in other units than detected?)");
    // A dropped voxel that reaches a kept one through neighbours each nearer
    // than the limit lies on a surface sampled sparsely (far from a depth
    // camera, at grazing angles) rather than in mid-air: its points take
    // that surface's label later (the planes and normals stay without it).
    if (remove) near = table.KeptReached(keep, limit_m);
    table.PcaNormals(keep, o.normal_k, &normals, &curvature, &offsets, &neighbors);
  }
  if (remove) Compact(keep, near, out);
  out->normals = std::move(normals);
  out->curvature = std::move(curvature);
  out->neighbor_offsets = std::move(offsets);
  out->neighbors = std::move(neighbors);
}

// Normals towards the sensor (real or virtual) that saw each point; points
// no sensor saw take the orientation of their oriented neighbours, spreading
// breadth-first over the normals' neighbourhood graph.
void OrientTowardsOrigins(WorkingCloud* cloud) {
  const size_t n = cloud->size();
  std::vector<uint8_t> done(n, 0);
  std::vector<int32_t> queue;
  for (size_t i = 0; i < n; ++i) {
    const int32_t o = cloud->origin_index[i];
    if (o < 0) continue;
    if (cloud->normals[i].dot(cloud->sensor_origins[o] - cloud->points[i]) < 0)
      cloud->normals[i] *= -1.f;
    done[i] = 1;
    queue.push_back(int32_t(i));
  }
  if (cloud->neighbor_offsets.size() != n + 1) return;
  for (size_t q = 0; q < queue.size(); ++q) {
    const int32_t i = queue[q];
    for (uint32_t k = cloud->neighbor_offsets[i]; k < cloud->neighbor_offsets[i + 1]; ++k) {
      const int32_t j = cloud->neighbors[k];
      if (j < 0 || done[j]) continue;
      if (cloud->normals[j].dot(cloud->normals[i]) < 0) cloud->normals[j] *= -1.f;
      done[j] = 1;
      queue.push_back(j);
    }
  }
}

}  // namespace

WorkingCloud Preprocess(const PointCloud& cloud, const Frame& frame,
                        const PreprocessOptions& options) {
  options.Check();
  WorkingCloud out;
  out.voxel_size_m = options.voxel_size_m;
  out.depth_camera = cloud.organized();
  for (const auto& o : cloud.sensor_origins)
    out.sensor_origins.push_back(frame.ToWorking(o.cast<double>() + cloud.offset).cast<float>());
  VoxelGrid(cloud, frame, options.voxel_size_m, &out);
  OutliersAndNormals(options, cloud.source_path, &out);

  const bool any_origin = std::any_of(out.origin_index.begin(), out.origin_index.end(),
                                      [](int32_t o) { return o >= 0; });
  // Without origins, thin walls are told by geometry (lines of sight that
  // stop at thin layers, two-faced normals split by sheets) only where the
  // scan's noise is well under the layer gap: laser scans, not depth-camera
  // sweeps saved as bare points, whose walls their noise cuts into layers
  // (the example's Kinect wall IoU 0.94 -> 0.88 with either).
  bool thin_layers = false;
  if (!any_origin && options.viewpoints.virtual_viewpoints) {
    const double noise = stages::internal::SurfaceNoiseM(out);
    thin_layers = !out.depth_camera && noise <= kThinLayerMaxNoiseM;
    LogVerbose("preprocess: surface noise " + std::to_string(noise * 1000) + " mm, thin layers " +
               (thin_layers ? "on" : "off"));
    Viewpoints vp = PlaceViewpoints(out.points, out.normals, options.viewpoints, thin_layers);
    if (!vp.positions.empty()) {
      out.sensor_origins = std::move(vp.positions);
      out.origin_index = std::move(vp.of_point);
      out.view_offsets = std::move(vp.view_offsets);
      out.views = std::move(vp.views);
      out.virtual_origins = true;
    }
  }
  if (any_origin || out.virtual_origins) {
    stages::internal::RefitTwoFacedNormals(options, out.virtual_origins && thin_layers, &out);
    OrientTowardsOrigins(&out);
  } else if (!stages::internal::OrientNormalsMst(out.points, options.normal_k, &out.normals)) {
    LogVerbose("preprocess: some normals could not be oriented consistently");
  }
  return out;
}

}  // namespace scan2bim
