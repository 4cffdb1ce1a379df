// The preprocessed cloud the stages work on, linked back to the input points.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace scan2bim {

struct WorkingCloud {
  std::vector<Eigen::Vector3f> points;   // metres, z up (voxel centroids)
  std::vector<Eigen::Vector3f> normals;  // unit, oriented (towards the sensor when known)
  std::vector<float> curvature;          // PCA surface variation (flat = 0)
  // Neighbourhood graph of the normal estimate, reused by region growing:
  // neighbours of i are neighbors[neighbor_offsets[i] .. neighbor_offsets[i+1]].
  std::vector<uint32_t> neighbor_offsets;
  std::vector<int32_t> neighbors;
  std::vector<int32_t> origin_index;     // sensor origin per point, -1 unknown
  std::vector<Eigen::Vector3f> sensor_origins;  // working frame
  // The origins are virtual viewpoints placed in the cloud's empty space (the
  // input had none): lines of sight are plausible, not measured.
  bool virtual_origins = false;
  // Virtual origins only: every viewpoint that sees point i (the first is
  // origin_index[i]): views[view_offsets[i] .. view_offsets[i + 1]]. Empty
  // for real origins, where each point has the one that measured it.
  std::vector<uint32_t> view_offsets;
  std::vector<int32_t> views;
  // For every input point: the working point it was merged into, -1 if removed.
  std::vector<int32_t> of_input;
  // For every input point of a voxel the outlier removal dropped: the kept point
  // it reaches through outlier-test neighbours each within the outlier limit of
  // the next (a sparsely sampled surface, e.g. far from a depth camera, not
  // mid-air), else -1; for the labels only. Empty when no voxel was dropped.
  std::vector<int32_t> near_of_removed;
  double voxel_size_m = 0.0;
  bool depth_camera = false;  // organized RGB-D frame: depth noise grows with range squared
  size_t size() const { return points.size(); }
};

}  // namespace scan2bim
