#include "scan2bim/eval/evaluate.h"

#include <cmath>
#include <map>

#include "internal/rooms_json.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/options.h"
#include "scan2bim/core/point_cloud.h"
#include "scan2bim/eval/observed.h"

namespace scan2bim::eval {

using nlohmann::json;

void EvaluateOptions::Check() const { CheckOptionRanges("evaluate", *this); }

namespace {

json Opt(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

json ClassificationJson(const ClassificationScores& s) {
  const int n = s.confusion.num_classes;
  json names = json::array(), cm = json::array(), per = json::object(), miou = json::array();
  for (int c = 0; c < n; ++c) {
    names.push_back(PointClassName(static_cast<PointClass>(c)));
    json row = json::array();
    for (int p = 0; p < n; ++p) row.push_back(s.confusion.at(c, p));
    cm.push_back(row);
    const ClassScore& k = s.classes[c];
    per[PointClassName(static_cast<PointClass>(c))] = {
        {"id", c},
        {"truth_points", k.tp + k.fn},
        {"pred_points", k.tp + k.fp},
        {"tp", k.tp},
        {"fp", k.fp},
        {"fn", k.fn},
        {"tn", k.tn},
        {"precision", Opt(k.precision)},
        {"recall", Opt(k.recall)},
        {"f1", Opt(k.f1)},
        {"iou", Opt(k.iou)},
        {"specificity", Opt(k.specificity)},
        {"accuracy", Opt(k.accuracy)},
    };
  }
  for (int c : s.mean_iou_classes) miou.push_back(PointClassName(static_cast<PointClass>(c)));
  return {{"count", s.confusion.total()},
          {"classes", names},
          {"confusion", cm},
          {"confusion_layout", "rows truth, columns predicted, in 'classes' order"},
          {"per_class", per},
          {"overall_accuracy", Opt(s.overall_accuracy)},
          {"mean_iou", Opt(s.mean_iou)},
          {"mean_iou_classes", miou}};
}

// Per truth opening: the cover of each side strip (null: absent) and the verdict.
json ObservationJson(const std::vector<OpeningObservation>& obs,
                     const std::vector<Opening>& truth) {
  json out = json::array();
  for (size_t i = 0; i < obs.size() && i < truth.size(); ++i) {
    json o = {{"truth", truth[i].id}, {"observed", obs[i].Observed()}};
    const char* names[4] = {"left", "right", "head", "sill"};
    for (int k = 0; k < 4; ++k)
      o[names[k]] = obs[i].known && obs[i].cover[k] >= 0 ? json(obs[i].cover[k]) : json(nullptr);
    out.push_back(o);
  }
  return out;
}

json OpeningsJson(const OpeningScores& s, const std::vector<Opening>& truth,
                  const std::vector<Opening>& pred) {
  json matches = json::array(), missed = json::array(), fps = json::array();
  for (const OpeningMatch& m : s.matches)
    matches.push_back({{"truth", truth[m.truth].id},
                       {"pred", pred[m.pred].id},
                       {"iou", m.iou},
                       {"center_distance_m", m.center_distance_m},
                       {"width_error_m", m.width_error_m},
                       {"height_error_m", m.height_error_m},
                       {"ribbon", m.ribbon}});
  for (int i : s.missed) missed.push_back(truth[i].id);
  for (int i : s.false_positives) fps.push_back(pred[i].id);
  json unlisted = json::array();
  for (int i : s.on_unlisted) unlisted.push_back(pred[i].id);
  json unobserved = json::array();
  for (int i : s.unobserved) unobserved.push_back(truth[i].id);
  return {{"truth_count", s.truth_count},
          {"pred_count", s.pred_count},
          {"tp", s.tp},
          {"fp", s.fp},
          {"fn", s.fn},
          {"precision", Opt(s.precision)},
          {"recall", Opt(s.recall)},
          {"observed_count", s.observed_count >= 0 ? json(s.observed_count) : json(nullptr)},
          {"recall_observed", Opt(s.recall_observed)},
          {"tp_observed", s.observed_count >= 0 ? json(s.tp_observed) : json(nullptr)},
          {"f1", Opt(s.f1)},
          {"mean_iou", Opt(s.mean_iou)},
          {"median_abs_width_error_m", Opt(s.median_abs_width_error_m)},
          {"max_abs_width_error_m", Opt(s.max_abs_width_error_m)},
          {"median_abs_height_error_m", Opt(s.median_abs_height_error_m)},
          {"max_abs_height_error_m", Opt(s.max_abs_height_error_m)},
          {"matches", matches},
          {"missed", missed},
          {"unobserved", unobserved},
          {"false_positives", fps},
          {"on_unlisted", unlisted}};
}

json WallsJson(const WallScores& s, const std::vector<Wall>& truth, const std::vector<Wall>& pred,
               const WallScoreOptions& o) {
  json matches = json::array(), ut = json::array(), up = json::array();
  for (const WallMatch& m : s.matches)
    matches.push_back({{"truth", truth[m.truth].id},
                       {"pred", pred[m.pred].id},
                       {"overlap_m", m.overlap_m},
                       {"angle_deg", m.angle_deg},
                       {"mean_distance_m", m.mean_distance_m},
                       {"length_error_m", m.length_error_m},
                       {"height_error_m", Opt(m.height_error_m)},
                       {"thickness_error_m", Opt(m.thickness_error_m)}});
  for (int i : s.unmatched_truth) ut.push_back(truth[i].id);
  for (int i : s.unmatched_pred) up.push_back(pred[i].id);
  return {{"buffer_m", o.buffer_m},
          {"cutoff_m", o.cutoff_m},
          {"truth_count", s.truth_count},
          {"pred_count", s.pred_count},
          {"truth_length_m", s.truth_length_m},
          {"pred_length_m", s.pred_length_m},
          {"completeness", Opt(s.completeness)},
          {"completeness_observed", Opt(s.completeness_observed)},
          {"observed_length_m", s.observed_length_m},
          {"correct_on_unlisted_walls_m", s.on_unlisted_walls_m},
          {"correctness", Opt(s.correctness)},
          {"completeness_area", Opt(s.completeness_area)},
          {"correctness_area", Opt(s.correctness_area)},
          {"accuracy_m", Opt(s.accuracy_m)},
          {"median_distance_m", Opt(s.median_distance_m)},
          {"matched", s.matches.size()},
          {"median_abs_length_error_m", Opt(s.median_abs_length_error_m)},
          {"max_abs_length_error_m", Opt(s.max_abs_length_error_m)},
          {"median_abs_height_error_m", Opt(s.median_abs_height_error_m)},
          {"max_abs_height_error_m", Opt(s.max_abs_height_error_m)},
          {"median_abs_thickness_error_m", Opt(s.median_abs_thickness_error_m)},
          {"max_abs_thickness_error_m", Opt(s.max_abs_thickness_error_m)},
          {"matches", matches},
          {"unmatched_truth", ut},
          {"unmatched_pred", up}};
}

// The measures not evaluated (and why) and the warnings, in the order found.
struct Notes {
  json not_evaluated = json::array();
  json warnings = json::array();
};

// Per point: class confusion and room scores (labels.ply against the truth cloud).
void EvaluatePoints(const EvalInput& in, const EvaluateOptions& options, json* out, Notes* notes) {
  const PointLabels* rp = in.result_points ? &*in.result_points : nullptr;
  const PointLabels* tp = in.truth_points ? &*in.truth_points : nullptr;
  if (!rp || !tp) {
    std::string why = !rp ? "no labels.ply in the result" : "no truth point cloud";
    notes->not_evaluated.push_back("points: " + why);
    notes->not_evaluated.push_back("rooms: " + why);
    return;
  }
  if (rp->count != tp->count)
    throw Error("evaluate", rp->source,
                "has " + std::to_string(rp->count) + " points but the truth cloud " + tp->source +
                    " has " + std::to_string(tp->count) +
                    " (labels.ply must hold the truth scan's points in the same order)");
  if (!rp->cls.empty() && !tp->cls.empty()) {
    try {
      (*out)["points"] = ClassificationJson(
          ScoreClassification(PointConfusion(tp->cls, rp->cls, kNumPointClasses)));
    } catch (const Error& e) {
      throw Error("evaluate", rp->source + " / " + tp->source, e.cause());
    }
  } else {
    notes->not_evaluated.push_back(std::string("points: no int 'class' field in ") +
                                   (rp->cls.empty() ? rp->source : tp->source));
  }
  if (!rp->room.empty() && !tp->room.empty()) {
    RoomScores rs = ScoreRooms(tp->room, rp->room, options.room_found_min_share);
    std::map<int32_t, double> observed;
    if (tp->xyz.size() == tp->count && tp->cls.size() == tp->count)
      observed = ObservedRoomArea(tp->xyz, tp->cls, tp->room);
    (*out)["rooms"] = internal::RoomsJson(rs, rp->room, in.truth_model ? &*in.truth_model : nullptr,
                                          in.result_model ? &*in.result_model : nullptr, observed);
    if (rs.truth_ids.empty())
      notes->warnings.push_back("rooms: the truth cloud labels no point with a room");
  } else {
    notes->not_evaluated.push_back(std::string("rooms: no int 'room' field in ") +
                                   (rp->room.empty() ? rp->source : tp->source));
  }
}

// Why the element scores cannot be had; empty when both models list elements.
std::string MissingModel(const ModelElements* rm, const ModelElements* tm) {
  if (!rm) return "no report.json in the result";
  if (!rm->has_elements) return "no 'elements' in " + rm->source;
  if (!tm) return "no truth JSON";
  if (!tm->has_elements) return "no 'elements' in " + tm->source;
  return "";
}

// Doors and windows matched, with recall over the openings the scan observed
// when the truth cloud is there to see each opening's surround.
json EvaluateOpenings(const ModelElements& tm, const ModelElements& rm, const PointLabels* tp,
                      const EvaluateOptions& options) {
  // Doors then windows together: a door beside a window limits its strips.
  std::vector<OpeningObservation> seen;
  if (tp && !tp->xyz.empty()) {
    std::vector<Opening> all = tm.doors;
    all.insert(all.end(), tm.windows.begin(), tm.windows.end());
    OpeningObservedOptions oo;
    oo.min_density_per_m2 = options.opening_observed_min_density_per_m2;
    oo.min_side_cover = options.opening_observed_min_side_cover;
    seen = ObserveOpenings(all, tm.walls, tp->xyz, tp->cls, tp->element, oo);
  }
  auto score = [&](const std::vector<Opening>& truth, const std::vector<Opening>& pred,
                   size_t first) {
    OpeningScores s =
        MatchOpenings(truth, pred, options.opening_min_iou, options.opening_max_center_dist_m,
                      &truth == &tm.windows ? options.window_ribbon_max_gap_m : 0.0);
    if (tp && !tp->xyz.empty())
      ScoreOnUnlisted(pred, &truth == &tm.windows ? PointClass::kWindow : PointClass::kDoor,
                      tp->xyz, tp->cls, tp->element, options.opening_unlisted_min_points, &s);
    if (seen.empty()) return OpeningsJson(s, truth, pred);
    const std::vector<OpeningObservation> part(seen.begin() + first,
                                               seen.begin() + first + truth.size());
    ScoreObserved(part, &s);
    json j = OpeningsJson(s, truth, pred);
    j["observation"] = ObservationJson(part, truth);
    return j;
  };
  json op = json::object();
  op["door"] = score(tm.doors, rm.doors, 0);
  op["window"] = score(tm.windows, rm.windows, tm.doors.size());
  return op;
}

// Walls by the ISPRS measures, completeness also over the observed wall parts.
json EvaluateWalls(const ModelElements& tm, const ModelElements& rm, const PointLabels* tp,
                   const EvaluateOptions& options) {
  WallScoreOptions wo;
  wo.buffer_m = options.wall_buffer_m;
  wo.cutoff_m = options.wall_accuracy_cutoff_m;
  wo.sample_step_m = options.wall_sample_step_m;
  wo.match_min_overlap = options.wall_match_min_overlap;
  wo.match_max_angle_deg = options.wall_match_max_angle_deg;
  std::optional<WallObservation> seen;
  if (tp && !tp->xyz.empty()) {
    seen.emplace();
    seen->observed = ObservedWallBins(tm.walls, tp->xyz, tp->cls,
                                      options.wall_observed_min_density_per_m2, seen->bin_m);
    if (tp->element.size() == tp->xyz.size() && tp->cls.size() == tp->xyz.size())
      for (size_t i = 0; i < tp->xyz.size(); ++i)
        if (tp->cls[i] == static_cast<int32_t>(PointClass::kWall) && tp->element[i] < 0)
          seen->unlisted_wall_points.push_back(tp->xyz[i]);
  }
  return WallsJson(ScoreWalls(tm.walls, rm.walls, wo, seen ? &*seen : nullptr), tm.walls, rm.walls,
                   wo);
}

}  // namespace

json Evaluate(const EvalInput& in, const EvaluateOptions& options) {
  options.Check();
  json out = json::object();
  out["inputs"] = in.inputs;
  out["options"] = OptionsToJson(options);
  out["points"] = nullptr;
  out["openings"] = nullptr;
  out["walls"] = nullptr;
  out["rooms"] = nullptr;
  Notes notes;
  for (const std::string& w : in.warnings) notes.warnings.push_back(w);
  EvaluatePoints(in, options, &out, &notes);

  const ModelElements* rm = in.result_model ? &*in.result_model : nullptr;
  const ModelElements* tm = in.truth_model ? &*in.truth_model : nullptr;
  const PointLabels* tp = in.truth_points ? &*in.truth_points : nullptr;
  const std::string missing_model = MissingModel(rm, tm);
  if (missing_model.empty()) {
    out["openings"] = EvaluateOpenings(*tm, *rm, tp, options);
    out["walls"] = EvaluateWalls(*tm, *rm, tp, options);
    if (tm->walls.empty()) notes.warnings.push_back("walls: the truth has no walls");
    if (rm->walls.empty()) notes.warnings.push_back("walls: the result has no walls");
    out["model_rooms"] = {{"truth_count", tm->rooms.size()}, {"pred_count", rm->rooms.size()}};
  } else {
    notes.not_evaluated.push_back("openings: " + missing_model);
    notes.not_evaluated.push_back("walls: " + missing_model);
  }
  out["not_evaluated"] = notes.not_evaluated;
  out["warnings"] = notes.warnings;
  return out;
}

}  // namespace scan2bim::eval
