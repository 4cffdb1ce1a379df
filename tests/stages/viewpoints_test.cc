// Virtual viewpoints: a simulated scan with its stations removed must get
// viewpoints in every room and the same normal orientation as with the real
// stations; rooms and walls must not leak through them.
#include "scan2bim/stages/viewpoints.h"

#include <gtest/gtest.h>

#include <map>
#include <memory>

#include "scan2bim/core/error.h"
#include "scan2bim/sim/scene.h"
#include "scan2bim/sim/simulate.h"
#include "scan2bim/stages/preprocess.h"

namespace scan2bim {
namespace {

struct Scan {
  PointCloud with, without;
  nlohmann::json truth;
};

const Scan& Simulated(const std::string& sample, double step_deg) {
  static std::map<std::string, std::unique_ptr<Scan>> cache;
  auto& slot = cache[sample];
  if (!slot) {
    sim::Scene scene = sim::LoadScene(std::string(SCAN2BIM_SOURCE_DIR) + "/samples/" + sample);
    sim::SimulateOptions so;
    so.tls_step_deg = step_deg;
    sim::SimulateResult r = sim::Simulate(scene, so);
    slot = std::make_unique<Scan>();
    slot->with = r.cloud;
    slot->without = std::move(r.cloud);
    slot->without.sensor_origins.clear();
    slot->without.origin_index.clear();
    slot->truth = std::move(r.truth);
  }
  return *slot;
}

bool InPolygon(const nlohmann::json& poly, double x, double y) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const double xi = poly[i][0], yi = poly[i][1], xj = poly[j][0], yj = poly[j][1];
    if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) in = !in;
  }
  return in;
}

void ExpectLikeRealStations(const std::string& sample, double step_deg) {
  const Scan& s = Simulated(sample, step_deg);
  const WorkingCloud real = Preprocess(s.with, Frame(), PreprocessOptions());
  const WorkingCloud virt = Preprocess(s.without, Frame(), PreprocessOptions());
  ASSERT_EQ(real.size(), virt.size());
  ASSERT_TRUE(virt.virtual_origins);
  EXPECT_FALSE(real.virtual_origins);

  // Every room holds a viewpoint; none stands outside the rooms.
  std::map<std::string, int> per_room;
  for (const auto& e : s.truth["elements"])
    if (e["class"] == "room") per_room[e["id"]] = 0;
  int outside = 0;
  for (const Eigen::Vector3f& v : virt.sensor_origins) {
    bool found = false;
    for (const auto& e : s.truth["elements"]) {
      if (e["class"] != "room") continue;
      if (InPolygon(e["polygon"], v.x(), v.y()) && v.z() > double(e["floor_z"]) &&
          v.z() < double(e["ceiling_z"])) {
        ++per_room[e["id"]];
        found = true;
      }
    }
    outside += !found;
  }
  for (const auto& [room, count] : per_room) EXPECT_GE(count, 1) << sample << " " << room;
  EXPECT_EQ(outside, 0) << sample;
  EXPECT_LE(virt.sensor_origins.size(), 6 * per_room.size()) << sample;

  // Normals point the same way as towards the real stations.
  size_t agree = 0, seen = 0;
  for (size_t i = 0; i < real.size(); ++i) {
    agree += real.normals[i].dot(virt.normals[i]) > 0;
    seen += virt.origin_index[i] >= 0;
  }
  const double share = double(agree) / real.size();
  EXPECT_GT(share, 0.97) << sample;
  EXPECT_GT(double(seen) / real.size(), 0.9) << sample;
  std::printf("%s: %zu viewpoints for %zu rooms, %.4f normals agree, %.4f points seen\n",
              sample.c_str(), virt.sensor_origins.size(), per_room.size(), share,
              double(seen) / real.size());
}

TEST(Viewpoints, ApartmentLikeRealStations) { ExpectLikeRealStations("apartment.json", 0.6); }

TEST(Viewpoints, TwoStoreysLikeRealStations) { ExpectLikeRealStations("two_storey.json", 0.6); }

TEST(Viewpoints, DeterministicAndOptional) {
  const Scan& s = Simulated("room.json", 0.5);
  const WorkingCloud a = Preprocess(s.without, Frame(), PreprocessOptions());
  const WorkingCloud b = Preprocess(s.without, Frame(), PreprocessOptions());
  EXPECT_EQ(a.sensor_origins.size(), b.sensor_origins.size());
  EXPECT_EQ(a.origin_index, b.origin_index);
  PreprocessOptions off;
  off.viewpoints.virtual_viewpoints = false;
  const WorkingCloud c = Preprocess(s.without, Frame(), off);
  EXPECT_FALSE(c.virtual_origins);
  EXPECT_TRUE(c.sensor_origins.empty());
}

// A room box (floor z = 0) with a small landing 1.8 m below its floor, as a
// stairwell shows through an opening: no viewpoint may stand under the floor,
// where it would see the floor from beneath and turn it into a ceiling.
TEST(Viewpoints, NoneBelowTheLowestFloor) {
  std::vector<Eigen::Vector3f> pts, nrm;
  const float s = 0.05f, W = 4.f, D = 5.f, H = 2.6f;
  auto add = [&](float x, float y, float z, float nx, float ny, float nz) {
    pts.emplace_back(x, y, z);
    nrm.emplace_back(nx, ny, nz);
  };
  for (float x = 0; x <= W; x += s)
    for (float y = 0; y <= D; y += s) {
      add(x, y, 0.f, 0, 0, 1);
      add(x, y, H, 0, 0, -1);
    }
  for (float z = s; z < H; z += s) {
    for (float x = 0; x <= W; x += s) {
      add(x, 0.f, z, 0, 1, 0);
      add(x, D, z, 0, -1, 0);
    }
    for (float y = 0; y <= D; y += s) {
      add(0.f, y, z, 1, 0, 0);
      add(W, y, z, -1, 0, 0);
    }
  }
  for (float x = 1; x <= 2.2f; x += s)
    for (float y = 1; y <= 2.2f; y += s) add(x, y, -1.8f, 0, 0, 1);
  Viewpoints vp = PlaceViewpoints(pts, nrm, ViewpointOptions());
  ASSERT_FALSE(vp.positions.empty());
  for (const Eigen::Vector3f& v : vp.positions) EXPECT_GT(v.z(), 0.4f) << v.transpose();
}

TEST(Viewpoints, DegenerateInputs) {
  // A single plane: no free run between two surfaces, so no viewpoint and no crash.
  std::vector<Eigen::Vector3f> pts, nrm;
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 100; ++j) {
      pts.emplace_back(0.05f * i, 0.05f * j, 0.f);
      nrm.emplace_back(0.f, 0.f, 1.f);
    }
  Viewpoints vp = PlaceViewpoints(pts, nrm, ViewpointOptions());
  EXPECT_TRUE(vp.positions.empty());
  EXPECT_EQ(vp.unseen, pts.size());
  EXPECT_TRUE(PlaceViewpoints({}, {}, ViewpointOptions()).positions.empty());
  ViewpointOptions bad;
  bad.viewpoint_voxel_m = 0;
  EXPECT_THROW(bad.Check(), Error);
}

}  // namespace
}  // namespace scan2bim
