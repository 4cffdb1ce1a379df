// The streaming passes of split (split_stream.cc) and the part geometry they
// share with split.cc.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "scan2bim/core/frame.h"
#include "scan2bim/core/point_cloud.h"
#include "scan2bim/formats/point_stream.h"
#include "scan2bim/pipeline/split.h"

namespace scan2bim::pipeline::internal {

// Every stride-th point (of the finite points, in file order). With cap > 0
// the stride starts at 1 and doubles whenever cap * 2 points are held, for
// inputs whose header declares no count.
struct StrideSample {
  size_t stride = 1;
  size_t cap = 0;
  std::vector<Eigen::Vector3f> points;
  std::vector<int32_t> origin_index;
  void Add(uint64_t i, const Eigen::Vector3f& p, const int32_t* origin);
};

// Pass 1: the point count and the samples.
struct Survey {
  size_t points = 0;
  PointCloud header;        // offset, origins, warnings of the whole read
  PointCloud frame_sample;  // every frame_thinning-th point, for DetectFrame
  size_t frame_thinning = 1;
  std::vector<Eigen::Vector3f> plan_sample;  // tiles: every step-th point (file - offset)
};
Survey SurveyPass(PointStream& in, size_t chunk, const FrameOptions& frame, bool tiles);

// Pass 2 (storeys): the histogram of working heights.
HeightHistogram HeightPass(PointStream& in, size_t chunk, const Frame& frame, double bin_m);

// The tile grid over the bulk of the points (from the plan sample).
struct TileGrid {
  Eigen::Vector2d min = Eigen::Vector2d::Zero();
  int nx = 1, ny = 1;
  double tile_m = 1;
  // The tile owning a working position (outer tiles own everything beyond).
  int Owner(const Eigen::Vector3f& p) const;
  SplitPart Part(int i, int j, double overlap_m) const;
};
TileGrid GridOf(const std::vector<Eigen::Vector3f>& plan_sample_working, const SplitOptions& o);

bool Inside(const SplitPart& p, const Eigen::Vector3f& q);

// Last pass: each point to the parts whose box holds it. Storeys: `parts`
// given, named and written as they are. Stations (parts with station >= 0,
// one per origin): each point to its origin's part; parts without points
// dropped. Tiles (`grid` given, parts empty):
// one part per tile that owns a point, named in row order. Sets each part's
// point count.
void WritePass(PointStream& in, size_t chunk, const Frame& frame, const TileGrid* grid,
               double overlap_m, const std::string& out_dir, std::vector<SplitPart>* parts);

std::string PartName(size_t k);

// Read chunk size: the default, or the largest that keeps split under
// max_memory_gb; throws when even the smallest chunk does not fit.
size_t ChunkPoints(const std::string& input, const SplitOptions& o);

}  // namespace scan2bim::pipeline::internal
