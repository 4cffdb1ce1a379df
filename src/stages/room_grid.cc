// Sparse voxel grid and 3D morphology of the rooms stage (paper 002 §3.3-3.5).
#include <algorithm>
#include <cmath>

#include "internal/parallel_for.h"
#include "internal/rooms_grid.h"

namespace scan2bim::stages::internal::rooms {

VoxelGrid::Block* VoxelGrid::FindBlock(int bi, int bj, int bk) {
  const Key bk_key = Pack(bi, bj, bk);
  CacheSlot& slot = cache_[CacheSlotOf(bi, bj, bk)];
  if (slot.key != bk_key) {
    auto it = index_.find(bk_key);
    slot.key = bk_key;
    slot.block = it == index_.end() ? nullptr : blocks_[it->second].get();
  }
  return slot.block;
}

Voxel* VoxelGrid::Find(int i, int j, int k) {
  Block* b = FindBlock(i >> 3, j >> 3, k >> 3);
  return b ? &(*b)[Local(i, j, k)] : nullptr;
}

Voxel* VoxelGrid::Find(int i, int j, int k, Cursor* c) {
  const int bi = i >> 3, bj = j >> 3, bk = k >> 3;
  const Key bk_key = Pack(bi, bj, bk);
  const int s = (bi & 1) + 2 * (bj & 1) + 4 * (bk & 1);
  if (c->key[s] != bk_key) {  // an absent block is remembered too
    auto it = index_.find(bk_key);
    c->key[s] = bk_key;
    c->block[s] = it == index_.end() ? nullptr : blocks_[it->second].get();
  }
  return c->block[s] ? &(*static_cast<Block*>(c->block[s]))[Local(i, j, k)] : nullptr;
}

Voxel& VoxelGrid::At(int i, int j, int k) {
  Block* b = FindBlock(i >> 3, j >> 3, k >> 3);
  if (!b) {
    const Key bk = Pack(i >> 3, j >> 3, k >> 3);
    index_.emplace(bk, int32_t(blocks_.size()));
    blocks_.push_back(std::make_unique<Block>());
    b = blocks_.back().get();
    cache_[CacheSlotOf(i >> 3, j >> 3, k >> 3)].block = b;  // FindBlock left its key there
  }
  return (*b)[Local(i, j, k)];
}

std::vector<std::array<int, 3>> Neighbourhood(int connectivity) {
  std::vector<std::array<int, 3>> n;
  for (int dk = -1; dk <= 1; ++dk)
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        int nonzero = (di != 0) + (dj != 0) + (dk != 0);
        if (nonzero == 0) continue;
        if (connectivity == 6 && nonzero > 1) continue;
        if (connectivity == 18 && nonzero > 2) continue;
        n.push_back({di, dj, dk});
      }
  return n;
}

void Erode(VoxelGrid* g, const std::vector<Key>& voxels, uint8_t in, uint8_t out, int r) {
  const uint8_t src[3] = {in, kTemp1, kTemp2};
  const uint8_t dst[3] = {kTemp1, kTemp2, out};
  for (int axis = 0; axis < 3; ++axis) {
    for (Key key : voxels) {
      int c[3];
      Unpack(key, &c[0], &c[1], &c[2]);
      Voxel* v = g->Find(c[0], c[1], c[2]);
      if (!(v->mask & src[axis])) continue;
      bool keep = true;
      for (int d = -r; d <= r && keep; ++d) {
        if (d == 0) continue;
        int n[3] = {c[0], c[1], c[2]};
        n[axis] += d;
        const Voxel* w = g->Find(n[0], n[1], n[2]);
        keep = w && (w->mask & src[axis]);
      }
      if (keep) g->Find(c[0], c[1], c[2])->mask |= dst[axis];
    }
  }
  for (Key key : voxels) {
    int i, j, k;
    Unpack(key, &i, &j, &k);
    g->Find(i, j, k)->mask &= uint8_t(~(kTemp1 | kTemp2));
  }
}

int LabelComponents(VoxelGrid* g, const std::vector<Key>& voxels, uint8_t bit, int connectivity,
                    int first_label) {
  const auto nb = Neighbourhood(connectivity);
  int label = first_label;
  std::vector<Key> stack;
  for (Key seed : voxels) {
    int i, j, k;
    Unpack(seed, &i, &j, &k);
    Voxel* v = g->Find(i, j, k);
    if (!(v->mask & bit) || v->label >= 0) continue;
    v->label = label;
    stack.assign(1, seed);
    while (!stack.empty()) {
      Key key = stack.back();
      stack.pop_back();
      Unpack(key, &i, &j, &k);
      for (const auto& d : nb) {
        Voxel* w = g->Find(i + d[0], j + d[1], k + d[2]);
        if (!w || !(w->mask & bit) || w->label >= 0) continue;
        w->label = label;
        stack.push_back(Pack(i + d[0], j + d[1], k + d[2]));
      }
    }
    ++label;
  }
  return label;
}

