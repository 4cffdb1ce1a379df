// The map between a cloud's own coordinates (file units and axes) and the
// working frame of every stage: metres, z up.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

namespace scan2bim {

struct Frame {
  // p_working = scale * rotation * p_file + translation
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double scale = 1.0;  // file units -> metres (0.001 for mm)
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  std::string units = "m";    // detected or given: m, cm, mm
  std::string up_axis = "z";  // file axis nearest to up: x, y, z, -x, -y, -z
  Eigen::Vector3d up_in_file = Eigen::Vector3d::UnitZ();  // exact up direction, file axes
  // Angle (degrees, in [0, 90)) of the first Manhattan direction in the working
  // xy plane; NaN when the scene has no dominant wall directions.
  double manhattan_deg = 0.0;
  bool manhattan_found = false;

  Eigen::Vector3d ToWorking(const Eigen::Vector3d& p) const {
    return scale * (rotation * p) + translation;
  }
  Eigen::Vector3d FromWorking(const Eigen::Vector3d& q) const {
    return rotation.transpose() * ((q - translation) / scale);
  }
  // The origin of the model files that keep the input's axes (model.obj,
  // model.om, the IFC site of a z-up scan) in the input's coordinates, metres:
  // scale * p_file = rotation^T * p_working + ModelOriginM(). Zero unless the
  // reader kept a georeferenced offset (PointCloud::offset).
  Eigen::Vector3d ModelOriginM() const { return -(rotation.transpose() * translation); }
  // Directions (normals) are rotated only.
  Eigen::Vector3d DirToFile(const Eigen::Vector3d& d) const { return rotation.transpose() * d; }
};

}  // namespace scan2bim
