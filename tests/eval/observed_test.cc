// Observed openings: the sides of a truth opening's surround seen on its host
// wall decide whether its recall counts in recall_observed; observed walls
// and rooms.
#include "scan2bim/eval/observed.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace scan2bim::eval {
namespace {

// A 6 x 2.5 m wall face (element 10) in the plane y = 0 sampled every `step`
// metres, with a 1 x 2 m hole centred at x = 0 (a doorway from the floor).
void AddWall(double step, std::vector<Eigen::Vector3d>* pts, std::vector<int32_t>* cls,
             std::vector<int32_t>* element, double y = 0.0, int32_t id = 10) {
  for (double x = -3; x <= 3; x += step)
    for (double z = 0; z <= 2.5; z += step) {
      if (std::abs(x) < 0.5 && z < 2.0) continue;
      pts->emplace_back(x, y, z);
      cls->push_back(3);
      element->push_back(id);
    }
}

Wall Face(int32_t id, double y) {
  Wall w;
  w.id = "w" + std::to_string(id);
  w.element = id;
  w.start = {-3, y};
  w.end = {3, y};
  w.bottom_z = 0;
  w.top_z = 2.5;
  return w;
}

Opening Door(double x) {
  Opening o;
  o.id = "d";
  o.center = Eigen::Vector3d(x, 0, 1.0);
  o.width = 1.0;
  o.height = 2.0;
  o.axis = Eigen::Vector2d::UnitX();
  o.element = 20;
  o.host_faces = {10};
  return o;
}

using Obs = OpeningObservation;

// Sampled every 5 cm (400 per m2) each side of the doorway is seen; every
// 20 cm (25 per m2) none is. The floor (no wall) ends it below.
TEST(ObservedOpenings, SidesFollowSampling) {
  for (double step : {0.05, 0.2}) {
    std::vector<Eigen::Vector3d> pts;
    std::vector<int32_t> cls, element;
    AddWall(step, &pts, &cls, &element);
    // Floor points in front of the wall are not its surround.
    for (double x = -3; x <= 3; x += 0.01) {
      pts.emplace_back(x, 0.1, 0.0);
      cls.push_back(1);
      element.push_back(1);
    }
    const std::vector<Obs> o = ObserveOpenings({Door(0)}, {Face(10, 0)}, pts, cls, element);
    ASSERT_EQ(o.size(), 1u);
    ASSERT_TRUE(o[0].known);
    EXPECT_EQ(o[0].cover[Obs::kSill], -1) << "step " << step;
    for (int s : {Obs::kLeft, Obs::kRight, Obs::kHead})
      EXPECT_EQ(o[0].cover[s], step < 0.1 ? 1.0 : 0.0) << "step " << step << " side " << s;
    EXPECT_EQ(o[0].Observed(), step < 0.1) << "step " << step;
  }
}

// Only the host face's own points count: another wall 12 cm behind it, seen
// densely, does not make the doorway observed (the face itself unseen), nor
// does any other truth element; without element labels it would.
TEST(ObservedOpenings, OnlyTheHostFaceCounts) {
  std::vector<Eigen::Vector3d> pts;
  std::vector<int32_t> cls, element;
  AddWall(0.05, &pts, &cls, &element, -0.12, 11);
  const std::vector<Wall> walls = {Face(10, 0), Face(11, -0.12)};
  const std::vector<Obs> o = ObserveOpenings({Door(0)}, walls, pts, cls, element);
  EXPECT_EQ(o[0].cover[Obs::kLeft], 0.0);
  EXPECT_FALSE(o[0].Observed());
  EXPECT_TRUE(ObserveOpenings({Door(0)}, walls, pts, cls, {})[0].Observed());
}

// One dense jamb is not enough (the data stops at a range limit in the
// middle of the opening); one jamb with the head and sill is (the other
// jamb hidden); a jamb at the end of its face (a corner) needs the head.
TEST(ObservedOpenings, SidesNeeded) {
  auto verdict = [](double l, double r, double h, double s) {
    Obs o;
    o.known = true;
    o.cover[Obs::kLeft] = l, o.cover[Obs::kRight] = r, o.cover[Obs::kHead] = h;
    o.cover[Obs::kSill] = s;
    return o.Observed();
  };
  EXPECT_FALSE(verdict(0, 1, 0.2, 0));   // SampleHouse Kinect window_002's case
  EXPECT_FALSE(verdict(0, 1, 1, -1));    // a door with one jamb and its head
  EXPECT_TRUE(verdict(1, 1, 0, -1));     // both jambs
  EXPECT_TRUE(verdict(0.2, 1, 1, 0.8));  // one jamb, head and sill
  EXPECT_TRUE(verdict(-1, 1, 1, -1));    // a corner, a jamb and the head
  EXPECT_FALSE(verdict(-1, 1, 0, -1));   // a corner and a jamb only
  EXPECT_TRUE(verdict(-1, -1, 0.6, 0));  // the middle of a ribbon: head seen
  EXPECT_TRUE(Obs().Observed());         // unknown: counted as observed
}

// Three windows in a row sharing 9 cm bars (a ribbon): the middle one's
// jambs are its neighbours (absent), its head and sill seen: observed.
TEST(ObservedOpenings, RibbonNeighboursEndTheJambs) {
  std::vector<Eigen::Vector3d> pts;
  std::vector<int32_t> cls, element;
  std::vector<Opening> w(3);
  for (int k = 0; k < 3; ++k) {
    w[k].id = "w" + std::to_string(k);
    w[k].center = Eigen::Vector3d(1.59 * (k - 1), 0, 1.5);
    w[k].width = 1.5, w[k].height = 1.0;
    w[k].axis = Eigen::Vector2d::UnitX();
    w[k].element = 20 + k;
    w[k].host_faces = {10};
  }
  for (double x = -3; x <= 3; x += 0.05)
    for (double z = 0; z <= 2.5; z += 0.05) {
      const bool in_ribbon = std::abs(x) < 2.34 && z > 1.0 && z < 2.0;
      const bool bar = in_ribbon && std::abs(std::abs(x) - 0.795) < 0.045;
      if (in_ribbon && !bar) continue;
      pts.emplace_back(x, 0, z);
      cls.push_back(bar ? 5 : 3);
      element.push_back(bar ? (x < 0 ? 20 : 21) : 10);
    }
  const std::vector<Obs> o = ObserveOpenings(w, {Face(10, 0)}, pts, cls, element);
  EXPECT_EQ(o[1].cover[Obs::kLeft], -1);
  EXPECT_EQ(o[1].cover[Obs::kRight], -1);
  EXPECT_EQ(o[1].cover[Obs::kHead], 1.0);
  EXPECT_TRUE(o[1].Observed());
  EXPECT_EQ(o[0].cover[Obs::kLeft], 1.0);  // the ends' outer jambs are wall
  EXPECT_TRUE(o[0].Observed() && o[2].Observed());
}

TEST(ObservedOpenings, RecallOverObservedOnly) {
  std::vector<Eigen::Vector3d> pts;
  std::vector<int32_t> cls, element;
  AddWall(0.05, &pts, &cls, &element);
  // Truth: the seen doorway and one 20 m away with no points around it.
  std::vector<Opening> truth = {Door(0), Door(20)};
  OpeningScores s = MatchOpenings(truth, {Door(0.02)}, 0.3, 0.5);
  ScoreObserved(ObserveOpenings(truth, {Face(10, 0)}, pts, cls, element), &s);
  EXPECT_EQ(s.tp, 1);
  EXPECT_NEAR(*s.recall, 0.5, 1e-12);
  EXPECT_EQ(s.observed_count, 1);
  EXPECT_EQ(s.tp_observed, 1);
  EXPECT_NEAR(*s.recall_observed, 1.0, 1e-12);
  ASSERT_EQ(s.unobserved.size(), 1u);
  EXPECT_EQ(s.unobserved[0], 1);
  // Without an axis the surround is unknown and the opening counts as observed.
  Opening no_axis = Door(20);
  no_axis.axis = Eigen::Vector2d::Zero();
  const Obs u = ObserveOpenings({no_axis}, {}, pts, cls, element)[0];
  EXPECT_FALSE(u.known);
  EXPECT_TRUE(u.Observed());
}

// Predicted doors without a match: one on an unlisted truth door (its leaf's
// points, class door without an element: a room without a station), one on
// plain wall, one on a listed door (element 20, matched elsewhere). Only the
// first counts as right; precision 1/3 -> 2/3.
TEST(ObservedOpenings, PredictionOnAnUnlistedDoorIsRight) {
  std::vector<Eigen::Vector3d> pts;
  std::vector<int32_t> cls, element;
  AddWall(0.05, &pts, &cls, &element);
  // A closed leaf 4 cm behind the face in the doorway at x = 0, no element.
  for (double x = -0.45; x <= 0.45; x += 0.05)
    for (double z = 0.05; z < 1.95; z += 0.05) {
      pts.emplace_back(x, 0.04, z);
      cls.push_back(static_cast<int32_t>(PointClass::kDoor));
      element.push_back(-1);
    }
  // The same leaf's points, but of listed door element 20, 10 m away.
  const size_t n = pts.size();
  for (size_t i = 0; i < n; ++i)
    if (element[i] == -1) {
      pts.push_back(pts[i] + Eigen::Vector3d(10, 0, 0));
      cls.push_back(cls[i]);
      element.push_back(20);
    }
  Opening on_unlisted = Door(0.02), on_wall = Door(2.2), on_listed = Door(10);
  on_unlisted.id = "a", on_wall.id = "b", on_listed.id = "c";
  const std::vector<Opening> pred = {on_unlisted, on_wall, on_listed};
  OpeningScores s = MatchOpenings({Door(30)}, pred, 0.3, 0.5);
  ASSERT_EQ(s.false_positives.size(), 3u);
  EXPECT_NEAR(*s.precision, 0.0, 1e-12);
  ScoreOnUnlisted(pred, PointClass::kDoor, pts, cls, element, 30, &s);
  ASSERT_EQ(s.on_unlisted.size(), 1u);
  EXPECT_EQ(s.on_unlisted[0], 0);
  EXPECT_EQ(s.false_positives, (std::vector<int>{1, 2}));
  EXPECT_EQ(s.fp, 2);
  EXPECT_NEAR(*s.precision, 1.0 / 3, 1e-12);
  // As a window it is wrong (class mismatch); min_points 0 turns the test off.
  OpeningScores w = MatchOpenings({Door(30)}, pred, 0.3, 0.5);
  ScoreOnUnlisted(pred, PointClass::kWindow, pts, cls, element, 30, &w);
  EXPECT_TRUE(w.on_unlisted.empty());
  OpeningScores off = MatchOpenings({Door(30)}, pred, 0.3, 0.5);
  ScoreOnUnlisted(pred, PointClass::kDoor, pts, cls, element, 0, &off);
  EXPECT_EQ(off.fp, 3);
}

// A 10 m truth wall face seen only on its first 4 m (10 cm spacing); the
// model found 3 m of it. Completeness 0.3 over the wall, 0.75 over what the
// scan observed.
TEST(ObservedWalls, CompletenessOverTheObservedPieces) {
  Wall face;
  face.id = "t";
  face.start = {0, 0};
  face.end = {10, 0};
  face.bottom_z = 0;
  face.top_z = 2.5;
  std::vector<Eigen::Vector3d> pts;
  std::vector<int32_t> cls;
  for (double x = 0.05; x < 4; x += 0.1)
    for (double z = 0.05; z < 2.5; z += 0.1) {
      pts.emplace_back(x, 0.01, z);
      cls.push_back(3);
      pts.emplace_back(x + 6, 0.3, z);  // furniture in front of the rest: not on the face
      cls.push_back(0);
    }
  WallObservation obs;
  obs.observed = ObservedWallBins({face}, pts, cls, 25.0, obs.bin_m);
  ASSERT_EQ(obs.observed.size(), 1u);
  ASSERT_EQ(obs.observed[0].size(), 40u);
  int seen = 0;
  for (char b : obs.observed[0]) seen += b;
  EXPECT_EQ(seen, 16);
  Wall model = face;
  model.id = "p";
  model.end = {3, 0};
  WallScores s = ScoreWalls({face}, {model}, {}, &obs);
  EXPECT_NEAR(*s.completeness, 0.3 + 0.01, 0.011);  // + the buffer's round end
  EXPECT_NEAR(s.observed_length_m, 4.0, 1e-6);
  EXPECT_NEAR(*s.completeness_observed, 0.75 + 0.025, 0.026);
  // Without an observation there is no observed completeness.
  EXPECT_FALSE(ScoreWalls({face}, {model}, {}).completeness_observed.has_value());
}

// A 6 x 4 m room whose floor is seen every 0.3 m on its west half only and
// whose ceiling every 0.5 m on a 1 m strip further east: the observed area
// is the 3 x 4 m half and the strip, the gaps closed, wall points ignored.
TEST(ObservedRooms, AreaOfTheSlabPartsSeen) {
  std::vector<Eigen::Vector3d> pts;
  std::vector<int32_t> cls, room;
  for (double x = 0.05; x < 3.0; x += 0.3)
    for (double y = 0.05; y < 4.0; y += 0.3) pts.emplace_back(x, y, 0.0), cls.push_back(1);
  for (double x = 4.05; x < 5.0; x += 0.5)
    for (double y = 0.05; y < 4.0; y += 0.5) pts.emplace_back(x, y, 2.6), cls.push_back(2);
  for (double x = 0.05; x < 6.0; x += 0.1) pts.emplace_back(x, 0.0, 1.0), cls.push_back(3);
  room.assign(pts.size(), 0);
  pts.emplace_back(20, 20, 0), cls.push_back(1), room.push_back(-1);  // in no room
  // Room 1: a 3 x 3 m floor seen every 0.1 m but for a 1 x 1 m desk's
  // shadow in its middle, which counts as observed.
  for (double x = 10.05; x < 13.0; x += 0.1)
    for (double y = 0.05; y < 3.0; y += 0.1)
      if (std::abs(x - 11.5) > 0.5 || std::abs(y - 1.5) > 0.5)
        pts.emplace_back(x, y, 0.0), cls.push_back(1), room.push_back(1);
  const std::map<int32_t, double> area = ObservedRoomArea(pts, cls, room);
  ASSERT_EQ(area.size(), 2u);
  EXPECT_NEAR(area.at(1), 9.0, 0.05);
  // Each part ends at its last sample's 10 cm cell: 2.8 x 4.0 m and 0.6 x
  // 3.6 m; the 1.2 m between them is no sampling gap.
  EXPECT_NEAR(area.at(0), 2.8 * 4.0 + 0.6 * 3.6, 0.05);
}

}  // namespace
}  // namespace scan2bim::eval
