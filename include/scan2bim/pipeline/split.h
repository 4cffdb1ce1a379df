// `scan2bim split`: one cloud -> independent parts (one per storey, plan
// tile or scanner station) that run as separate `convert` jobs, plus a parts manifest that
// `merge` and a scheduler (GNU parallel, a Slurm array) read.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scan2bim/core/math.h"
#include "scan2bim/core/option_range.h"
#include "scan2bim/core/point_cloud.h"
#include "scan2bim/formats/read_cloud.h"
#include "scan2bim/stages/detect_frame.h"

namespace scan2bim {

struct SplitOptions {
  std::string by = "storey";
  double tile_m = 30.0;
  double overlap_m = 1.0;
  double level_bin_m = 0.05;
  // Storeys: a height bin with fewer points than this share of the mean bin
  // is empty (the inside of a slab between a ceiling and the floor above).
  double slab_empty_share = 0.1;
  double slab_max_m = 2.0;
  double min_storey_height_m = 1.8;
  double max_memory_gb = 0;
  template <class V>
  void Visit(V& v) {
    v("by", by, OneOf({"storey", "tile", "station"}),
      "split by storey (cut inside the slabs), tile (plan squares) or station (one part per "
      "sensor origin)");
    v("tile_m", tile_m, Gt(0), "tile side in the plan (metres)");
    v("overlap_m", overlap_m, Ge(0),
      "tiles: each part reaches this far past its tile (metres); storeys: at most this far past "
      "the slab's mid-height, staying inside the slab");
    v("level_bin_m", level_bin_m, Gt(0),
      "bin of the height histogram that finds the slabs (metres)");
    v("slab_empty_share", slab_empty_share, Ge(0),
      "height bins with fewer points than this share of the mean bin are empty (inside a slab)");
    v("slab_max_m", slab_max_m, Gt(0),
      "an empty height run longer than this is not a slab (metres)");
    v("min_storey_height_m", min_storey_height_m, Gt(0),
      "storeys lower than this are not split apart (metres)");
    v("max_memory_gb", max_memory_gb, Ge(0),
      "memory limit (GB; 0 = none): the read chunk is sized to stay under it, refused when even "
      "the smallest chunk does not fit");
  }
  void Check() const;
};

// One part: the points whose working-frame position lies in [min, max].
struct SplitPart {
  std::string name;  // part_000, ...
  Eigen::Vector3d min = Eigen::Vector3d::Constant(-kInf);
  Eigen::Vector3d max = Eigen::Vector3d::Constant(kInf);
  // The core the part owns (no overlap); merge keeps a duplicate from the
  // part whose core holds it.
  Eigen::Vector3d core_min = Eigen::Vector3d::Constant(-kInf);
  Eigen::Vector3d core_max = Eigen::Vector3d::Constant(kInf);
  int storey = -1;                        // storey parts: index from the bottom
  int station = -1;                       // station parts: the sensor origin
  double floor_z = 0.0, ceiling_z = 0.0;  // storey parts: the levels seen (working z)
  size_t points = 0;
};

// Counts of working-frame heights in bins of `bin_m` aligned to multiples of
// bin_m (so that a streaming pass can fill it without knowing the lowest
// point first); grows to the range it sees (heights beyond 100 km ignored).
class HeightHistogram {
 public:
  explicit HeightHistogram(double bin_m) : bin_(bin_m) {}
  void Add(float z);
  double bin() const { return bin_; }
  double z0() const { return static_cast<double>(first_) * bin_; }  // lower edge of bin 0
  const std::vector<size_t>& counts() const { return h_; }
  size_t total() const { return total_; }

 private:
  double bin_;
  int64_t first_ = 0;  // bin index of counts()[0]
  std::vector<size_t> h_;
  size_t total_ = 0;
};

// Storey parts from the histogram of working-frame heights: cut at the
// middle of each empty height run (a slab) between two storeys.
std::vector<SplitPart> StoreyParts(const HeightHistogram& h, const SplitOptions& options);
std::vector<SplitPart> StoreyParts(const std::vector<float>& z, const SplitOptions& options);

// split's read chunk (points) under a memory limit (0: the default chunk),
// and the limit that gives a chunk: the estimate of split's peak memory.
// Throws Error("split", "", ...) when even the smallest chunk does not fit.
size_t SplitChunkPoints(double max_memory_gb);
double SplitMemoryGb(size_t chunk_points);

// The memory a whole `convert` needs (a fixed part + bytes per input point,
// measured, see split_memory.cc) and the refusal when `max_memory_gb` (> 0) is below the estimate
// for `input` (the header's point count, or a guess from the file size): a clear Error("convert",
// input, ...) naming the estimate, the limit and split.
void CheckConvertMemory(const std::string& input, const ReadOptions& read, double max_memory_gb);

// Reads `input` in streaming passes of bounded memory (PLY, text, LAS; PCD,
// E57, PTX are read whole): pass 1 counts the points and samples them for the
// frame (and the tile grid), pass 2 (storeys) builds the height histogram,
// the last writes each point to its parts. Detects the frame (or takes the
// given up axis / units), writes DIR/part_NNN.ply (every attribute and the
// sensor origins kept, input coordinates) and DIR/parts.json; returns the
// manifest.
nlohmann::json SplitFile(const std::string& input, const std::string& out_dir,
                         const SplitOptions& options, const ReadOptions& read,
                         const FrameOptions& frame);

}  // namespace scan2bim
