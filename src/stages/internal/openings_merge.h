// Openings found on both faces of a wall, or in pieces: the twins merged,
// duplicates dropped and a window's panes joined (detect_openings.cc).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "scan2bim/core/building_model.h"
#include "scan2bim/stages/detect_openings.h"
#include "scan2bim/stages/working_cloud.h"

namespace scan2bim::stages::internal {

// One opening fitted on one wall face.
struct Found {
  Opening opening;
  int64_t support;
  double u;
  Eigen::Vector2d t;            // the host face's u direction
  std::array<double, 4> sigma;  // edge uncertainty: left, right (along t), bottom, top
};

// Adds the points of `from` to an opening's inliers (sorted, each once).
void AddInliers(const std::vector<int32_t>& from, Opening* to);

// Duplicates (both faces of a wall, pieces of one opening): the best
// supported one stays, merged with its twin on the other face; the rest by
// host plane, then along it.
std::vector<Found*> KeepBest(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                             std::vector<Found>* found, const OpeningOptions& options);

// A window divided by a mullion wider than the joining rule allows comes as
// two panes side by side: same sill and height, a bar-wide gap. Joins b into
// a when so.
bool JoinPane(const WorkingCloud& cloud, const std::vector<Plane>& planes, const Opening& b,
              const OpeningOptions& options, Opening* a);

}  // namespace scan2bim::stages::internal
