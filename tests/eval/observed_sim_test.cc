// Observed openings on scans by the project's simulator: a window beyond a
// Kinect sweep's range with only its near jamb seen is not observed, one
// seen with its surround is; TLS sees both, and a closed door.
#include <gtest/gtest.h>

#include "scan2bim/eval/evaluate.h"
#include "scan2bim/eval/observed.h"
#include "scan2bim/sim/simulate.h"

namespace scan2bim::eval {
namespace {

using Obs = OpeningObservation;

struct Scan {
  ModelElements truth;
  std::vector<Eigen::Vector3d> xyz;
  std::vector<int32_t> cls, element;
};

Scan ScanOf(const sim::Scene& scene, const sim::SimulateOptions& options) {
  const sim::SimulateResult r = sim::Simulate(scene, options);
  Scan s;
  s.truth = ElementsFromJson(r.truth, "truth");
  for (const Eigen::Vector3f& p : r.cloud.points)
    s.xyz.push_back(p.cast<double>() + r.cloud.offset);
  s.cls = r.cloud.int_fields.at("class");
  s.element = r.cloud.int_fields.at("element");
  return s;
}

// The rule before: wall / door / window points of any element within 0.4 m
// of the plane on the 0.5 m strips beside and above, per m2 of the strips.
double RingDensity(const Scan& s, const Opening& o) {
  const Eigen::Vector2d u = o.axis.normalized(), n(-u.y(), u.x());
  const double hw = o.width / 2, z0 = o.center.z() - o.height / 2 + 0.05;
  const double z1 = o.center.z() + o.height / 2;
  int count = 0;
  for (size_t i = 0; i < s.xyz.size(); ++i) {
    const Eigen::Vector2d d = s.xyz[i].head<2>() - o.center.head<2>();
    const double du = std::abs(d.dot(u)), z = s.xyz[i].z();
    if (s.cls[i] < 3 || std::abs(d.dot(n)) > 0.4 || du > hw + 0.5 || z < z0 || z > z1 + 0.5)
      continue;
    count += !(du < hw && z < z1);
  }
  return count / (2 * 0.5 * (z1 - z0) + (o.width + 1.0) * 0.5);
}

std::vector<Obs> Observe(const Scan& s, const std::vector<Opening>& openings) {
  return ObserveOpenings(openings, s.truth.walls, s.xyz, s.cls, s.element);
}

// A 12 x 4 m room scanned from x = 1 m: window "near" on the north wall
// 1.4 m from the station, window "far" on the south wall from x = 5.8 to
// 7.0 m: the sweep (4.5 m depth, up to 5.6 m off its axis) sees the wall
// up to x = 6.15 m, its near jamb but not its far one nor most of its sill;
// a door in the west wall beside the station.
sim::Scene LongRoom(sim::DoorState door) {
  sim::Scene s;
  sim::SceneRoom r;
  r.name = "long";
  r.polygon = {{0, 0}, {12, 0}, {12, 4}, {0, 4}};
  r.ceiling_z = 2.7;
  s.rooms.push_back(r);
  sim::SceneWindow near_w, far_w;
  near_w.at = {2.0, 4};
  far_w.at = {6.4, 0};
  s.windows = {near_w, far_w};
  sim::SceneDoor d;
  d.at = {0, 2.6};
  d.state = door;
  s.doors.push_back(d);
  sim::SceneStation st;
  st.position = {1.0, 2.0, 1.4};
  s.stations.push_back(st);
  return s;
}

int WindowAt(const Scan& s, double x) {
  for (size_t i = 0; i < s.truth.windows.size(); ++i)
    if (std::abs(s.truth.windows[i].center.x() - x) < 0.1) return static_cast<int>(i);
  return -1;
}

TEST(ObservedOpeningsSim, KinectWindowBeyondRangeIsNotObserved) {
  sim::SimulateOptions o;
  o.sensor = "kinect";
  o.kinect_pixel_stride = 4;
  const Scan s = ScanOf(LongRoom(sim::DoorState::kOpen), o);
  ASSERT_EQ(s.truth.windows.size(), 2u);
  const int near_w = WindowAt(s, 2.0), far_w = WindowAt(s, 6.4);
  ASSERT_GE(near_w, 0);
  ASSERT_GE(far_w, 0);
  const std::vector<Obs> w = Observe(s, s.truth.windows);
  // The far window: its near jamb dense, the far jamb, head and sill not.
  const Obs& f = w[far_w];
  ASSERT_TRUE(f.known);
  const int near_jamb = s.truth.windows[far_w].axis.x() > 0 ? Obs::kLeft : Obs::kRight;
  const int far_jamb = near_jamb == Obs::kLeft ? Obs::kRight : Obs::kLeft;
  EXPECT_GE(f.cover[near_jamb], 0.9);
  EXPECT_EQ(f.cover[far_jamb], 0.0);
  EXPECT_LT(f.cover[Obs::kSill], 0.5);
  EXPECT_LT(f.cover[Obs::kHead], 0.5);
  EXPECT_FALSE(f.Observed());
  // The old ring density called it observed (the near jamb alone is dense).
  EXPECT_GE(RingDensity(s, s.truth.windows[far_w]), 100);
  // The near window: every side seen.
  for (int side = 0; side < 4; ++side) EXPECT_GE(w[near_w].cover[side], 0.9) << side;
  EXPECT_TRUE(w[near_w].Observed());
  // The door beside the station: both jambs and the head; no sill (the floor).
  const std::vector<Obs> d = Observe(s, s.truth.doors);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].cover[Obs::kSill], -1);
  EXPECT_TRUE(d[0].Observed());
  // Recall over the observed windows: the near one only.
  OpeningScores sc = MatchOpenings(s.truth.windows, {s.truth.windows[near_w]}, 0.3, 0.5);
  ScoreObserved(w, &sc);
  EXPECT_EQ(sc.observed_count, 1);
  EXPECT_EQ(sc.tp_observed, 1);
  ASSERT_EQ(sc.unobserved.size(), 1u);
  EXPECT_EQ(sc.unobserved[0], far_w);
}

// TLS at 1 deg has no range limit here: both windows are observed, and the
// closed door (its leaf the door's own points, inside the jambs' band).
TEST(ObservedOpeningsSim, TlsSeesBothWindowsAndTheClosedDoor) {
  sim::SimulateOptions o;
  o.tls_step_deg = 0.25;
  const Scan s = ScanOf(LongRoom(sim::DoorState::kClosed), o);
  const std::vector<Obs> w = Observe(s, s.truth.windows);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_TRUE(w[0].Observed());
  EXPECT_TRUE(w[1].Observed());
  const std::vector<Obs> d = Observe(s, s.truth.doors);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_TRUE(d[0].Observed());
}

}  // namespace
}  // namespace scan2bim::eval
