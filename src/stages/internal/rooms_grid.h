// Sparse voxel grid of the rooms stage: 8^3 blocks in a hash map, so memory
// follows the scanned extent, and the 3D morphology on it (paper 002).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "scan2bim/stages/working_cloud.h"

namespace scan2bim::stages::internal::rooms {

using Key = int64_t;
constexpr int kKeyBits = 21;
constexpr int kKeyBias = 1 << (kKeyBits - 1);
constexpr Key kKeyMask = (Key(1) << kKeyBits) - 1;

inline Key Pack(int i, int j, int k) {
  return (Key(k + kKeyBias) << (2 * kKeyBits)) | (Key(j + kKeyBias) << kKeyBits) |
         Key(i + kKeyBias);
}
inline void Unpack(Key key, int* i, int* j, int* k) {
  *i = int(key & kKeyMask) - kKeyBias;
  *j = int((key >> kKeyBits) & kKeyMask) - kKeyBias;
  *k = int((key >> (2 * kKeyBits)) & kKeyMask) - kKeyBias;
}

enum State : uint8_t { kOutside = 0, kOccupied = 1, kEmpty = 2 };

// Mask bits used by the morphology passes.
enum Bit : uint8_t {
  kInside = 1,  // empty voxel inside the building and a storey band
  kTemp1 = 2,   // erosion scratch; later: in a wall's thickness (doorways)
  kTemp2 = 4,
  kCore = 8,      // survived the erosion
  kLeft = 16,     // left unlabelled by the first pass
  kCore2 = 32,    // survived the small-room erosion
  kSeen = 64,     // crossed by a sensor ray: observed empty
  kUnseen = 128,  // inside but never observed: labelled last, never eroded
};

struct Voxel {
  uint8_t state = kOutside;
  uint8_t mask = 0;
  int32_t label = -1;
};

class VoxelGrid {
 public:
  Voxel* Find(int i, int j, int k);
  const Voxel* Find(int i, int j, int k) const {
    return const_cast<VoxelGrid*>(this)->Find(i, j, k);
  }
  Voxel& At(int i, int j, int k);  // allocates the block when needed
  // The caller's recent blocks (absent ones too), so that concurrent readers
  // share no state: direct-mapped by the blocks' low coordinate bits, so a
  // 2x2x2 block neighbourhood never evicts itself.
  struct Cursor {
    static constexpr int kSlots = 8;
    Key key[kSlots] = {-1, -1, -1, -1, -1, -1, -1, -1};
    void* block[kSlots] = {};
  };
  // Find with the caller's cursor: safe from several threads while no
  // block is added.
  Voxel* Find(int i, int j, int k, Cursor* c);
  const Voxel* Find(int i, int j, int k, Cursor* c) const {
    return const_cast<VoxelGrid*>(this)->Find(i, j, k, c);
  }
  // Whether all 26 neighbours of (i, j, k) lie in its own block; then the
  // neighbour (di, dj, dk) of its voxel v is v + NeighbourOffset(di, dj, dk).
  static bool InBlockInterior(int i, int j, int k) {
    auto inner = [](int c) { return unsigned((c & (kB - 1)) - 1) < unsigned(kB - 2); };
    return inner(i) && inner(j) && inner(k);
  }
  static int NeighbourOffset(int di, int dj, int dk) { return di + kB * dj + kB * kB * dk; }
  size_t blocks() const { return blocks_.size(); }
  size_t bytes() const { return blocks_.size() * (sizeof(Block) + 32); }

 private:
  static constexpr int kB = 8;
  using Block = std::array<Voxel, kB * kB * kB>;
  static int Local(int i, int j, int k) {
    return (i & (kB - 1)) + kB * (j & (kB - 1)) + kB * kB * (k & (kB - 1));
  }
  // Recently looked-up blocks, absent ones too (nullptr): the morphology's
  // neighbour lookups alternate between a few adjacent blocks, and the
  // hash map's lookup was most of their cost. At() keeps it current.
  struct CacheSlot {
    Key key = -1;
    Block* block = nullptr;
  };
  static constexpr int kCacheSlots = 64;
  static int CacheSlotOf(int bi, int bj, int bk) { return (bi & 3) + 4 * (bj & 3) + 16 * (bk & 3); }
  Block* FindBlock(int bi, int bj, int bk);
  std::unordered_map<Key, int32_t> index_;
  std::vector<std::unique_ptr<Block>> blocks_;
  std::array<CacheSlot, kCacheSlots> cache_;
};

// Neighbour offsets of a 6, 18 or 26 connectivity.
std::vector<std::array<int, 3>> Neighbourhood(int connectivity);

// Sets `out` on the voxels of `voxels` whose (2r+1)^3 cube holds only voxels
// with `in` (separable: three 1D passes).
void Erode(VoxelGrid* g, const std::vector<Key>& voxels, uint8_t in, uint8_t out, int r);

// Labels the connected sets of voxels carrying `bit` (and no label yet) from
// `first_label` on, in the order of `voxels`; returns the next free label.
int LabelComponents(VoxelGrid* g, const std::vector<Key>& voxels, uint8_t bit, int connectivity,
                    int first_label);

// Breadth-first growth of the labels into unlabelled voxels carrying
// `allowed` and not `forbidden`, at most `steps` layers (< 0: until nothing
// changes). The first label to reach a voxel keeps it.
void Grow(VoxelGrid* g, const std::vector<Key>& voxels, uint8_t allowed, int connectivity,
          int steps, uint8_t forbidden = 0);

// Most frequent label among the empty 26-neighbours of (i, j, k); -1 if none.
int VoteLabel(const VoxelGrid& g, int i, int j, int k);

// Room label of every working point: the first labelled voxel within probe_m
// along its normal, then against it (with virtual viewpoints: the other side
// when its label fills clearly more of the probe), else the vote of its
// voxel's neighbours; by_probe marks the points labelled by a probe.
std::vector<int32_t> LabelPoints(const WorkingCloud& cloud, const VoxelGrid& g, double voxel_m,
                                 double probe_m, std::vector<char>* by_probe);

}  // namespace scan2bim::stages::internal::rooms
