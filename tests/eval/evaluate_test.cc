// Hand-computed cases for the evaluation measures and Evaluate().
#include "scan2bim/eval/evaluate.h"

#include <gtest/gtest.h>

#include <cmath>

#include "scan2bim/core/error.h"
#include "scan2bim/core/point_cloud.h"
#include "scan2bim/eval/measures.h"

namespace scan2bim::eval {
namespace {

using nlohmann::json;

constexpr int kOther = 0, kFloor = 1, kCeiling = 2, kWall = 3, kDoor = 4, kWindow = 5;

void Append(std::vector<int32_t>* truth, std::vector<int32_t>* pred, int t, int p, int n) {
  for (int i = 0; i < n; ++i) {
    truth->push_back(t);
    pred->push_back(p);
  }
}

// ---------------------------------------------------------------- points

TEST(eval_points, PerfectPredictionScoresOne) {
  std::vector<int32_t> labels = {0, 1, 1, 2, 3, 3, 3, 4, 5, 5};
  ClassificationScores s = ScoreClassification(PointConfusion(labels, labels, kNumPointClasses));
  EXPECT_DOUBLE_EQ(*s.overall_accuracy, 1.0);
  EXPECT_DOUBLE_EQ(*s.mean_iou, 1.0);
  EXPECT_EQ(s.mean_iou_classes.size(), 6u);
  for (const ClassScore& c : s.classes) {
    EXPECT_DOUBLE_EQ(*c.precision, 1.0);
    EXPECT_DOUBLE_EQ(*c.recall, 1.0);
    EXPECT_DOUBLE_EQ(*c.f1, 1.0);
    EXPECT_DOUBLE_EQ(*c.iou, 1.0);
    EXPECT_DOUBLE_EQ(*c.specificity, 1.0);
  }
}

TEST(eval_points, KnownSwapGivesKnownMatrixAndScores) {
  std::vector<int32_t> t, p;
  Append(&t, &p, kWall, kWall, 3);
  Append(&t, &p, kWall, kDoor, 1);
  Append(&t, &p, kDoor, kDoor, 1);
  Append(&t, &p, kDoor, kWall, 1);
  ConfusionMatrix cm = PointConfusion(t, p, kNumPointClasses);
  EXPECT_EQ(cm.at(kWall, kWall), 3);
  EXPECT_EQ(cm.at(kWall, kDoor), 1);
  EXPECT_EQ(cm.at(kDoor, kDoor), 1);
  EXPECT_EQ(cm.at(kDoor, kWall), 1);
  EXPECT_EQ(cm.total(), 6);
  ClassificationScores s = ScoreClassification(cm);
  const ClassScore& wall = s.classes[kWall];
  const ClassScore& door = s.classes[kDoor];
  EXPECT_DOUBLE_EQ(*wall.precision, 0.75);
  EXPECT_DOUBLE_EQ(*wall.recall, 0.75);
  EXPECT_DOUBLE_EQ(*wall.iou, 0.6);
  EXPECT_DOUBLE_EQ(*door.precision, 0.5);
  EXPECT_DOUBLE_EQ(*door.recall, 0.5);
  EXPECT_DOUBLE_EQ(*door.f1, 0.5);
  EXPECT_NEAR(*door.iou, 1.0 / 3, 1e-12);
  EXPECT_NEAR(*s.overall_accuracy, 4.0 / 6, 1e-12);
  EXPECT_NEAR(*s.mean_iou, (0.6 + 1.0 / 3) / 2, 1e-12);
  // Absent classes have undefined scores and are not averaged.
  EXPECT_FALSE(s.classes[kFloor].precision.has_value());
  EXPECT_FALSE(s.classes[kFloor].iou.has_value());
  EXPECT_EQ(s.mean_iou_classes, (std::vector<int>{kWall, kDoor}));
}

// Table I of paper 000 (Dw, Wd, Ws, C, F, NC) gives its Table III values.
TEST(eval_points, ReproducesPaperTableThree) {
  std::vector<int32_t> t, p;
  Append(&t, &p, kDoor, kDoor, 26);
  Append(&t, &p, kDoor, kOther, 2);
  Append(&t, &p, kWindow, kWindow, 18);
  Append(&t, &p, kWindow, kOther, 2);
  Append(&t, &p, kWall, kWall, 86);
  Append(&t, &p, kWall, kOther, 4);
  Append(&t, &p, kCeiling, kCeiling, 24);
  Append(&t, &p, kFloor, kFloor, 24);
  Append(&t, &p, kOther, kDoor, 1);
  ClassificationScores s = ScoreClassification(PointConfusion(t, p, kNumPointClasses));
  EXPECT_NEAR(*s.classes[kDoor].precision, 0.9630, 5e-5);
  EXPECT_NEAR(*s.classes[kDoor].recall, 0.9286, 5e-5);
  EXPECT_NEAR(*s.classes[kDoor].accuracy, 0.9840, 5e-5);
  EXPECT_NEAR(*s.classes[kWindow].precision, 1.0, 1e-12);
  EXPECT_NEAR(*s.classes[kWindow].recall, 0.90, 1e-12);
  EXPECT_NEAR(*s.classes[kWall].recall, 0.9556, 5e-5);
  EXPECT_DOUBLE_EQ(*s.classes[kCeiling].precision, 1.0);
  EXPECT_DOUBLE_EQ(*s.classes[kFloor].recall, 1.0);
}

TEST(eval_points, RejectsBadInput) {
  EXPECT_THROW(PointConfusion({1, 2}, {1}, kNumPointClasses), Error);
  EXPECT_THROW(PointConfusion({1, 7}, {1, 1}, kNumPointClasses), Error);
  EXPECT_THROW(PointConfusion({1, -1}, {1, 1}, kNumPointClasses), Error);
}

// ---------------------------------------------------------------- walls

Wall MakeWall(const std::string& id, double x0, double y0, double x1, double y1, double top = 3.0,
              std::optional<double> thickness = std::nullopt) {
  Wall w;
  w.id = id;
  w.start = {x0, y0};
  w.end = {x1, y1};
  w.bottom_z = 0.0;
  w.top_z = top;
  w.thickness = thickness;
  return w;
}

TEST(eval_walls, PointSegmentDistance) {
  Eigen::Vector2d a(0, 0), b(10, 0);
  EXPECT_DOUBLE_EQ(PointSegmentDistance({5, 2}, a, b), 2.0);
  EXPECT_DOUBLE_EQ(PointSegmentDistance({-3, 4}, a, b), 5.0);
  EXPECT_DOUBLE_EQ(PointSegmentDistance({13, -4}, a, b), 5.0);
  EXPECT_DOUBLE_EQ(PointSegmentDistance({1, 1}, a, a), std::sqrt(2.0));
}

TEST(eval_walls, PerfectWallsScoreOne) {
  std::vector<Wall> truth = {MakeWall("a", 0, 0, 10, 0), MakeWall("b", 10, 0, 10, 5)};
  WallScores s = ScoreWalls(truth, truth, {});
  EXPECT_DOUBLE_EQ(*s.completeness, 1.0);
  EXPECT_DOUBLE_EQ(*s.correctness, 1.0);
  EXPECT_NEAR(*s.completeness_area, 1.0, 1e-12);
  EXPECT_NEAR(*s.correctness_area, 1.0, 1e-12);
  EXPECT_NEAR(*s.accuracy_m, 0.0, 1e-12);
  EXPECT_NEAR(*s.median_distance_m, 0.0, 1e-12);
  ASSERT_EQ(s.matches.size(), 2u);
  EXPECT_TRUE(s.unmatched_truth.empty());
  EXPECT_TRUE(s.unmatched_pred.empty());
  EXPECT_NEAR(*s.max_abs_length_error_m, 0.0, 1e-12);
  EXPECT_NEAR(s.truth_length_m, 15.0, 1e-9);
}

TEST(eval_walls, ShiftWithinBufferKeepsCoverageAndMeasuresDistance) {
  std::vector<Wall> truth = {MakeWall("t", 0, 0, 10, 0, 3.0, 0.15)};
  std::vector<Wall> pred = {MakeWall("p", 0, 0.05, 10, 0.05, 2.8, 0.20)};
  WallScores s = ScoreWalls(truth, pred, {});
  EXPECT_DOUBLE_EQ(*s.completeness, 1.0);
  EXPECT_DOUBLE_EQ(*s.correctness, 1.0);
  EXPECT_NEAR(*s.accuracy_m, 0.05, 1e-9);
  EXPECT_NEAR(*s.median_distance_m, 0.05, 1e-9);
  // Surface measures: 2.8 of 3.0 m of the truth height is shared.
  EXPECT_NEAR(*s.completeness_area, 2.8 / 3.0, 1e-9);
  EXPECT_NEAR(*s.correctness_area, 1.0, 1e-9);
  ASSERT_EQ(s.matches.size(), 1u);
  EXPECT_NEAR(s.matches[0].length_error_m, 0.0, 1e-9);
  EXPECT_NEAR(*s.matches[0].height_error_m, -0.2, 1e-9);
  EXPECT_NEAR(*s.matches[0].thickness_error_m, 0.05, 1e-9);
  EXPECT_NEAR(s.matches[0].mean_distance_m, 0.05, 1e-9);
  EXPECT_NEAR(*s.median_abs_height_error_m, 0.2, 1e-9);
}

TEST(eval_walls, ShiftOutsideBufferScoresZero) {
  std::vector<Wall> truth = {MakeWall("t", 0, 0, 10, 0)};
  std::vector<Wall> pred = {MakeWall("p", 0, 0.2, 10, 0.2)};
  WallScores s = ScoreWalls(truth, pred, {});
  EXPECT_DOUBLE_EQ(*s.completeness, 0.0);
  EXPECT_DOUBLE_EQ(*s.correctness, 0.0);
  EXPECT_FALSE(s.accuracy_m.has_value());  // no truth sample within the 10 cm cut-off
  EXPECT_NEAR(*s.median_distance_m, 0.2, 1e-9);
  EXPECT_TRUE(s.matches.empty());
  EXPECT_EQ(s.unmatched_truth, std::vector<int>{0});
  EXPECT_EQ(s.unmatched_pred, std::vector<int>{0});
}

TEST(eval_walls, PredictedAxisIsComparedByItsFaces) {
  // Truth: the room-side face at y = 0 of a 30 cm wall; the model gives the
  // wall's axis, 15 cm behind that face. Its faces lie at y = 0 and y = 0.3.
  std::vector<Wall> truth = {MakeWall("t", 0, 0, 10, 0, 3.0, 0.30)};
  std::vector<Wall> pred = {MakeWall("p", 0, 0.15, 10, 0.15, 3.0, 0.30)};
  WallScores s = ScoreWalls(truth, pred, {});
  EXPECT_DOUBLE_EQ(*s.completeness, 1.0);
  EXPECT_DOUBLE_EQ(*s.correctness, 1.0);
  EXPECT_NEAR(*s.accuracy_m, 0.0, 1e-9);
  ASSERT_EQ(s.matches.size(), 1u);
  EXPECT_NEAR(s.matches[0].mean_distance_m, 0.0, 1e-9);
  // Compared as lines, the axis is 15 cm off: outside the 10 cm buffer.
  WallScoreOptions lines;
  lines.pred_walls_are_axes = false;
  WallScores l = ScoreWalls(truth, pred, lines);
  EXPECT_DOUBLE_EQ(*l.completeness, 0.0);
  // A model wall without a thickness is compared as its line.
  pred[0].thickness.reset();
  EXPECT_DOUBLE_EQ(*ScoreWalls(truth, pred, {}).completeness, 0.0);
}

TEST(eval_walls, AlongShiftGivesPartialCoverage) {
  // Predicted wall slid 2 m along and 5 cm across: 8 m overlap, plus the
  // round end of the 10 cm buffer, sqrt(0.1^2 - 0.05^2) = 0.0866 m.
  std::vector<Wall> truth = {MakeWall("t", 0, 0, 10, 0)};
  std::vector<Wall> pred = {MakeWall("p", 2, 0.05, 12, 0.05)};
  WallScores s = ScoreWalls(truth, pred, {});
  const double expected = (8.0 + std::sqrt(0.01 - 0.0025)) / 10.0;
  EXPECT_NEAR(*s.completeness, expected, 0.003);
  EXPECT_NEAR(*s.correctness, expected, 0.003);
  ASSERT_EQ(s.matches.size(), 1u);
  EXPECT_NEAR(s.matches[0].overlap_m, 10 * expected, 0.03);
}

TEST(eval_walls, MissingAndExtraWalls) {
  std::vector<Wall> truth = {MakeWall("a", 0, 0, 4, 0), MakeWall("b", 4, 0, 4, 6)};
  std::vector<Wall> pred = {MakeWall("a'", 0, 0, 4, 0), MakeWall("x", 10, 10, 10, 12)};
  WallScores s = ScoreWalls(truth, pred, {});
  // 4 of 10 m, plus the first 10 cm of b that lie within the buffer of a' at the corner.
  EXPECT_NEAR(*s.completeness, 0.41, 0.003);
  EXPECT_NEAR(*s.correctness, 4.0 / 6.0, 0.003);
  ASSERT_EQ(s.matches.size(), 1u);
  EXPECT_EQ(s.matches[0].truth, 0);
  EXPECT_EQ(s.matches[0].pred, 0);
  EXPECT_EQ(s.unmatched_truth, std::vector<int>{1});
  EXPECT_EQ(s.unmatched_pred, std::vector<int>{1});
}

// A predicted wall on a real wall the truth does not list (one facing only
// rooms outside the truth) is correct where that wall's points are, not
// elsewhere; completeness is over the listed walls only.
TEST(eval_walls, UnlistedTruthWallPointsMakeAPredictionCorrect) {
  std::vector<Wall> truth = {MakeWall("a", 0, 0, 4, 0)};
  std::vector<Wall> pred = {MakeWall("a'", 0, 0, 4, 0), MakeWall("x", 10, 10, 10, 12)};
  WallObservation seen;
  seen.observed = {std::vector<char>(16, 1)};
  // Points of an unlisted wall along x = 10.03, y 10..11 (half of x), every
  // 10 cm and 0.5 m high; and three stray points far from any wall.
  for (int i = 0; i <= 10; ++i)
    for (int k = 0; k <= 6; ++k) seen.unlisted_wall_points.push_back({10.03, 10 + 0.1 * i, 0.5 * k});
  for (int i = 0; i < 3; ++i) seen.unlisted_wall_points.push_back({20.0 + i, 20.0, 1.0});
  WallScores s = ScoreWalls(truth, pred, {}, &seen);
  EXPECT_NEAR(*s.correctness, (4.0 + 1.25) / 6.0, 0.005);  // 1 m plus 0.25 m of support beyond
  EXPECT_NEAR(s.on_unlisted_walls_m, 1.25, 0.03);  // samples every 2 cm
  EXPECT_NEAR(*s.completeness, 1.0, 1e-9);
  WallScores without = ScoreWalls(truth, pred, {});
  EXPECT_NEAR(*without.correctness, 4.0 / 6.0, 0.003);
}

TEST(eval_walls, EmptySides) {
  std::vector<Wall> truth = {MakeWall("a", 0, 0, 4, 0)};
  WallScores s = ScoreWalls(truth, {}, {});
  EXPECT_DOUBLE_EQ(*s.completeness, 0.0);
  EXPECT_FALSE(s.correctness.has_value());
  EXPECT_FALSE(s.median_distance_m.has_value());
}

// ---------------------------------------------------------------- openings

Opening MakeOpening(const std::string& id, double x, double y, double z, double w, double h) {
  Opening o;
  o.id = id;
  o.center = {x, y, z};
  o.width = w;
  o.height = h;
  o.axis = {1, 0};
  return o;
}

TEST(eval_openings, RectIoU) {
  EXPECT_DOUBLE_EQ(RectIoU({0, 1, 0, 1}, {0, 1, 0, 1}), 1.0);
  EXPECT_NEAR(RectIoU({0, 1, 0, 1}, {0.5, 1.5, 0, 1}), 1.0 / 3, 1e-12);
  EXPECT_DOUBLE_EQ(RectIoU({0, 1, 0, 1}, {2, 3, 0, 1}), 0.0);
  EXPECT_NEAR(RectIoU({0, 2, 0, 2}, {0, 1, 0, 1}), 0.25, 1e-12);
}

TEST(eval_openings, IoUOnTheWallPlaneIgnoresOffsetAcrossTheWall) {
  Opening t = MakeOpening("t", 1, 0, 1, 0.9, 2);
  Opening p = MakeOpening("p", 1.05, 0.10, 1, 1.0, 2);  // 10 cm across: other wall face
  EXPECT_NEAR(OpeningIoU(t, p), 0.9, 1e-12);
  t.axis = p.axis = Eigen::Vector2d::Zero();  // no axis: full plan offset
  const double inter = (0.95 - std::hypot(0.05, 0.10)) * 2.0;
  EXPECT_NEAR(OpeningIoU(t, p), inter / (1.8 + 2.0 - inter), 1e-12);
}

TEST(eval_openings, PerfectMatch) {
  std::vector<Opening> doors = {MakeOpening("d1", 1, 0, 1, 0.9, 2),
                                MakeOpening("d2", 4, 0, 1, 0.9, 2)};
  OpeningScores s = MatchOpenings(doors, doors, 0.3, 0.5);
  EXPECT_EQ(s.tp, 2);
  EXPECT_DOUBLE_EQ(*s.precision, 1.0);
  EXPECT_DOUBLE_EQ(*s.recall, 1.0);
  EXPECT_DOUBLE_EQ(*s.f1, 1.0);
  EXPECT_DOUBLE_EQ(*s.mean_iou, 1.0);
  EXPECT_DOUBLE_EQ(*s.max_abs_width_error_m, 0.0);
}

TEST(eval_openings, OneMissingOneFalsePositive) {
  std::vector<Opening> truth = {MakeOpening("d1", 1, 0, 1.0, 0.9, 2.0),
                                MakeOpening("d2", 4, 0, 1.0, 0.9, 2.0),
                                MakeOpening("d3", 7, 0, 1.0, 0.9, 2.0)};
  std::vector<Opening> pred = {MakeOpening("p1", 1.05, 0.02, 1.0, 1.0, 2.0),
                               MakeOpening("p2", 4, 0, 1.05, 0.9, 2.1),
                               MakeOpening("p3", 9, 0, 1.0, 0.9, 2.0)};
  OpeningScores s = MatchOpenings(truth, pred, 0.3, 0.5);
  EXPECT_EQ(s.tp, 2);
  EXPECT_EQ(s.fp, 1);
  EXPECT_EQ(s.fn, 1);
  EXPECT_NEAR(*s.precision, 2.0 / 3, 1e-12);
  EXPECT_NEAR(*s.recall, 2.0 / 3, 1e-12);
  EXPECT_NEAR(*s.f1, 2.0 / 3, 1e-12);
  EXPECT_EQ(s.missed, std::vector<int>{2});
  EXPECT_EQ(s.false_positives, std::vector<int>{2});
  ASSERT_EQ(s.matches.size(), 2u);
  EXPECT_NEAR(s.matches[0].width_error_m, 0.1, 1e-12);
  EXPECT_NEAR(s.matches[0].iou, 0.9, 1e-12);
  EXPECT_NEAR(s.matches[1].height_error_m, 0.1, 1e-12);
  EXPECT_NEAR(*s.median_abs_width_error_m, 0.05, 1e-12);
  EXPECT_NEAR(*s.max_abs_width_error_m, 0.1, 1e-12);
  EXPECT_NEAR(*s.median_abs_height_error_m, 0.05, 1e-12);
  EXPECT_NEAR(*s.max_abs_height_error_m, 0.1, 1e-12);
}

TEST(eval_openings, ThresholdsAndOneToOne) {
  std::vector<Opening> truth = {MakeOpening("d1", 1, 0, 1.0, 0.9, 2.0)};
  // Two candidates for one truth door: the better one wins, the other is an FP.
  std::vector<Opening> pred = {MakeOpening("near", 1.3, 0, 1.0, 0.9, 2.0),
                               MakeOpening("best", 1.1, 0, 1.0, 0.9, 2.0)};
  OpeningScores s = MatchOpenings(truth, pred, 0.3, 0.5);
  ASSERT_EQ(s.matches.size(), 1u);
  EXPECT_EQ(s.matches[0].pred, 1);
  EXPECT_EQ(s.fp, 1);
  // IoU below the threshold: no match. Shift 0.6 m: IoU = 0.3*2 / (3.6 - 0.6) = 0.2.
  s = MatchOpenings(truth, {MakeOpening("far", 1.6, 0, 1.0, 0.9, 2.0)}, 0.3, 1.0);
  EXPECT_EQ(s.tp, 0);
  // Centre too far: no match even with a large IoU threshold relaxation.
  s = MatchOpenings(truth, {MakeOpening("up", 1, 0, 1.6, 0.9, 2.0)}, 0.3, 0.5);
  EXPECT_EQ(s.tp, 0);
  // No truth, no predictions: undefined.
  s = MatchOpenings({}, {}, 0.3, 0.5);
  EXPECT_FALSE(s.precision.has_value());
  EXPECT_FALSE(s.recall.has_value());
}

// ---------------------------------------------------------------- rooms

TEST(eval_rooms, PerfectSegmentation) {
  std::vector<int32_t> truth = {0, 0, 0, 1, 1, 2, -1};
  std::vector<int32_t> pred = {7, 7, 7, 3, 3, 9, -1};
  RoomScores s = ScoreRooms(truth, pred);
  ASSERT_EQ(s.matrix.size(), 3u);
  for (size_t t = 0; t < 3; ++t)
    for (size_t j = 0; j < 5; ++j) EXPECT_DOUBLE_EQ(s.matrix[t][j], t == j ? 1.0 : 0.0);
  EXPECT_EQ(s.found_count, 3);
  EXPECT_DOUBLE_EQ(*s.correct_share, 1.0);
  EXPECT_DOUBLE_EQ(*s.over_segmentation_share, 0.0);
  EXPECT_DOUBLE_EQ(*s.unlabelled_share, 0.0);
}

TEST(eval_rooms, SplitGoesToOverSegmentation) {
  std::vector<int32_t> t, p;
  Append(&t, &p, 0, 5, 7);
  Append(&t, &p, 0, 6, 3);   // second piece of room 0
  Append(&t, &p, 1, 7, 10);
  RoomScores s = ScoreRooms(t, p);
  ASSERT_EQ(s.truth_ids, (std::vector<int32_t>{0, 1}));
  ASSERT_EQ(s.pred_ids, (std::vector<int32_t>{5, 6, 7}));
  EXPECT_EQ(s.pred_majority, (std::vector<int>{0, 0, 1}));
  EXPECT_EQ(s.primary, (std::vector<int>{0, 2}));
  // Columns: room0, room1, over-segmentation, unlabelled.
  EXPECT_EQ(s.matrix[0], (std::vector<double>{0.7, 0.0, 0.3, 0.0}));
  EXPECT_EQ(s.matrix[1], (std::vector<double>{0.0, 1.0, 0.0, 0.0}));
  EXPECT_EQ(s.found_count, 2);
  EXPECT_DOUBLE_EQ(*s.correct_share, 17.0 / 20);
  EXPECT_DOUBLE_EQ(*s.majority_share, 1.0);
  EXPECT_DOUBLE_EQ(*s.over_segmentation_share, 3.0 / 20);
}

TEST(eval_rooms, MergeFillsTheMajorityRoomsColumn) {
  std::vector<int32_t> t, p;
  Append(&t, &p, 0, 3, 10);
  Append(&t, &p, 1, 3, 6);  // room 1 merged into room 0's segment
  RoomScores s = ScoreRooms(t, p);
  EXPECT_EQ(s.primary, (std::vector<int>{0, -1}));
  EXPECT_EQ(s.matrix[0], (std::vector<double>{1.0, 0.0, 0.0, 0.0}));
  EXPECT_EQ(s.matrix[1], (std::vector<double>{1.0, 0.0, 0.0, 0.0}));
  EXPECT_EQ(s.found, (std::vector<bool>{true, false}));
  EXPECT_EQ(s.found_count, 1);
  EXPECT_DOUBLE_EQ(*s.correct_share, 10.0 / 16);
}

TEST(eval_rooms, UnlabelledAndSmallSegmentsAndFoundThreshold) {
  std::vector<int32_t> t, p;
  Append(&t, &p, 0, 1, 4);   // primary of room 0 holds only 40 %
  Append(&t, &p, 0, 2, 3);   // an extra piece of room 0
  Append(&t, &p, 0, -1, 3);  // unlabelled
  Append(&t, &p, -1, 1, 50); // points outside truth rooms do not count
  RoomScores s = ScoreRooms(t, p);
  ASSERT_EQ(s.matrix.size(), 1u);
  EXPECT_NEAR(s.matrix[0][0], 0.4, 1e-12);
  EXPECT_NEAR(s.matrix[0][1], 0.3, 1e-12);  // over-segmentation
  EXPECT_NEAR(s.matrix[0][2], 0.3, 1e-12);  // unlabelled
  EXPECT_EQ(s.found_count, 0);
  EXPECT_NEAR(*s.unlabelled_share, 0.3, 1e-12);
  s = ScoreRooms(t, p, 0.4);
  EXPECT_EQ(s.found_count, 1);
  EXPECT_THROW(ScoreRooms({0, 1}, {0}), Error);
}

// ---------------------------------------------------------------- Evaluate()

json TruthJson() {
  return json::parse(R"({
    "scene": "two_rooms", "units": "m", "up": "z",
    "elements": [
      {"id": "w0", "index": 0, "class": "wall", "room": "a", "start": [0, 0], "end": [4, 0],
       "bottom_z": 0, "top_z": 2.6, "height": 2.6, "length": 4, "thickness": 0.15,
       "normal": [0, 1, 0], "offset": 0, "paired_with": null},
      {"id": "w1", "index": 1, "class": "wall", "room": "a", "start": [4, 0], "end": [4, 3],
       "bottom_z": 0, "top_z": 2.6, "height": 2.6, "length": 3, "thickness": 0.15},
      {"id": "d0", "index": 2, "class": "door", "host": "w0", "center": [1, 0, 1.025],
       "width": 0.9, "height": 2.05, "bottom": 0, "state": "open"},
      {"id": "win0", "index": 3, "class": "window", "host": "w1", "center": [4, 1.5, 1.5],
       "width": 1.2, "height": 1.2, "bottom": 0.9, "parts": []},
      {"id": "r0", "index": 4, "class": "room", "name": "office", "polygon": [[0,0],[4,0],[4,3],[0,3]],
       "floor_z": 0, "ceiling_z": 2.6, "height": 2.6, "area": 12, "volume": 31.2},
      {"id": "r1", "index": 5, "class": "room", "name": "hall", "polygon": [[0,3],[4,3],[4,5],[0,5]],
       "floor_z": 0, "ceiling_z": 2.6, "height": 2.6, "area": 8, "volume": 20.8},
      {"id": "f0", "index": 6, "class": "floor"}
    ]})");
}

EvalInput PerfectInput() {
  EvalInput in;
  PointLabels pts;
  pts.source = "truth.ply";
  pts.cls = {1, 1, 2, 3, 3, 3, 4, 5, 0, 0};
  pts.room = {0, 0, 0, 0, 0, 1, 1, 1, 1, -1};
  pts.count = pts.cls.size();
  in.truth_points = pts;
  pts.source = "result/labels.ply";
  pts.room = {4, 4, 4, 4, 4, 8, 8, 8, 8, -1};
  in.result_points = pts;
  in.truth_model = ElementsFromJson(TruthJson(), "truth.json");
  in.result_model = ElementsFromJson(TruthJson(), "result/report.json");
  return in;
}

TEST(eval_elements_json, ParsesWallsOpeningsRooms) {
  ModelElements m = ElementsFromJson(TruthJson(), "truth.json");
  EXPECT_TRUE(m.has_elements);
  ASSERT_EQ(m.walls.size(), 2u);
  EXPECT_EQ(m.walls[1].id, "w1");
  EXPECT_DOUBLE_EQ(m.walls[1].Length(), 3.0);
  EXPECT_DOUBLE_EQ(m.walls[1].Height(), 2.6);
  EXPECT_DOUBLE_EQ(*m.walls[0].thickness, 0.15);
  ASSERT_EQ(m.doors.size(), 1u);
  EXPECT_DOUBLE_EQ(m.doors[0].axis.x(), 1.0);
  ASSERT_EQ(m.windows.size(), 1u);
  EXPECT_DOUBLE_EQ(m.windows[0].axis.y(), 1.0);
  ASSERT_EQ(m.rooms.size(), 2u);
  EXPECT_EQ(m.rooms[1].name, "hall");
  // Planes-only reports have no elements; integer ids are accepted.
  EXPECT_FALSE(ElementsFromJson(json{{"planes", json::array()}}, "r.json").has_elements);
  ModelElements ints = ElementsFromJson(
      json::parse(R"({"elements":[{"id":3,"class":"wall","start":[0,0],"end":[1,0],"height":2}]})"),
      "r.json");
  EXPECT_EQ(ints.walls[0].id, "3");
  EXPECT_DOUBLE_EQ(ints.walls[0].top_z, 2.0);
  // The simulator names a host by the wall's element "index".
  ModelElements sim = ElementsFromJson(json::parse(R"({"elements":[
      {"id":"wall_000","index":7,"class":"wall","start":[4,0],"end":[4,3],"bottom_z":0,"top_z":2.6},
      {"id":"door_000","index":8,"class":"door","host":7,"center":[4,1.5,1.0],"width":0.9,"height":2.0}]})"),
                                       "sim.json");
  ASSERT_EQ(sim.doors.size(), 1u);
  EXPECT_DOUBLE_EQ(sim.doors[0].axis.y(), 1.0);
}

