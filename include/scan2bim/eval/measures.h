// The individual evaluation measures of `scan2bim evaluate`, each a pure
// function on plain data so that tests can call them directly:
//  - per-point classification: confusion matrix and per-class scores as in
//    Tables I-III of the Kinect semantic modelling paper (000);
//  - walls as 2D segments with a height: completeness, correctness and
//    accuracy as in the ISPRS indoor modelling benchmark (buffer b, cut-off r);
//  - doors and windows: one-to-one matching of opening rectangles;
//  - rooms: the row-normalised room confusion matrix with an
//    over-segmentation column of the room segmentation paper (002, Tables 2-3).
// Undefined ratios (0/0) are std::nullopt and become JSON null.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace scan2bim::eval {

// ---------------------------------------------------------------- points

// counts[t * num_classes + p]: points of truth class t predicted as p.
struct ConfusionMatrix {
  int num_classes = 0;
  std::vector<int64_t> counts;
  int64_t at(int truth, int pred) const { return counts[truth * num_classes + pred]; }
  int64_t total() const;
};

// Both vectors hold class ids in [0, num_classes) and have the same length;
// throws Error("evaluate", "", ...) otherwise.
ConfusionMatrix PointConfusion(const std::vector<int32_t>& truth, const std::vector<int32_t>& pred,
                               int num_classes);

struct ClassScore {
  int64_t tp = 0, fp = 0, fn = 0, tn = 0;
  std::optional<double> precision;    // tp / (tp + fp)
  std::optional<double> recall;       // tp / (tp + fn)
  std::optional<double> f1;           // harmonic mean of precision and recall
  std::optional<double> iou;          // tp / (tp + fp + fn)
  std::optional<double> specificity;  // tn / (tn + fp)
  std::optional<double> accuracy;     // (tp + tn) / N (one-vs-rest, paper 000 Table III)
  bool present() const { return tp + fp + fn > 0; }  // in truth or prediction
};

struct ClassificationScores {
  ConfusionMatrix confusion;
  std::vector<ClassScore> classes;         // one per class id
  std::optional<double> overall_accuracy;  // trace / N
  std::optional<double> mean_iou;          // over classes present()
  std::vector<int> mean_iou_classes;       // the classes averaged
};

ClassificationScores ScoreClassification(const ConfusionMatrix& confusion);

// ---------------------------------------------------------------- walls

// A wall as a 2D segment (plan view) with its vertical extent.
struct Wall {
  std::string id;
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  Eigen::Vector2d end = Eigen::Vector2d::Zero();
  double bottom_z = 0.0;
  double top_z = 0.0;               // top_z <= bottom_z: height unknown
  std::optional<double> thickness;  // metres, when known
  // The room-side face length when the model gives it (axis lengths run
  // junction to junction, a wall thickness longer than the faces truth lists).
  std::optional<double> face_length;
  int element = -1;  // the truth's element "index" (its points' element label), -1 unknown
  double Length() const { return (end - start).norm(); }
  double FaceLength() const { return face_length.value_or(Length()); }
  double Height() const { return top_z - bottom_z; }
  bool HasHeight() const { return top_z > bottom_z; }
};

struct WallScoreOptions {
  double buffer_m = 0.10;          // b: a sample is covered within this distance
  double cutoff_m = 0.10;          // r: accuracy uses distances up to this value
  double sample_step_m = 0.02;     // spacing of the samples along each segment
  double match_min_overlap = 0.5;  // share of the shorter wall that must be covered
  double match_max_angle_deg = 20.0;
  // Truth walls are the faces seen from the rooms (the simulator's truth); a
  // predicted wall is the axis of a solid, so its two faces (axis +- thickness/2)
  // are what is compared. Off: both sides compared as given.
  bool pred_walls_are_axes = true;
};

// Distance from p to the segment [a, b] (a point when a == b).
double PointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b);

// One matched truth/predicted wall pair; errors are predicted minus truth.
struct WallMatch {
  int truth = -1, pred = -1;  // indices into the input vectors
  double overlap_m = 0.0;     // truth length within the buffer of the predicted wall
  double angle_deg = 0.0;
  double mean_distance_m = 0.0;  // truth samples of the overlap to the predicted wall
  double length_error_m = 0.0;
  std::optional<double> height_error_m;
  std::optional<double> thickness_error_m;
};

