// Observed openings: the ring density around a truth opening decides whether
// its recall counts in recall_observed.
#include "scan2bim/eval/observed.h"

#include <gtest/gtest.h>

#include <cmath>

namespace scan2bim::eval {
namespace {

// A 6 x 2.5 m wall in the plane y = 0 sampled every `step` metres, with a
// 1 x 2 m hole centred at x = 0 (a doorway from the floor).
void AddWall(double step, std::vector<Eigen::Vector3d>* pts, std::vector<int32_t>* cls) {
  for (double x = -3; x <= 3; x += step)
    for (double z = 0; z <= 2.5; z += step) {
      if (std::abs(x) < 0.5 && z < 2.0) continue;
      pts->emplace_back(x, 0.0, z);
      cls->push_back(3);
    }
}

Opening Door(double x) {
  Opening o;
  o.id = "d";
  o.center = Eigen::Vector3d(x, 0, 1.0);
  o.width = 1.0;
  o.height = 2.0;
  o.axis = Eigen::Vector2d::UnitX();
  return o;
}

TEST(ObservedOpenings, RingDensityFollowsSampling) {
  for (double step : {0.05, 0.2}) {
    std::vector<Eigen::Vector3d> pts;
    std::vector<int32_t> cls;
    AddWall(step, &pts, &cls);
    // Floor points in front of the wall are not frame: they must not count.
    for (double x = -3; x <= 3; x += 0.02) {
      pts.emplace_back(x, 0.1, 0.0);
      cls.push_back(1);
    }
    std::vector<double> d = OpeningRingDensity({Door(0)}, pts, cls);
    ASSERT_EQ(d.size(), 1u);
    EXPECT_NEAR(d[0], 1 / (step * step), 0.25 / (step * step)) << "step " << step;
  }
}

TEST(ObservedOpenings, RecallOverObservedOnly) {
  std::vector<Eigen::Vector3d> pts;
  std::vector<int32_t> cls;
  AddWall(0.05, &pts, &cls);
  // Truth: the seen doorway and one 20 m away with no points around it.
  std::vector<Opening> truth = {Door(0), Door(20)};
  OpeningScores s = MatchOpenings(truth, {Door(0.02)}, 0.3, 0.5);
  ScoreObserved(OpeningRingDensity(truth, pts, cls), 100, &s);
  EXPECT_EQ(s.tp, 1);
  EXPECT_NEAR(*s.recall, 0.5, 1e-12);
  EXPECT_EQ(s.observed_count, 1);
  EXPECT_EQ(s.tp_observed, 1);
  EXPECT_NEAR(*s.recall_observed, 1.0, 1e-12);
  ASSERT_EQ(s.unobserved.size(), 1u);
  EXPECT_EQ(s.unobserved[0], 1);
  // Without an axis the density is unknown and the opening counts as observed.
  Opening no_axis = Door(20);
  no_axis.axis = Eigen::Vector2d::Zero();
  EXPECT_LT(OpeningRingDensity({no_axis}, pts, cls)[0], 0);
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
