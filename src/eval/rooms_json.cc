// The "rooms" part of the evaluation report: per truth room its points,
// primary segment and area errors, per predicted segment its majority room,
// and the confusion matrix.
#include "internal/rooms_json.h"

#include <cmath>
#include <map>
#include <optional>

namespace scan2bim::eval::internal {

using nlohmann::json;

namespace {

json Opt(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

// Area of a room by its label (labels index the JSON's rooms in file order).
std::optional<double> RoomArea(const ModelElements* m, int32_t label) {
  if (!m || label < 0 || static_cast<size_t>(label) >= m->rooms.size()) return std::nullopt;
  return m->rooms[label].area;
}

// Truth PLY room labels index the truth JSON's rooms in file order.
std::string TruthRoomName(const RoomScores& s, const ModelElements* truth_model, size_t t) {
  const int32_t label = s.truth_ids[t];
  if (truth_model && label >= 0 && static_cast<size_t>(label) < truth_model->rooms.size()) {
    const auto& r = truth_model->rooms[label];
    if (!r.name.empty()) return r.name;
    return r.id;
  }
  return "room" + std::to_string(label);
}

// Truth room t: its points, primary segment and that segment's area against
// the truth area and the observed area (found rooms' errors appended).
json TruthRoomJson(const RoomScores& s, size_t t, const ModelElements* truth_model,
                   const ModelElements* result_model,
                   const std::map<int32_t, double>& observed_area, std::vector<double>* area_err,
                   std::vector<double>* area_err_obs) {
  const std::optional<double> ta = RoomArea(truth_model, s.truth_ids[t]);
  const std::optional<double> pa =
      s.primary[t] >= 0 ? RoomArea(result_model, s.pred_ids[s.primary[t]]) : std::nullopt;
  std::optional<double> rel, rel_obs, obs;
  if (ta && pa && *ta > 0) rel = (*pa - *ta) / *ta;
  if (rel && s.found[t]) area_err->push_back(std::abs(*rel));
  // The observed part of the room, at most its truth area (the closing
  // rounds a cell or two over the wall line).
  auto it = observed_area.find(s.truth_ids[t]);
  if (it != observed_area.end()) obs = ta ? std::min(*ta, it->second) : it->second;
  if (obs && pa && *obs > 0) rel_obs = (*pa - *obs) / *obs;
  if (rel_obs && s.found[t]) area_err_obs->push_back(std::abs(*rel_obs));
  return {{"label", s.truth_ids[t]},
          {"name", TruthRoomName(s, truth_model, t)},
          {"points", s.row_totals[t]},
          {"primary_pred", s.primary[t] >= 0 ? json(s.pred_ids[s.primary[t]]) : json(nullptr)},
          {"found", bool(s.found[t])},
          {"area_m2", Opt(ta)},
          {"primary_area_m2", Opt(pa)},
          {"area_rel_error", Opt(rel)},
          {"observed_area_m2", Opt(obs)},
          {"area_rel_error_observed", Opt(rel_obs)}};
}

// Each predicted segment: its points, majority truth room and whether it is
// that room's primary segment.
json PredRoomsJson(const RoomScores& s, const std::vector<int32_t>& pred_room) {
  std::map<int32_t, int64_t> pred_points;
  for (int32_t p : pred_room)
    if (p >= 0) ++pred_points[p];
  json pred_rooms = json::array();
  for (size_t p = 0; p < s.pred_ids.size(); ++p) {
    int maj = s.pred_majority[p];
    bool primary = maj >= 0 && s.primary[maj] == static_cast<int>(p);
    pred_rooms.push_back({{"label", s.pred_ids[p]},
                          {"points", pred_points[s.pred_ids[p]]},
                          {"majority_truth", maj >= 0 ? json(s.truth_ids[maj]) : json(nullptr)},
                          {"primary", primary}});
  }
  return pred_rooms;
}

}  // namespace

// observed_area: per truth label, the plan area the scan observed (empty
// when the truth cloud has no coordinates).
json RoomsJson(const RoomScores& s, const std::vector<int32_t>& pred_room,
               const ModelElements* truth_model, const ModelElements* result_model,
               const std::map<int32_t, double>& observed_area) {
  const size_t nt = s.truth_ids.size(), np = s.pred_ids.size();
  json truth_rooms = json::array(), columns = json::array(), matrix = json::array(),
       counts = json::array(), found = json::array();
  std::vector<double> area_err;      // found rooms: |predicted - truth| / truth area
  std::vector<double> area_err_obs;  // the same against the observed area
  for (size_t t = 0; t < nt; ++t) {
    truth_rooms.push_back(
        TruthRoomJson(s, t, truth_model, result_model, observed_area, &area_err, &area_err_obs));
    columns.push_back(TruthRoomName(s, truth_model, t));
    matrix.push_back(s.matrix[t]);
    counts.push_back(s.counts[t]);
    if (s.found[t]) found.push_back(s.truth_ids[t]);
  }
  columns.push_back("over_segmentation");
  columns.push_back("unlabelled");
  const json pred_rooms = PredRoomsJson(s, pred_room);
  return {
      {"truth_count", nt},
      {"pred_count", np},
      {"found_count", s.found_count},
      {"found", found},
      {"correct_share", Opt(s.correct_share)},
      {"median_abs_area_rel_error", Opt(Median(area_err))},
      {"median_abs_area_rel_error_observed", Opt(Median(area_err_obs))},
      {"majority_share", Opt(s.majority_share)},
      {"over_segmentation_share", Opt(s.over_segmentation_share)},
      {"unlabelled_share", Opt(s.unlabelled_share)},
      {"columns", columns},
      {"matrix", matrix},
      {"matrix_layout",
       "rows: truth rooms (points of each row sum to 1); columns: the primary predicted "
       "segment of each truth room (the largest segment whose majority is that room), then "
       "over_segmentation (every other predicted segment), then unlabelled (predicted -1)"},
      {"counts", counts},
      {"counts_layout", "rows truth rooms, columns pred_rooms in order, last column predicted -1"},
      {"truth_rooms", truth_rooms},
      {"pred_rooms", pred_rooms}};
}

}  // namespace scan2bim::eval::internal
