#include "internal/frame_directions.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "scan2bim/core/math.h"

namespace scan2bim::stages::internal {
namespace {

// Normals within this angle of a direction support it: PCA normals of a
// 1-2 cm noisy wall scatter by a few degrees, of a slightly crooked one more.
constexpr double kSupportDeg = 10.0;
// Candidate directions tried (every n-th vote): the dominant ones hold
// thousands of votes, so a sparse sweep still lands on each.
constexpr size_t kCandidates = 1500;
// A candidate perpendicular to the first direction keeps this much length
// after removing its component along it (within ~25 degrees of perpendicular).
constexpr double kMinPerpendicularNorm = 0.9;
// Neighbourhoods flatter than this (PCA surface variation) vote; fewer than
// kMinFlatVotes flat ones (a cloud of clutter) and every normal votes.
constexpr float kFlatCurvature = 0.02f;
constexpr size_t kMinFlatVotes = 100;
// Votes kept: enough to fix the directions to a fraction of a degree.
constexpr size_t kMaxVotes = 20000;
// The second direction is a Manhattan axis when over 1/50 of the votes hold it.
constexpr size_t kManhattanVoteDivisor = 50;

Direction Dominant(const std::vector<Eigen::Vector3f>& normals, const Eigen::Vector3d* perp_to,
                   double cos_tol) {
  Direction best;
  const size_t step = std::max<size_t>(1, normals.size() / kCandidates);
  for (size_t c = 0; c < normals.size(); c += step) {
    Eigen::Vector3d cand = normals[c].cast<double>();
    if (perp_to) {
      cand -= perp_to->dot(cand) * *perp_to;
      if (cand.norm() < kMinPerpendicularNorm) continue;
      cand.normalize();
    }
    size_t s = 0;
    for (const auto& n : normals)
      if (std::abs(cand.dot(n.cast<double>())) > cos_tol) ++s;
    if (s > best.support) best = {cand, s};
  }
  if (best.support == 0) return best;
  // Refined by PCA of its supporters.
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (const auto& n : normals) {
    Eigen::Vector3d v = n.cast<double>();
    if (std::abs(best.d.dot(v)) > cos_tol) m += v * v.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(m);
  Eigen::Vector3d d = es.eigenvectors().col(2);
  if (perp_to) d = (d - perp_to->dot(d) * *perp_to).normalized();
  best.d = d.dot(best.d) < 0 ? -d : d;
  return best;
}

}  // namespace

std::vector<Eigen::Vector3f> DirectionVotes(const std::vector<Eigen::Vector3f>& normals,
                                            const std::vector<float>& curvature) {
  std::vector<Eigen::Vector3f> flat;
  for (size_t i = 0; i < normals.size(); ++i)
    if (curvature[i] < kFlatCurvature) flat.push_back(normals[i]);
  if (flat.size() < kMinFlatVotes) flat = normals;
  if (flat.size() > kMaxVotes) {
    std::vector<Eigen::Vector3f> thin;
    const size_t step = flat.size() / kMaxVotes + 1;
    for (size_t i = 0; i < flat.size(); i += step) thin.push_back(flat[i]);
    flat.swap(thin);
  }
  return flat;
}

Directions DominantDirections(const std::vector<Eigen::Vector3f>& votes) {
  const double cos_tol = std::cos(Radians(kSupportDeg));
  Direction d1 = Dominant(votes, nullptr, cos_tol);
  Direction d2 = Dominant(votes, &d1.d, cos_tol);
  Direction d3{d1.d.cross(d2.d).normalized(), 0};
  for (const auto& n : votes)
    if (std::abs(d3.d.dot(n.cast<double>())) > cos_tol) ++d3.support;
  Directions out{{d1, d2, d3}};
  out.manhattan = d2.support > votes.size() / kManhattanVoteDivisor;
  return out;
}

Eigen::Vector3d NearestDominant(const Direction dirs[3], const Eigen::Vector3d& ref,
                                double min_cos) {
  Eigen::Vector3d best = ref;
  double best_cos = min_cos;
  for (int k = 0; k < 3; ++k) {
    const Direction& d = dirs[k];
    if (d.support == 0) continue;
    double c = std::abs(d.d.dot(ref));
    if (c > best_cos) {
      best_cos = c;
      best = d.d.dot(ref) < 0 ? -d.d : d.d;
    }
  }
  return best;
}

}  // namespace scan2bim::stages::internal
