// Internal: robust point-to-plane ICP and the floor-plan coarse search, in a
// z-up metric frame.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "kdtree.h"
#include "scan2bim/registration/register.h"

namespace scan2bim::registration::internal {

struct IcpTarget {
  explicit IcpTarget(std::vector<Eigen::Vector3f> p);
  std::vector<Eigen::Vector3f> points, normals;
  std::unique_ptr<KdTree> tree;
};

// Source points with a flag for the ones on vertical structure (walls,
// furniture sides): any two floors overlap once heights agree, so the
// overlap ratio counts vertical points when there are enough of them.
struct IcpSource {
  explicit IcpSource(std::vector<Eigen::Vector3f> p);
  std::vector<Eigen::Vector3f> points;
  std::vector<uint8_t> vertical;
  size_t n_vertical = 0;
};

struct IcpResult {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  double rms_m = 0, overlap = 0, overlap_all = 0;
  int iterations = 0;
};

// Refines init (source -> target). vertical: yaw about z plus translation.
IcpResult RunIcp(const IcpSource& src, const IcpTarget& tgt, const Eigen::Matrix4d& init,
                 const RegistrationOptions& o, int max_iterations);

// Overlap ratios and RMS point-to-plane residual of src under T (res.T).
void Measure(const IcpSource& src, const IcpTarget& tgt, double overlap_dist, IcpResult* res);

struct CoarsePose {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  double score = 0;  // share of source wall cells on target wall cells
};

// Best poses over the yaw candidates and floor-plan translations, best first.
std::vector<CoarsePose> FloorPlanSearch(const std::vector<Eigen::Vector3f>& src,
                                        const std::vector<Eigen::Vector3f>& tgt,
                                        const std::vector<double>& yaws_deg,
                                        const RegistrationOptions& o);

}  // namespace scan2bim::registration::internal