void Grow(VoxelGrid* g, const std::vector<Key>& voxels, uint8_t allowed, int connectivity,
          int steps, uint8_t forbidden) {
  const auto nb = Neighbourhood(connectivity);
  std::vector<Key> front, next;
  for (Key key : voxels) {
    int i, j, k;
    Unpack(key, &i, &j, &k);
    if (g->Find(i, j, k)->label >= 0) front.push_back(key);
  }
  // Inside a block the neighbours are at fixed offsets: no lookup.
  std::vector<int> offset;
  for (const auto& d : nb) offset.push_back(VoxelGrid::NeighbourOffset(d[0], d[1], d[2]));
  for (int step = 0; !front.empty() && (steps < 0 || step < steps); ++step) {
    next.clear();
    for (Key key : front) {
      int i, j, k;
      Unpack(key, &i, &j, &k);
      Voxel* self = g->Find(i, j, k);
      const int label = self->label;
      const bool interior = VoxelGrid::InBlockInterior(i, j, k);
      for (size_t m = 0; m < nb.size(); ++m) {
        const auto& d = nb[m];
        Voxel* w = interior ? self + offset[m] : g->Find(i + d[0], j + d[1], k + d[2]);
        if (!w || !(w->mask & allowed) || (w->mask & forbidden) || w->label >= 0) continue;
        w->label = label;
        next.push_back(Pack(i + d[0], j + d[1], k + d[2]));
      }
    }
    front.swap(next);
  }
}

// VoteLabel with the caller's cursor (from several threads) or the grid's cache.
static int Vote(const VoxelGrid& g, int i, int j, int k, VoxelGrid::Cursor* c) {
  int best = -1, best_n = 0;
  int labels[26], counts[26], n = 0;
  for (int dk = -1; dk <= 1; ++dk)
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        const Voxel* w = c ? g.Find(i + di, j + dj, k + dk, c) : g.Find(i + di, j + dj, k + dk);
        if (!w || w->state != kEmpty || w->label < 0) continue;
        int s = 0;
        while (s < n && labels[s] != w->label) ++s;
        if (s == n) {
          labels[n] = w->label;
          counts[n++] = 0;
        }
        ++counts[s];
      }
  for (int s = 0; s < n; ++s)
    if (counts[s] > best_n || (counts[s] == best_n && labels[s] < best)) {
      best = labels[s];
      best_n = counts[s];
    }
  return best;
}

int VoteLabel(const VoxelGrid& g, int i, int j, int k) { return Vote(g, i, j, k, nullptr); }

// With virtual viewpoints, a normal is overruled only when the room on its
// other side fills at least this much more of the probe (metres): a wall
// between two rooms costs the far side its thickness, but the near side may
// lose the point's own voxel, and the core of a wall whose far face no ray
// reached reads as the far room's space.
constexpr double kOverruleNormalM = 0.15;

// What a probe from a point finds along one direction.
struct ProbeHit {
  int label = -1;  // first labelled voxel's; -2: left the building first; -1: nothing
  int steps = 0;   // half-voxel steps within the probe in voxels of that label
};

// Along the ray p + t dir, t in (0, probe]: the first labelled voxel's label
// and how much of the probe lies in that label's voxels (lookups through the
// caller's cursor).
static ProbeHit Probe(const VoxelGrid& g, const Eigen::Vector3d& p, const Eigen::Vector3d& dir,
                      double v, double probe_m, VoxelGrid::Cursor* c) {
  ProbeHit hit;
  for (double t = 0.5 * v; t <= probe_m + 1e-9; t += 0.5 * v) {
    Eigen::Vector3d q = p + t * dir;
    const Voxel* w = g.Find(int(std::floor(q.x() / v)), int(std::floor(q.y() / v)),
                            int(std::floor(q.z() / v)), c);
    if (!w || w->state == kOutside) {
      if (hit.label < 0) hit.label = -2;
      return hit;
    }
    if (w->state != kEmpty || w->label < 0) continue;
    if (hit.label < 0) hit.label = w->label;
    hit.steps += w->label == hit.label;
  }
  return hit;
}

// Room label of every working point: of the room on the side of the surface
// it lies on, probed along its normal, then against it. Normals turned to
// virtual viewpoints may point the wrong way (a viewpoint that saw a wall
// through its unscanned far face): then the other side wins when its room
// fills kOverruleNormalM more of the probe. Normals turned to measured
// origins point to the side seen. Else the vote of the voxel's neighbours.
std::vector<int32_t> LabelPoints(const WorkingCloud& cloud, const VoxelGrid& g, double v,
                                 double probe_m, std::vector<char>* by_probe) {
  std::vector<int32_t> out(cloud.size(), -1);
  by_probe->assign(cloud.size(), 0);
  const bool virtual_views = !cloud.view_offsets.empty();
  const int overrule_steps = int(std::lround(kOverruleNormalM / (0.5 * v)));
  // Points are independent and the grid is only read: on all cores.
  ParallelFor(cloud.size(), [&](size_t b, size_t e) {
    VoxelGrid::Cursor cursor;
    for (size_t i = b; i < e; ++i) {
      Eigen::Vector3d p = cloud.points[i].cast<double>();
      int l = -1;
      if (!cloud.normals.empty()) {
        Eigen::Vector3d n = cloud.normals[i].cast<double>();
        const ProbeHit ahead = Probe(g, p, n, v, probe_m, &cursor),
                       behind = Probe(g, p, -n, v, probe_m, &cursor);
        const bool weigh = virtual_views && behind.label >= 0;
        l = ahead.label >= 0 && (!weigh || ahead.steps + overrule_steps > behind.steps)
                ? ahead.label
                : behind.label;
      }
      (*by_probe)[i] = l >= 0;
      if (l < 0)
        l = Vote(g, int(std::floor(p.x() / v)), int(std::floor(p.y() / v)),
                 int(std::floor(p.z() / v)), &cursor);
      out[i] = l;
    }
  });
  return out;
}

}  // namespace scan2bim::stages::internal::rooms
