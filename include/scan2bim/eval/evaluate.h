// `scan2bim evaluate`: scores a convert result (labels.ply + report.json)
// against the simulator's ground truth (labelled PLY + SCAN.truth.json).
// Evaluate() works on plain data; LoadEvalInput() reads the files.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "scan2bim/core/option_range.h"
#include "scan2bim/eval/measures.h"

namespace scan2bim::eval {

struct EvaluateOptions {
  double wall_buffer_m = 0.10;
  double wall_accuracy_cutoff_m = 0.10;
  double wall_sample_step_m = 0.02;
  double wall_match_min_overlap = 0.5;
  double wall_match_max_angle_deg = 20.0;
  double opening_min_iou = 0.3;
  double opening_max_center_dist_m = 0.5;
  double room_found_min_share = 0.5;
  double opening_observed_min_density_per_m2 = 100;
  double opening_observed_min_side_cover = 0.5;
  double window_ribbon_max_gap_m = 0.15;
  double wall_observed_min_density_per_m2 = 25;
  int opening_unlisted_min_points = 30;
  template <class V>
  void Visit(V& v) {
    v("wall_buffer_m", wall_buffer_m, Gt(0).Lt(kInfinity),
      "walls: buffer b for completeness/correctness, as ISPRS (metres)");
    v("wall_accuracy_cutoff_m", wall_accuracy_cutoff_m, Gt(0).Lt(kInfinity),
      "walls: distance cut-off r of the median-distance accuracy, as ISPRS (metres)");
    v("wall_sample_step_m", wall_sample_step_m, Gt(0).Lt(kInfinity),
      "walls: sample spacing along segments (metres)");
    v("wall_match_min_overlap", wall_match_min_overlap, Ge(0).Le(1),
      "walls: share of the shorter wall inside the buffer to match a pair");
    v("wall_match_max_angle_deg", wall_match_max_angle_deg, Ge(0).Le(90),
      "walls: largest angle between matched walls (degrees)");
    v("opening_min_iou", opening_min_iou, Ge(0).Le(1),
      "doors/windows: least rectangle IoU on the wall plane to match");
    v("opening_max_center_dist_m", opening_max_center_dist_m, Gt(0).Lt(kInfinity),
      "doors/windows: largest centre distance to match (metres)");
    v("opening_observed_min_density_per_m2", opening_observed_min_density_per_m2,
      Ge(0).Lt(kInfinity),
      "doors/windows: host-wall (or own) truth points per m2 for a 25 cm bin of a strip beside, "
      "above or below an opening to count as seen (100: 10 cm spacing; see eval/observed.h)");
    v("opening_observed_min_side_cover", opening_observed_min_side_cover, Ge(0).Le(1),
      "doors/windows: share of a side strip's bins seen for that side to count as seen (an "
      "opening is observed with both jambs, or one and the head and sill, seen)");
    v("window_ribbon_max_gap_m", window_ribbon_max_gap_m, Ge(0).Lt(kInfinity),
      "windows: a model window of k parts may match k truth windows in a row, adjacent within "
      "this gap or shared bar (metres; 0 = one-to-one only)");
    v("wall_observed_min_density_per_m2", wall_observed_min_density_per_m2, Ge(0).Lt(kInfinity),
      "walls: truth wall points per m2 for a 25 cm piece of a truth wall to count as observed "
      "(25: 20 cm spacing)");
    v("opening_unlisted_min_points", opening_unlisted_min_points, Ge(0),
      "doors/windows: a prediction matching no listed truth opening is right when this many "
      "truth points of its class without an element (an opening of a room without a station) "
      "lie in its rectangle (0 = off)");
    v("room_found_min_share", room_found_min_share, Ge(0).Le(1),
      "rooms: share of a truth room's points its segment must hold to count as found");
  }
  // Throws Error("evaluate", "", ...) on out-of-range values.
  void Check() const;
};

// Per-point labels of one cloud; `cls` / `room` are empty when absent.
struct PointLabels {
  std::string source;  // file, for messages
  size_t count = 0;
  std::vector<int32_t> cls;
  std::vector<int32_t> room;
  std::vector<int32_t> element;      // truth element index, -1 none (truth cloud only)
  std::vector<Eigen::Vector3d> xyz;  // file coordinates (truth cloud only)
};

// Elements of a report.json or truth JSON, in file order.
struct ModelElements {
  std::string source;
  bool has_elements = false;  // an "elements" array was present
  std::vector<Wall> walls;
  std::vector<Opening> doors;
  std::vector<Opening> windows;
  struct Room {
    std::string id, name;
    std::optional<double> area, volume, height;
  };
  std::vector<Room> rooms;
};

struct EvalInput {
  std::optional<PointLabels> result_points;          // labels.ply
  std::optional<PointLabels> truth_points;           // truth PLY
  std::optional<ModelElements> result_model;         // report.json
  std::optional<ModelElements> truth_model;          // SCAN.truth.json
  nlohmann::json inputs = nlohmann::json::object();  // file names, echoed in the output
  std::vector<std::string> warnings;
};

// Parses the "elements" array of a report or truth JSON (walls, doors,
// windows, rooms; other classes are ignored). Openings take their wall axis
// from their "host" wall (matched by "id", else by the wall's "index" as the simulator
// writes it). Throws Error("evaluate", source, ...) on malformed
// elements.
ModelElements ElementsFromJson(const nlohmann::json& j, const std::string& source);

// Scores everything both sides provide. The output object has
//   "inputs", "options", "points", "openings", "walls", "rooms" (each null
//   when not evaluated), "not_evaluated" [reasons], "warnings".
// Throws Error("evaluate", result file, ...) when the point counts differ.
nlohmann::json Evaluate(const EvalInput& input, const EvaluateOptions& options);

// A readable multi-line summary of an Evaluate() result.
std::string FormatSummary(const nlohmann::json& evaluation);

// Reads RESULT_DIR/labels.ply and RESULT_DIR/report.json (either may be
// missing, not both) and the truth files: PLY/other clouds and/or JSON; for a
// truth cloud SCAN.ply the file SCAN.truth.json beside it is picked up unless
// a JSON was given. Throws Error("evaluate", path, ...).
EvalInput LoadEvalInput(const std::string& result_dir, const std::vector<std::string>& truth_paths);

// LoadEvalInput + Evaluate + atomic write of the JSON to output_path
// (RESULT_DIR/evaluation.json when empty). Returns the evaluation.
nlohmann::json EvaluateFiles(const std::string& result_dir,
                             const std::vector<std::string>& truth_paths,
                             const EvaluateOptions& options, std::string output_path = "");

}  // namespace scan2bim::eval
