// The sensor-origin check: real single viewpoints are kept, default
// viewpoints of merged clouds are dropped (simulated and real scans).
#include "scan2bim/stages/sensor_origins.h"

#include <gtest/gtest.h>

#include "pipeline/pipeline_test_util.h"
#include "scan2bim/core/error.h"
#include "scan2bim/formats/read_cloud.h"
#include "scan2bim/sim/scene.h"
#include "scan2bim/sim/simulate.h"
#include "test_util.h"

namespace scan2bim {
namespace {

PointCloud Apartment() {
  sim::SimulateOptions so;
  so.tls_step_deg = 0.6;
  return sim::Simulate(sim::LoadScene(std::string(SCAN2BIM_SOURCE_DIR) + "/samples/apartment.json"),
                       so)
      .cloud;
}

TEST(SensorOrigins, StationsOfASimulatedScanAreKept) {
  const PointCloud c = Apartment();
  ASSERT_EQ(c.sensor_origins.size(), 5u);
  const OriginCheck r = CheckSensorOrigins(c, OriginCheckOptions());
  for (size_t k = 0; k < 5; ++k) {
    EXPECT_TRUE(r.keep[k]) << k;
    EXPECT_LT(r.hidden_ratio[k], 0.005) << k;
  }
  EXPECT_TRUE(r.reason.empty());
}

// The five stations merged under one default viewpoint (what a PCD writer
// leaves): most points are not seen from there.
TEST(SensorOrigins, DefaultViewpointOfAMergedCloudIsDropped) {
  PointCloud c = Apartment();
  c.sensor_origins = {Eigen::Vector3f(2.6f, 2.1f, 1.5f) - c.offset.cast<float>()};
  c.origin_index.clear();
  const OriginCheck r = CheckSensorOrigins(c, OriginCheckOptions());
  ASSERT_EQ(r.keep.size(), 1u);
  EXPECT_FALSE(r.keep[0]);
  EXPECT_GT(r.hidden_ratio[0], 0.1);
  EXPECT_FALSE(r.reason.empty());
  const PointCloud d = DropSensorOrigins(c, r);
  EXPECT_TRUE(d.sensor_origins.empty());
  EXPECT_EQ(d.OriginOf(0), nullptr);
  EXPECT_EQ(d.size(), c.size());
}

TEST(SensorOrigins, OnlyTheWrongOneOfSeveralIsDropped) {
  PointCloud c = Apartment();
  c.sensor_origins[2] = c.sensor_origins[3];  // the corridor's points given the bedroom's station
  const OriginCheck r = CheckSensorOrigins(c, OriginCheckOptions());
  for (size_t k = 0; k < 5; ++k) EXPECT_EQ(r.keep[k] != 0, k != 2) << k;
  const PointCloud d = DropSensorOrigins(c, r);
  ASSERT_EQ(d.sensor_origins.size(), 4u);
  const auto& station = c.int_fields.at("station");
  for (size_t i = 0; i < c.size(); i += 997) {
    if (station[i] == 2) {
      EXPECT_EQ(d.OriginOf(i), nullptr);
    } else if (station[i] == 3) {
      ASSERT_NE(d.OriginOf(i), nullptr);
      EXPECT_EQ(*d.OriginOf(i), c.sensor_origins[3]);
    }
  }
}

TEST(SensorOrigins, OptionsCheck) {
  OriginCheckOptions o;
  EXPECT_NO_THROW(o.Check());
  o.origin_bin_deg = 0;
  EXPECT_THROW(o.Check(), Error);
}

// PCL's room scans were taken from their VIEWPOINT; TUM's ground-truth rooms
// are merged from many and keep PCL's default viewpoint.
TEST(SensorOrigins, RealScans) {
  const std::string single = testing::RealData("pcl_room_scans/room_scan1.pcd");
  const std::string merged = testing::RealData("tum_office_rooms/room1_gt_fine.pcd");
  if (single.empty() || merged.empty()) GTEST_SKIP() << "real scans not found";
  EXPECT_TRUE(CheckSensorOrigins(ReadPointCloud(single), OriginCheckOptions()).keep[0]);
  EXPECT_FALSE(CheckSensorOrigins(ReadPointCloud(merged), OriginCheckOptions()).keep[0]);
}

}  // namespace
}  // namespace scan2bim