TEST(eval_elements_json, MalformedElementNamesTheFile) {
  try {
    ElementsFromJson(json::parse(R"({"elements":[{"id":"w","class":"wall","start":[0]}]})"),
                     "bad.json");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), "bad.json");
    EXPECT_NE(std::string(e.what()).find("start"), std::string::npos);
  }
}

TEST(eval_evaluate, PerfectResultScoresOneEverywhere) {
  json ev = Evaluate(PerfectInput(), {});
  ASSERT_TRUE(ev["points"].is_object());
  EXPECT_DOUBLE_EQ(ev["points"]["overall_accuracy"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(ev["points"]["mean_iou"].get<double>(), 1.0);
  for (const char* c : {"other", "floor", "ceiling", "wall", "door", "window"}) {
    EXPECT_DOUBLE_EQ(ev["points"]["per_class"][c]["precision"].get<double>(), 1.0) << c;
    EXPECT_DOUBLE_EQ(ev["points"]["per_class"][c]["recall"].get<double>(), 1.0) << c;
  }
  EXPECT_EQ(ev["points"]["confusion"][3][3].get<int>(), 3);
  for (const char* c : {"door", "window"}) {
    const json& o = ev["openings"][c];
    EXPECT_DOUBLE_EQ(o["precision"].get<double>(), 1.0) << c;
    EXPECT_DOUBLE_EQ(o["recall"].get<double>(), 1.0) << c;
    EXPECT_DOUBLE_EQ(o["f1"].get<double>(), 1.0) << c;
    EXPECT_DOUBLE_EQ(o["max_abs_width_error_m"].get<double>(), 0.0) << c;
  }
  EXPECT_DOUBLE_EQ(ev["walls"]["completeness"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(ev["walls"]["correctness"].get<double>(), 1.0);
  EXPECT_EQ(ev["walls"]["matched"].get<int>(), 2);
  const json& r = ev["rooms"];
  EXPECT_DOUBLE_EQ(r["correct_share"].get<double>(), 1.0);
  EXPECT_EQ(r["found_count"].get<int>(), 2);
  EXPECT_EQ(r["columns"], json({"office", "hall", "over_segmentation", "unlabelled"}));
  EXPECT_EQ(r["matrix"][1], json({0.0, 1.0, 0.0, 0.0}));
  EXPECT_TRUE(ev["not_evaluated"].empty());
  std::string summary = FormatSummary(ev);
  EXPECT_NE(summary.find("overall accuracy 100.0%"), std::string::npos) << summary;
  EXPECT_NE(summary.find("completeness 100.0%"), std::string::npos) << summary;
}

TEST(eval_evaluate, MismatchedPointCountsNameTheFile) {
  EvalInput in = PerfectInput();
  in.result_points->count = 9;
  in.result_points->cls.pop_back();
  try {
    Evaluate(in, {});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.stage(), "evaluate");
    EXPECT_EQ(e.file(), "result/labels.ply");
    EXPECT_NE(std::string(e.what()).find("truth.ply"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("9"), std::string::npos) << e.what();
  }
}

TEST(eval_evaluate, MissingPartsAreReportedNotScored) {
  EvalInput in = PerfectInput();
  in.result_model = ElementsFromJson(json{{"planes", json::array()}}, "result/report.json");
  in.result_points->room.clear();
  json ev = Evaluate(in, {});
  EXPECT_TRUE(ev["points"].is_object());
  EXPECT_TRUE(ev["rooms"].is_null());
  EXPECT_TRUE(ev["walls"].is_null());
  EXPECT_TRUE(ev["openings"].is_null());
  std::string reasons = ev["not_evaluated"].dump();
  EXPECT_NE(reasons.find("rooms: no int 'room' field in result/labels.ply"), std::string::npos)
      << reasons;
  EXPECT_NE(reasons.find("walls: no 'elements' in result/report.json"), std::string::npos)
      << reasons;
  EXPECT_NE(FormatSummary(ev).find("not evaluated: walls"), std::string::npos);

  EvalInput only_model;
  only_model.truth_model = in.truth_model;
  only_model.result_model = ElementsFromJson(TruthJson(), "r.json");
  ev = Evaluate(only_model, {});
  EXPECT_TRUE(ev["points"].is_null());
  EXPECT_TRUE(ev["walls"].is_object());
}

TEST(eval_options, CheckAndJson) {
  EvaluateOptions o;
  EXPECT_NO_THROW(o.Check());
  json j = Evaluate(PerfectInput(), o)["options"];
  EXPECT_DOUBLE_EQ(j["wall_buffer_m"].get<double>(), 0.10);
  EXPECT_DOUBLE_EQ(j["opening_min_iou"].get<double>(), 0.3);
  o.wall_buffer_m = -1;
  EXPECT_THROW(o.Check(), Error);
  o = {};
  o.opening_min_iou = 1.5;
  EXPECT_THROW(o.Check(), Error);
}

}  // namespace
}  // namespace scan2bim::eval
