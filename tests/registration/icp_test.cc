// Pairwise and multi-station registration of simulated TLS stations of one
// room: automatic, from correspondences, and failure without overlap.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <random>

#include "internal/kdtree.h"
#include "scan2bim/core/error.h"
#include "scan2bim/registration/register.h"
#include "scan2bim/sim/simulate.h"

namespace scan2bim {
namespace reg = registration::internal;
namespace {

sim::Scene Office(const Eigen::Vector3d& station) {
  sim::Scene s;
  sim::SceneRoom r;
  r.name = "office";
  r.polygon = {{0, 0}, {7, 0}, {7, 4.5}, {3, 4.5}, {3, 5.5}, {0, 5.5}};
  r.ceiling_z = 2.7;
  s.rooms.push_back(r);
  sim::SceneBox table, cupboard;
  table.min = {1.0, 1.0, 0.0};
  table.max = {2.4, 1.8, 0.75};
  cupboard.min = {6.4, 1.0, 0.0};
  cupboard.max = {6.95, 2.6, 1.9};
  s.boxes = {table, cupboard};
  sim::SceneDoor door;
  door.at = {5.0, 0.0};
  s.doors.push_back(door);
  sim::SceneWindow window;
  window.at = {0.0, 3.0};
  s.windows.push_back(window);
  sim::SceneStation st;
  st.position = station;
  s.stations.push_back(st);
  return s;
}

PointCloud Scan(const sim::Scene& scene, uint64_t seed) {
  sim::SimulateOptions o;
  o.tls_step_deg = 0.4;
  o.seed = seed;
  return sim::Simulate(scene, o).cloud;
}

void Transform(const Eigen::Matrix4d& T, PointCloud* c) {
  for (auto& p : c->points)
    p = (T.topLeftCorner<3, 3>() * p.cast<double>() + T.topRightCorner<3, 1>()).cast<float>();
  for (auto& p : c->sensor_origins)
    p = (T.topLeftCorner<3, 3>() * p.cast<double>() + T.topRightCorner<3, 1>()).cast<float>();
}

// A seeded rigid motion: any yaw, up to max_tilt_deg of tilt, metres of shift.
Eigen::Matrix4d RandomMotion(uint64_t seed, double max_tilt_deg) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const double yaw = 180 * u(rng), tilt = max_tilt_deg * std::abs(u(rng)), az = 180 * u(rng);
  const Eigen::Vector3d axis(std::cos(az * M_PI / 180), std::sin(az * M_PI / 180), 0);
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = (Eigen::AngleAxisd(tilt * M_PI / 180, axis) *
                             Eigen::AngleAxisd(yaw * M_PI / 180, Eigen::Vector3d::UnitZ()))
                                .toRotationMatrix();
  T.topRightCorner<3, 1>() = Eigen::Vector3d(5 * u(rng), 5 * u(rng), u(rng));
  return T;
}

// Rotation error (degrees) and the largest displacement error over the
// points within 6 m of the station (the room; not what is seen through the door).
void Errors(const Eigen::Matrix4d& got, const Eigen::Matrix4d& truth, const PointCloud& c,
            double* deg, double* max_m) {
  const Eigen::Matrix3d dR = got.topLeftCorner<3, 3>().transpose() * truth.topLeftCorner<3, 3>();
  *deg = Eigen::AngleAxisd(dR).angle() * 180 / M_PI;
  *max_m = 0;
  for (const auto& p : c.points) {
    if ((p - c.sensor_origins[0]).norm() > 6.0f) continue;
    const Eigen::Vector4d h(p.x(), p.y(), p.z(), 1);
    *max_m = std::max(*max_m, (got * h - truth * h).head<3>().norm());
  }
}

class TwoStations : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    a_ = new PointCloud(Scan(Office({1.6, 1.5, 1.5}), 1));
    b_ = new PointCloud(Scan(Office({5.2, 3.2, 1.3}), 2));
  }
  static void TearDownTestSuite() {
    delete a_;
    delete b_;
  }
  static PointCloud* a_;
  static PointCloud* b_;
};
PointCloud* TwoStations::a_ = nullptr;
PointCloud* TwoStations::b_ = nullptr;

TEST_F(TwoStations, AutomaticRecoversRandomMotions) {
  for (uint64_t seed : {11u, 12u, 13u}) {
    for (bool vertical : {false, true}) {
      const Eigen::Matrix4d M = RandomMotion(seed, vertical ? 0.0 : 8.0);
      PointCloud b = *b_;
      Transform(M, &b);
      RegistrationOptions o;
      o.vertical = vertical;
      const RegistrationResult r = RegisterClouds({a_, &b}, {}, o, FrameOptions());
      ASSERT_TRUE(r.ok) << r.pairs[0].reason;
      double deg, max_m;
      Errors(r.transforms[1], M.inverse(), b, &deg, &max_m);
      std::printf(
          "seed %d vertical %d: %.4f deg, %.4f m max, overlap %.3f rms %.4f conf %.3f conflict "
          "%.4f\n",
          static_cast<int>(seed), vertical, deg, max_m, r.pairs[0].overlap, r.pairs[0].rms_m,
          r.pairs[0].confidence, r.pairs[0].conflict);
      EXPECT_LT(deg, 0.2) << "seed " << seed << " vertical " << vertical;
      EXPECT_LT(max_m, 0.01) << "seed " << seed << " vertical " << vertical;
      EXPECT_GT(r.pairs[0].overlap, 0.4);
      EXPECT_LT(r.pairs[0].rms_m, 0.006);
      EXPECT_TRUE(r.transforms[0].isIdentity());
    }
  }
}

