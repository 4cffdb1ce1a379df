// Stage "register": pairwise and multi-station rigid registration of indoor
// scans - coarse alignment (point correspondences, or automatic from the up
// axis, Manhattan wall directions and a floor-plan search) followed by robust
// point-to-plane ICP.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scan2bim/core/option_range.h"
#include "scan2bim/core/point_cloud.h"
#include "scan2bim/stages/detect_frame.h"

namespace scan2bim {

struct RegistrationOptions {
  double voxel_m = 0.03;
  double coarse_cell_m = 0.2;
  double fine_cell_m = 0.05;
  double wall_min_height_m = 0.5;
  int coarse_candidates = 8;
  std::string robust = "huber";
  double robust_k_m = 0.02;
  double icp_start_dist_m = 0.5;
  double icp_min_dist_m = 0.08;
  int icp_max_iterations = 60;
  bool vertical = false;
  double overlap_dist_m = 0.05;
  double min_overlap = 0.25;
  double max_rms_m = 0.03;
  double max_conflict = 0.1;
  double free_voxel_m = 0.1;
  double merge_voxel_m = 0.0;
  uint64_t seed = 1;
  template <class V>
  void Visit(V& v) {
    v("reg_voxel_m", voxel_m, Gt(0), "voxel resampling of the clouds for ICP (metres)");
    v("reg_coarse_cell_m", coarse_cell_m, Gt(0), "floor-plan search cell, coarse level (metres)");
    v("reg_fine_cell_m", fine_cell_m, Gt(0), "floor-plan search cell, fine level (metres)");
    v("reg_wall_min_height_m", wall_min_height_m,
      "vertical extent that makes a floor-plan cell a wall cell (metres)");
    v("reg_coarse_candidates", coarse_candidates, Ge(1), "coarse poses ranked by a short ICP");
    v("reg_robust", robust, OneOf({"huber", "tukey"}), "ICP robust weights: huber or tukey");
    v("reg_robust_k_m", robust_k_m, Gt(0),
      "robust kernel width, grown with the search distance (metres)");
    v("reg_icp_start_dist_m", icp_start_dist_m, Gt(0),
      "first ICP correspondence distance (metres)");
    v("reg_icp_min_dist_m", icp_min_dist_m, Gt(0), "smallest ICP correspondence distance (metres)");
    v("reg_icp_max_iterations", icp_max_iterations, Ge(1), "ICP iterations at most");
    v("reg_vertical", vertical,
      "verticality constraint: rotate about the up axis only (levelled scanners)");
    v("reg_overlap_dist_m", overlap_dist_m, Gt(0),
      "a point overlaps when its match is this close (metres)");
    v("reg_min_overlap", min_overlap, "smallest overlap ratio accepted");
    v("reg_max_rms_m", max_rms_m, "largest RMS point-to-plane residual accepted (metres)");
    v("reg_max_conflict", max_conflict, Gt(0),
      "largest share of source points inside space the target scanner saw through");
    v("reg_free_voxel_m", free_voxel_m, Gt(0), "voxel of the free-space check (metres)");
    v("reg_merge_voxel_m", merge_voxel_m, Ge(0),
      "voxel resampling of merged.ply to a common density, 0 = off (metres)");
    v("reg_seed", seed, "seed of the deterministic subsampling");
  }
  void Check() const;
};

// One point correspondence: point `src` in input `from`, `dst` in input `to`.
struct PointPair {
  int from = 1, to = 0;
  Eigen::Vector3d src, dst;
};
// Text lines "FROM TO xs ys zs xd yd zd" ('#' comments); throws Error("register", path, ...).
std::vector<PointPair> ReadPointPairs(const std::string& path);

// Least-squares rigid fit dst ~ T src (Umeyama, no scale); needs >= 3
// non-collinear pairs, throws Error("register", "", ...) otherwise.
Eigen::Matrix4d FitRigid(const std::vector<Eigen::Vector3d>& src,
                         const std::vector<Eigen::Vector3d>& dst);

struct PairResult {
  int source = 0;      // input index registered
  std::string target;  // "0" or "merged 0..i-1"
  std::string method;  // "correspondences", "automatic"
  double rms_m = 0;
  // Heuristic in [0, 1] from overlap, RMS, free-space conflict and how much
  // better the pose is than the best distinct alternative (symmetric rooms).
  double confidence = 0;
  double overlap = 0;       // share of the source's vertical-structure points matched
  double overlap_all = 0;   // share of all source points matched
  double conflict = 0;      // share in the target's free space (NaN: no sensor origins)
  double coarse_score = 0;  // floor-plan match of the chosen coarse pose
  int iterations = 0;
  bool ok = false;
  std::string reason;  // why it failed
};

struct RegistrationResult {
  std::vector<Eigen::Matrix4d> transforms;  // input i -> frame of input 0 (file units)
  std::vector<PairResult> pairs;
  bool ok = true;
};

// Registers every input into the frame of inputs[0], each against the merge
// of those before it. Pairs (may be empty) give the coarse pose of an input
// with >= 4 pairs to earlier inputs; the others are aligned automatically.
RegistrationResult RegisterClouds(const std::vector<const PointCloud*>& inputs,
                                  const std::vector<PointPair>& pairs,
                                  const RegistrationOptions& options,
                                  const FrameOptions& frame_options);

// Inputs transformed into the first one's frame, with int field "station" =
// input index = origin_index, one transformed sensor origin per input (its
// first, else its coordinate origin) and optional voxel resampling.
PointCloud MergeClouds(const std::vector<const PointCloud*>& inputs,
                       const std::vector<Eigen::Matrix4d>& transforms, double voxel_m);

nlohmann::json RegistrationToJson(const RegistrationResult& r);

// A small dense cloud (a close-range capture of one opening) refined onto a
// target (the TLS points around it) by the robust point-to-plane ICP above,
// from `init` (source -> target, metres, same frame); no coarse search.
struct LocalAlignment {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  double rms_m = 0, overlap = 0;
  int iterations = 0;
};
LocalAlignment AlignLocal(const std::vector<Eigen::Vector3f>& source,
                          const std::vector<Eigen::Vector3f>& target, const Eigen::Matrix4d& init,
                          const RegistrationOptions& options);

}  // namespace scan2bim