struct WallScores {
  int truth_count = 0, pred_count = 0;
  double truth_length_m = 0.0, pred_length_m = 0.0;
  // Plan (length-weighted) measures.
  std::optional<double>
      completeness;  // truth length within b of some predicted wall / truth length
  std::optional<double>
      correctness;  // predicted length within b of some truth wall / predicted length
  // Completeness over the truth wall pieces the scan observed, and their length.
  std::optional<double> completeness_observed;
  double observed_length_m = 0.0;
  // Predicted length counted correct because it lies on unlisted truth wall points.
  double on_unlisted_walls_m = 0.0;
  // Surface (length x height) measures, ISPRS style: a sample covers the part
  // of its height shared with walls within b. Null when some wall has no height.
  std::optional<double> completeness_area;
  std::optional<double> correctness_area;
  // ISPRS accuracy: median distance of truth samples to the nearest predicted
  // wall, over the samples closer than r.
  std::optional<double> accuracy_m;
  // Median distance of predicted samples to the nearest truth wall (all samples).
  std::optional<double> median_distance_m;
  std::vector<WallMatch> matches;
  std::vector<int> unmatched_truth, unmatched_pred;
  std::optional<double> median_abs_length_error_m, max_abs_length_error_m;
  std::optional<double> median_abs_height_error_m, max_abs_height_error_m;
  std::optional<double> median_abs_thickness_error_m, max_abs_thickness_error_m;
};

// Which pieces of each truth wall the scan observed (eval/observed.h).
struct WallObservation {
  double bin_m = 0.25;                      // piece length along the wall
  std::vector<std::vector<char>> observed;  // per truth wall, per piece
  // Truth wall points of walls the truth does not list (the simulator lists
  // the faces towards the rooms in its truth; an IFC wall facing only other
  // rooms keeps its class but no element): a predicted face on them lies on
  // a real wall, so correctness counts it.
  std::vector<Eigen::Vector3d> unlisted_wall_points;
};

// With `observation`, also the completeness over the observed pieces.
WallScores ScoreWalls(const std::vector<Wall>& truth, const std::vector<Wall>& pred,
                      const WallScoreOptions& options,
                      const WallObservation* observation = nullptr);

// ---------------------------------------------------------------- openings

// A door or window: a vertical rectangle of width x height centred on `center`,
// lying in its host wall plane; `axis` is the unit plan direction of the host
// wall (zero when unknown).
struct Opening {
  std::string id;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double width = 0.0;
  double height = 0.0;
  Eigen::Vector2d axis = Eigen::Vector2d::Zero();
  int element = -1;             // the truth's element "index" (its own points' label), -1 unknown
  std::vector<int> host_faces;  // truth wall elements it cuts ("cuts", else "host"), host first
  int parts = 1;                // a window's panes ("parts": mullions + 1)
};

// Axis-aligned rectangle in wall-plane coordinates (u along the wall, z up).
struct Rect {
  double u0 = 0, u1 = 0, z0 = 0, z1 = 0;
  double Area() const;
};
double RectIoU(const Rect& a, const Rect& b);

// IoU of the two rectangles on the truth opening's wall plane (the predicted
// axis when the truth one is unknown; with neither, the full plan distance of
// the centres is taken as the offset along the wall).
double OpeningIoU(const Opening& truth, const Opening& pred);

struct OpeningMatch {
  int truth = -1, pred = -1;
  double iou = 0.0;
  double center_distance_m = 0.0;
  double width_error_m = 0.0;  // predicted minus truth
  double height_error_m = 0.0;
  int ribbon = 1;  // > 1: one of the `ribbon` truth windows a window of as many parts matched
};