TEST_F(TwoStations, CorrespondencesThenIcp) {
  const Eigen::Matrix4d M = RandomMotion(21, 5.0);
  PointCloud b = *b_;
  Transform(M, &b);
  // Five room corners and table corners, picked with 1 cm of error.
  const std::vector<Eigen::Vector3d> marks = {
      {0, 0, 0}, {7, 0, 2.7}, {7, 4.5, 0}, {1.0, 1.0, 0.75}, {2.4, 1.8, 0.75}};
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0, 0.01);
  std::vector<PointPair> pairs;
  for (const auto& m : marks) {
    PointPair p;
    p.from = 1;
    p.to = 0;
    p.src = M.topLeftCorner<3, 3>() * m + M.topRightCorner<3, 1>() +
            Eigen::Vector3d(g(rng), g(rng), g(rng));
    p.dst = m;
    pairs.push_back(p);
  }
  const RegistrationResult r =
      RegisterClouds({a_, &b}, pairs, RegistrationOptions(), FrameOptions());
  ASSERT_TRUE(r.ok) << r.pairs[0].reason;
  EXPECT_EQ(r.pairs[0].method, "correspondences");
  double deg, max_m;
  Errors(r.transforms[1], M.inverse(), b, &deg, &max_m);
  EXPECT_LT(deg, 0.2);
  EXPECT_LT(max_m, 0.01);
  // Too few pairs is an error, not a guess.
  pairs.resize(3);
  EXPECT_THROW(RegisterClouds({a_, &b}, pairs, RegistrationOptions(), FrameOptions()), Error);
}

TEST_F(TwoStations, ThreeStationsChain) {
  PointCloud b = *b_, c = Scan(Office({4.0, 1.2, 1.6}), 3);
  const Eigen::Matrix4d Mb = RandomMotion(31, 3.0), Mc = RandomMotion(32, 3.0);
  Transform(Mb, &b);
  Transform(Mc, &c);
  const RegistrationResult r =
      RegisterClouds({a_, &b, &c}, {}, RegistrationOptions(), FrameOptions());
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(r.pairs.size(), 2u);
  EXPECT_EQ(r.pairs[1].target, "merged 0..1");
  double deg, max_m;
  Errors(r.transforms[2], Mc.inverse(), c, &deg, &max_m);
  EXPECT_LT(deg, 0.2);
  EXPECT_LT(max_m, 0.01);
  const PointCloud merged = MergeClouds({a_, &b, &c}, r.transforms, 0.05);
  EXPECT_EQ(merged.sensor_origins.size(), 3u);
  EXPECT_LT((merged.sensor_origins[2] - Eigen::Vector3f(4.0f, 1.2f, 1.6f)).norm(), 0.01);
  EXPECT_EQ(merged.int_fields.at("station").size(), merged.size());
}

TEST_F(TwoStations, NoOverlapFails) {
  // A corridor elsewhere: nothing of it is in the office.
  sim::Scene corridor;
  sim::SceneRoom r;
  r.name = "corridor";
  r.polygon = {{0, 0}, {12, 0}, {12, 1.6}, {0, 1.6}};
  r.ceiling_z = 2.4;
  corridor.rooms.push_back(r);
  sim::SceneStation st;
  st.position = {3, 0.8, 1.5};
  corridor.stations.push_back(st);
  PointCloud b = Scan(corridor, 4);
  const RegistrationResult res =
      RegisterClouds({a_, &b}, {}, RegistrationOptions(), FrameOptions());
  EXPECT_FALSE(res.ok) << "overlap " << res.pairs[0].overlap << " all " << res.pairs[0].overlap_all
                       << " rms " << res.pairs[0].rms_m << " conflict " << res.pairs[0].conflict;
  std::printf("corridor: overlap %.3f conflict %.4f\n", res.pairs[0].overlap,
              res.pairs[0].conflict);
  ASSERT_EQ(res.pairs.size(), 1u);
  EXPECT_FALSE(res.pairs[0].ok);
  EXPECT_NE(res.pairs[0].reason.find("overlap"), std::string::npos) << res.pairs[0].reason;
}

TEST(FitRigid, ExactAndDegenerate) {
  const Eigen::Matrix4d M = RandomMotion(3, 30.0);
  std::vector<Eigen::Vector3d> s = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {0, 0, 3}, {1, 1, 1}}, d;
  for (const auto& p : s) d.push_back(M.topLeftCorner<3, 3>() * p + M.topRightCorner<3, 1>());
  EXPECT_LT((FitRigid(s, d) - M).cwiseAbs().maxCoeff(), 1e-9);
  std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}};
  EXPECT_THROW(FitRigid(line, line), Error);
}

TEST(KdTree, MatchesBruteForce) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<float> u(-2, 2);
  std::vector<Eigen::Vector3f> pts(3000);
  for (auto& p : pts) p = {u(rng), u(rng), u(rng)};
  reg::KdTree tree(pts);
  std::vector<int> knn;
  for (int q = 0; q < 200; ++q) {
    const Eigen::Vector3f x(u(rng), u(rng), u(rng));
    int best = -1;
    float bd = 1e30f;
    for (size_t i = 0; i < pts.size(); ++i)
      if ((pts[i] - x).squaredNorm() < bd)
        bd = (pts[i] - x).squaredNorm(), best = static_cast<int>(i);
    float d2;
    EXPECT_EQ(tree.Nearest(x, 10.f, &d2), best);
    tree.KNearest(x, 5, &knn);
    ASSERT_EQ(knn.size(), 5u);
    EXPECT_EQ(knn[0], best);
    EXPECT_EQ(tree.Nearest(x, std::sqrt(bd) * 0.99f, &d2), -1);
  }
}

}  // namespace
}  // namespace scan2bim
