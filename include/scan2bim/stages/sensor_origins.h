// Part of stage "frame": whether the sensor origins a file gives are real.
// PCD files carry a VIEWPOINT that writers leave at its default (0 0 0) even
// for clouds merged from many scans; rays from a wrong origin would orient
// normals and decide openings and rooms wrongly. A real single viewpoint sees
// one surface per direction: points behind a nearer one in the same direction
// mean the origin is not where these points were seen from.
#pragma once

#include <string>
#include <vector>

#include "scan2bim/core/option_range.h"
#include "scan2bim/core/point_cloud.h"

namespace scan2bim {

struct OriginCheckOptions {
  double origin_bin_deg = 0.5;
  double origin_max_hidden_ratio = 0.03;
  template <class V>
  void Visit(V& v) {
    v("origin_bin_deg", origin_bin_deg, Gt(0).Le(10),
      "direction bins (azimuth x elevation) of the sensor-origin check (degrees)");
    v("origin_max_hidden_ratio", origin_max_hidden_ratio, Ge(0).Le(1),
      "a sensor origin is dropped when more of its points than this lie behind a nearer "
      "point in the same direction (a merged cloud with a default viewpoint)");
  }
  void Check() const;
};

struct OriginCheck {
  std::vector<double> hidden_ratio;  // per sensor origin
  std::vector<char> keep;            // per sensor origin
  std::string reason;                // for the report; empty when all are kept
};

OriginCheck CheckSensorOrigins(const PointCloud& cloud, const OriginCheckOptions& options);

// The cloud without the origins check rejected (their points get no origin).
PointCloud DropSensorOrigins(const PointCloud& cloud, const OriginCheck& check);

}  // namespace scan2bim
