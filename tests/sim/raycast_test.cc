// The fast traversal agrees with CGAL's own first-hit query.
#include <gtest/gtest.h>

#include <random>

#include "internal/raycast.h"
#include "internal/scene_mesh.h"
#include "sim/sim_test_util.h"

namespace scan2bim::sim::internal {
namespace {

TEST(sim_raycast, AgreesWithCgalReference) {
  Scene scene = testing::BoxRoom();
  SceneModel model = BuildSceneModel(scene);
  RayCaster caster(model.triangles);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  size_t hits = 0, same = 0;
  for (int i = 0; i < 20000; ++i) {
    Eigen::Vector3d o(2.5 + 0.5 * g(rng), 2 + 0.5 * g(rng), 1.5 + 0.3 * g(rng));
    Eigen::Vector3d d(g(rng), g(rng), g(rng));
    d.normalize();
    RayHit a, b;
    bool ha = caster.Cast(o, d, 100, &a), hb = caster.CastReference(o, d, 100, &b);
    ASSERT_EQ(ha, hb);
    if (!ha) continue;
    ++hits;
    EXPECT_NEAR(a.t, b.t, 1e-6);
    if (a.triangle == b.triangle) ++same;
  }
  EXPECT_GT(hits, 19000u);
  // Different triangles only where two meet along an edge at the same distance.
  EXPECT_GT(same, hits * 99 / 100);
}

TEST(sim_raycast, RangeLimitAndAxisAlignedRays) {
  Scene scene = testing::BoxRoom();
  SceneModel model = BuildSceneModel(scene);
  RayCaster caster(model.triangles);
  RayHit h;
  ASSERT_TRUE(caster.Cast({2.5, 2, 1.5}, {0, 0, -1}, 10, &h));
  EXPECT_NEAR(h.t, 1.5, 1e-12);
  EXPECT_EQ(model.triangles[h.triangle].cls, 1);
  ASSERT_TRUE(caster.Cast({2.5, 2, 1.5}, {0, 1, 0}, 10, &h));
  EXPECT_NEAR(h.t, 2.0, 1e-12);
  EXPECT_FALSE(caster.Cast({2.5, 2, 1.5}, {0, 1, 0}, 1.9, &h));
  ASSERT_TRUE(caster.Cast({2.5, 2, 1.5}, {-1, 0, 0}, 10, &h));
  EXPECT_NEAR(h.t, 2.5, 1e-12);
}

}  // namespace
}  // namespace scan2bim::sim::internal
