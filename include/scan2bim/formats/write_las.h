// labels.las: the labelled points as LAS 1.4, point data record format 6.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "scan2bim/formats/positions.h"

namespace scan2bim {

// LAS Classification code of a PointClass: 1 (ASPRS "unclassified") for
// other / clutter, user-definable codes 64 + class - 1 for the indoor classes:
// 64 floor, 65 ceiling, 66 wall, 67 door, 68 window.
uint8_t LasClassCode(int32_t point_class);

// Writes LAS 1.4 PDRF 6 (no compression): one record per point in the given
// order and coordinates (file frame and units), Classification = LasClassCode
// of `point_class`, the `extra` int fields (labels.ply's room, element) as
// int32 Extra Bytes described by a LASF_Spec record 4 VLR (no_data -1).
// Scale 0.1 mm of the file unit unless the extent needs coarser. Atomic;
// throws Error("write", path, ...).
void WriteLabelsLas(const std::string& path, const Positions& points,
                    const std::vector<int32_t>& point_class,
                    const std::vector<std::pair<std::string, const std::vector<int32_t>*>>& extra);

}  // namespace scan2bim
