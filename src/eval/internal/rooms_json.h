// The "rooms" part of the evaluation report (rooms_json.cc).
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <vector>

#include "scan2bim/eval/evaluate.h"

namespace scan2bim::eval::internal {

// Room scores as JSON: per truth room its points, primary segment and area
// errors (against the truth area and the observed one), per predicted
// segment its majority room, the confusion matrix and the medians.
// observed_area: per truth label, the plan area the scan observed (empty
// when the truth cloud has no coordinates).
nlohmann::json RoomsJson(const RoomScores& s, const std::vector<int32_t>& pred_room,
                         const ModelElements* truth_model, const ModelElements* result_model,
                         const std::map<int32_t, double>& observed_area);

}  // namespace scan2bim::eval::internal