struct OpeningScores {
  int truth_count = 0, pred_count = 0;
  int tp = 0, fp = 0, fn = 0;
  std::optional<double> precision, recall, f1;
  std::vector<OpeningMatch> matches;
  std::vector<int> missed;           // truth indices without a match
  std::vector<int> false_positives;  // predicted indices without a match (nor on_unlisted)
  // Predicted indices without a match lying on a truth opening the truth does
  // not list (counted right: see ScoreOnUnlisted in observed.h).
  std::vector<int> on_unlisted;
  std::optional<double> median_abs_width_error_m, max_abs_width_error_m;
  std::optional<double> median_abs_height_error_m, max_abs_height_error_m;
  std::optional<double> mean_iou;  // over matches
  // Over the truth openings the scan observed (see observed.h); -1 / empty
  // when not scored.
  int observed_count = -1, tp_observed = 0;
  std::optional<double> recall_observed;
  std::vector<int> unobserved;  // truth indices
};

// tp, fp and fn from the matches, missed and false positives; precision over
// the predictions (pred_count - fp), recall over the truth, and f1.
void SetOpeningRates(OpeningScores* s);

// Greedy one-to-one matching by decreasing IoU among pairs with
// IoU >= min_iou and centre distance <= max_center_dist_m (one class at a
// time); with ribbon_max_gap_m > 0, then MatchRibbons.
OpeningScores MatchOpenings(const std::vector<Opening>& truth, const std::vector<Opening>& pred,
                            double min_iou, double max_center_dist_m,
                            double ribbon_max_gap_m = 0.0);

// A predicted window of k >= 2 parts (panes between mullions) matched to k
// truth windows in a row: parallel, on its wall plane, adjacent (gaps or
// shared bars up to max_gap_m, sills and heads within it), whose union
// rectangle passes the single-window rule against it (IoU >= min_iou,
// centre within max_center_dist_m). Three IfcWindows sharing their jamb bars
// are geometrically one window with two mullions: a detector cannot tell
// them apart, and the part count says it saw the three panes. Only exactly k
// (a wide window of one part matches one truth window at most), among truth
// windows unmatched or matched to that prediction, when the union's IoU
// beats its single match. Each member gets a match with the union's errors.
void MatchRibbons(const std::vector<Opening>& truth, const std::vector<Opening>& pred,
                  double min_iou, double max_center_dist_m, double max_gap_m,
                  std::vector<OpeningMatch>* matches);

// ---------------------------------------------------------------- rooms

// Room segmentation scored from per-point room labels (-1: none).
//  - Each predicted room gets the truth room holding most of its points
//    (its majority; truth -1 points do not vote).
//  - The predicted room with the most points of truth room t among those whose
//    majority is t is t's primary segment and fills column t.
//  - Every other predicted room is an extra segment of its majority room:
//    its points go to the "over-segmentation" column, as the pieces of the
//    split corridor in paper 002 Table 3.
//  - Predicted -1 goes to the "unlabelled" column.
// Rows are truth rooms (points with truth -1 are ignored), normalised to 1.
struct RoomScores {
  std::vector<int32_t> truth_ids;  // distinct truth labels >= 0, ascending
  std::vector<int32_t> pred_ids;   // distinct predicted labels >= 0, ascending
  // counts[t][p], p < pred_ids.size(); the last column counts predicted -1.
  std::vector<std::vector<int64_t>> counts;
  std::vector<int> pred_majority;  // per predicted room: truth row index, -1 none
  std::vector<int> primary;        // per truth room: predicted column index, -1 none
  std::vector<int64_t> row_totals;
  // matrix[t]: truth_ids.size() room columns, then over-segmentation, then unlabelled.
  std::vector<std::vector<double>> matrix;
  std::vector<bool> found;  // primary covers >= found_min_share of the row
  int found_count = 0;
  std::optional<double> correct_share;   // points in the primary segment of their room
  std::optional<double> majority_share;  // points in any segment whose majority is their room
  std::optional<double> over_segmentation_share;
  std::optional<double> unlabelled_share;
};

// Throws Error("evaluate", "", ...) when the sizes differ.
RoomScores ScoreRooms(const std::vector<int32_t>& truth_room, const std::vector<int32_t>& pred_room,
                      double found_min_share = 0.5);

// ---------------------------------------------------------------- helpers

std::optional<double> Median(std::vector<double> values);
std::optional<double> MaxAbs(const std::vector<double>& values);

}  // namespace scan2bim::eval
