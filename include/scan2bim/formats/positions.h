// Point positions as the label writers read them.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace scan2bim {

// Doubles, or a cloud's float points plus its offset read as doubles on the
// fly: copying a 16M-point cloud to doubles for labels.ply cost 24 bytes
// per input point at the end of `convert`. Refers to the vectors given.
class Positions {
 public:
  Positions(const std::vector<Eigen::Vector3d>& points) : d_(&points) {}  // NOLINT: implicit
  Positions(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3d& offset)
      : f_(&points), offset_(offset) {}
  size_t size() const { return d_ ? d_->size() : f_->size(); }
  Eigen::Vector3d operator[](size_t i) const {
    return d_ ? (*d_)[i] : Eigen::Vector3d((*f_)[i].cast<double>() + offset_);
  }

 private:
  const std::vector<Eigen::Vector3d>* d_ = nullptr;
  const std::vector<Eigen::Vector3f>* f_ = nullptr;
  Eigen::Vector3d offset_ = Eigen::Vector3d::Zero();
};

}  // namespace scan2bim
