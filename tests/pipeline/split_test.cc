// split in streaming passes: the parts do not depend on the read chunk, tile
// cores partition the input, inputs without a point count (text) split too,
// and the memory limits refuse clearly.
#include "scan2bim/pipeline/split.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "../test_util.h"
#include "scan2bim/core/error.h"
#include "scan2bim/formats/read_cloud.h"
#include "scan2bim/formats/write_ply.h"
#include "scan2bim/sim/scene.h"
#include "scan2bim/sim/simulate.h"

namespace scan2bim {
namespace {

using nlohmann::json;

// The simulated two-storey building (0.2M points), written once.
const std::string& Scan() {
  static const std::string path = [] {
    const std::string dir = testing::TempDir("split_stream");
    sim::SimulateOptions so;
    so.tls_step_deg = 0.5;
    const PointCloud scan =
        sim::Simulate(sim::LoadScene(std::string(SCAN2BIM_SOURCE_DIR) + "/samples/two_storey.json"),
                      so)
            .cloud;
    WritePointCloudPly(dir + "/scan.ply", scan);
    return dir + "/scan.ply";
  }();
  return path;
}

std::string Slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A limit that reads chunks of 20k points.
const double kSmallChunkGb = SplitMemoryGb(20000);

TEST(Split, PartsDoNotDependOnTheReadChunk) {
  for (const char* by : {"storey", "tile"}) {
    SplitOptions o;
    o.by = by;
    o.tile_m = 5;
    const std::string dir = testing::TempDir(std::string("split_chunks_") + by);
    const json a = SplitFile(Scan(), dir + "/one", o, ReadOptions(), FrameOptions());
    o.max_memory_gb = kSmallChunkGb;
    const json b = SplitFile(Scan(), dir + "/many", o, ReadOptions(), FrameOptions());
    ASSERT_EQ(a["parts"].size(), b["parts"].size()) << by;
    ASSERT_GE(a["parts"].size(), 2u) << by;
    EXPECT_EQ(a["parts"], b["parts"]) << by;
    for (const json& p : a["parts"]) {
      const std::string f = p["file"];
      EXPECT_EQ(Slurp(dir + "/one/" + f), Slurp(dir + "/many/" + f)) << by << " " << f;
    }
  }
}

TEST(Split, TileCoresPartitionTheInput) {
  SplitOptions o;
  o.by = "tile";
  o.tile_m = 4;
  o.overlap_m = 0.5;
  const std::string dir = testing::TempDir("split_partition");
  const json m = SplitFile(Scan(), dir, o, ReadOptions(), FrameOptions());
  const PointCloud whole = ReadPointCloud(Scan());
  size_t owned = 0, written = 0;
  for (const json& p : m["parts"]) {
    const PointCloud part = ReadPointCloud(dir + "/" + p["file"].get<std::string>());
    EXPECT_EQ(part.size(), p["points"].get<size_t>());
    EXPECT_EQ(part.sensor_origins.size(), whole.sensor_origins.size());
    EXPECT_EQ(part.origin_index.size(), part.size());
    written += part.size();
    // Core bounds in the working frame: the frame here is the file's (z up, metres).
    auto bound = [](const json& v, int a, double inf) {
      return v[a].is_null() ? inf : v[a].get<double>();
    };
    for (const auto& q : part.points) {
      const Eigen::Vector3d w = q.cast<double>() + part.offset;
      bool in = true;
      for (int a = 0; a < 2; ++a)
        in &= w[a] >= bound(p["core_min_working"], a, -1e300) - 1e-3 &&
              w[a] < bound(p["core_max_working"], a, 1e300) - 1e-3;
      owned += in;
    }
  }
  EXPECT_EQ(m["input"]["points"].get<size_t>(), whole.size());
  EXPECT_GE(written, whole.size());  // the overlaps hold some points twice
  EXPECT_NEAR(static_cast<double>(owned), static_cast<double>(whole.size()), whole.size() * 0.01);
}

TEST(Split, TextInputWithoutCountSplitsByStorey) {
  const PointCloud whole = ReadPointCloud(Scan());
  const std::string dir = testing::TempDir("split_text");
  {
    std::ofstream out(dir + "/scan.xyz");
    for (const auto& p : whole.points) out << p.x() << " " << p.y() << " " << p.z() << "\n";
  }
  SplitOptions o;
  o.max_memory_gb = kSmallChunkGb;
  const json m = SplitFile(dir + "/scan.xyz", dir + "/parts", o, ReadOptions(), FrameOptions());
  ASSERT_EQ(m["parts"].size(), 2u);
  EXPECT_EQ(m["input"]["points"].get<size_t>(), whole.size());
  EXPECT_NEAR(m["storey_elevations_working_z"][1].get<double>(), 3.0, 0.05);
  size_t points = 0;
  for (const json& p : m["parts"]) points += p["points"].get<size_t>();
  EXPECT_GE(points, whole.size());
  EXPECT_LT(points - whole.size(), whole.size() / 1000);
}

TEST(Split, StationsGiveOnePartPerScan) {
  const PointCloud whole = ReadPointCloud(Scan());
  ASSERT_GE(whole.sensor_origins.size(), 2u);
  std::vector<size_t> per(whole.sensor_origins.size(), 0);
  for (int32_t o : whole.origin_index) ++per[o];
  SplitOptions o;
  o.by = "station";
  const std::string dir = testing::TempDir("split_station");
  const json m = SplitFile(Scan(), dir, o, ReadOptions(), FrameOptions());
  ASSERT_EQ(m["parts"].size(), per.size());
  for (const json& p : m["parts"]) {
    const int k = p["station"];
    EXPECT_EQ(p["points"].get<size_t>(), per[k]);
    const PointCloud part = ReadPointCloud(dir + "/" + p["file"].get<std::string>());
    ASSERT_EQ(part.size(), per[k]);
    for (int32_t s : part.origin_index) EXPECT_EQ(s, k);
  }
  // Without origins there is nothing to split by.
  const std::string xyz = dir + "/bare.xyz";
  {
    std::ofstream out(xyz);
    for (size_t i = 0; i < whole.size(); i += 10)
      out << whole.points[i].x() << " " << whole.points[i].y() << " " << whole.points[i].z()
          << "\n";
  }
  EXPECT_THROW(SplitFile(xyz, dir + "/bare", o, ReadOptions(), FrameOptions()), Error);
}

TEST(Split, MemoryLimitsRefuseClearly) {
  SplitOptions o;
  o.max_memory_gb = 0.01;
  try {
    SplitFile(Scan(), testing::TempDir("split_refuse"), o, ReadOptions(), FrameOptions());
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.stage(), "split");
    EXPECT_NE(std::string(e.what()).find("0.01 GB"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(Scan()), std::string::npos) << e.what();
  }
  try {
    CheckConvertMemory(Scan(), ReadOptions(), 0.001);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.stage(), "convert");
    EXPECT_NE(what.find(Scan()), std::string::npos) << what;
    EXPECT_NE(what.find("--max-memory-gb"), std::string::npos) << what;
    EXPECT_NE(what.find("scan2bim split"), std::string::npos) << what;
  }
  EXPECT_NO_THROW(CheckConvertMemory(Scan(), ReadOptions(), 100.0));
  EXPECT_NO_THROW(CheckConvertMemory(Scan(), ReadOptions(), 0.0));  // no limit
}

}  // namespace
}  // namespace scan2bim
