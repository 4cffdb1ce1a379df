// Degenerate clouds never crash or hang: each gives a model or an Error naming
// the stage, the file and the cause; `convert` then exits non-zero and writes
// nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "pipeline_test_util.h"
#include "scan2bim/core/error.h"
#include "scan2bim/formats/read_cloud.h"
#include "scan2bim/formats/write_ply.h"
#include "scan2bim/pipeline/convert.h"
#include "test_util.h"

namespace scan2bim {
namespace {

namespace fs = std::filesystem;

PointCloud Cloud(const std::string& name, std::vector<Eigen::Vector3f> pts) {
  PointCloud c;
  c.points = std::move(pts);
  c.source_path = name;
  return c;
}

// Converts expecting an Error of `stage` that names the cloud and contains `cause`.
void ExpectConvertError(const PointCloud& c, const std::string& stage, const std::string& cause) {
  try {
    Convert(c, ConvertOptions());
    ADD_FAILURE() << "no error converting " << c.source_path;
  } catch (const Error& e) {
    EXPECT_EQ(e.stage(), stage) << e.what();
    EXPECT_EQ(e.file(), c.source_path) << e.what();
    EXPECT_NE(e.cause().find(cause), std::string::npos)
        << "expected '" << cause << "' in: " << e.what();
  }
}

size_t Count(const ConvertResult& r, PointClass cls) {
  size_t n = 0;
  for (const Plane& p : r.model.planes) n += p.cls == cls;
  return n;
}

// The simulated box room (0.5 degree TLS), converted once for the comparisons.
const PointCloud& RoomScan() {
  static const PointCloud c = testing::Scan(testing::BoxRoom(), "tls", 0.5);
  return c;
}
const ConvertResult& RoomResult() {
  static const ConvertResult r = Convert(RoomScan(), ConvertOptions());
  return r;
}

TEST(pipeline_degenerate, AllPointsIdentical) {
  PointCloud c = Cloud("same.ply", std::vector<Eigen::Vector3f>(200000, {1.f, 2.f, 3.f}));
  ExpectConvertError(c, "frame", "all 200000 points lie at one position");
  // The sensor at the very same place (this hung before).
  c.sensor_origins = {{1.f, 2.f, 3.f}};
  ExpectConvertError(c, "frame", "one position");
}

TEST(pipeline_degenerate, CollinearPoints) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 100000; ++i) pts.emplace_back(0.001f * i, 0.002f * i, 0.0005f * i);
  ExpectConvertError(Cloud("line.xyz", pts), "frame", "lie along one line");
  // Two stacks of coincident points are a line too.
  std::vector<Eigen::Vector3f> two(50000, {0.f, 0.f, 0.f});
  two.resize(100000, {1.f, 1.f, 1.f});
  ExpectConvertError(Cloud("two.xyz", two), "frame", "lie along one line");
}

TEST(pipeline_degenerate, CoincidentStacksOfAPlane) {
  // 300k points on three positions: the kd-trees get one entry per position
  // (CGAL's tree recursed once per duplicate and overflowed the stack).
  std::vector<Eigen::Vector3f> pts;
  const Eigen::Vector3f corners[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  for (int i = 0; i < 300000; ++i) pts.push_back(corners[i % 3]);
  ExpectConvertError(Cloud("stacks.xyz", pts), "planes", "too few points");
}

TEST(pipeline_degenerate, FewerThanTenPoints) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.f, 4.f);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 7; ++i) pts.emplace_back(u(rng), u(rng), u(rng));
  ExpectConvertError(Cloud("seven.xyz", pts), "frame", "too few points (7");
  while (pts.size() < 30) pts.emplace_back(u(rng), u(rng), u(rng));
  ExpectConvertError(Cloud("thirty.xyz", pts), "planes", "too few points");
}

TEST(pipeline_degenerate, SinglePlaneIsAFloor) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> x(0.f, 5.f), y(0.f, 4.f);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 20000; ++i) pts.emplace_back(x(rng), y(rng), 0.f);
  ConvertResult r = Convert(Cloud("plane.xyz", pts), ConvertOptions());
  EXPECT_EQ(Count(r, PointClass::kFloor), 1u);
  EXPECT_EQ(Count(r, PointClass::kWall), 0u);
  EXPECT_TRUE(r.model.walls.empty());
  EXPECT_EQ(r.point_class.size(), pts.size());
}

TEST(pipeline_degenerate, SphereHasNoWalls) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0), t(0.0, 2 * M_PI);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 20000; ++i) {
    const double z = u(rng), a = t(rng), s = std::sqrt(1 - z * z);
    pts.emplace_back(3 * s * std::cos(a), 3 * s * std::sin(a), 3 * z);
  }
  ConvertResult r = Convert(Cloud("sphere.xyz", pts), ConvertOptions());
  EXPECT_EQ(Count(r, PointClass::kWall), 0u);
  EXPECT_TRUE(r.model.walls.empty());
  EXPECT_TRUE(r.model.openings.empty());
  EXPECT_EQ(r.point_class.size(), pts.size());
}

TEST(pipeline_degenerate, ManyDuplicatesInARealScan) {
  // A depth camera's invalid pixels at (0, 0, 0), or a repeated point, must
  // not change the room (they are one voxel of clutter).
  PointCloud c = RoomScan();
  c.points.resize(c.size() + 300000, Eigen::Vector3f(2.5f, 2.0f, 1.0f));
  c.origin_index.resize(c.points.size(), 0);
  for (auto& [name, v] : c.int_fields) v.resize(c.points.size(), -1);
  ConvertResult r = Convert(c, ConvertOptions());
  EXPECT_EQ(r.model.walls.size(), RoomResult().model.walls.size());
  EXPECT_EQ(Count(r, PointClass::kFloor), 1u);
  EXPECT_EQ(Count(r, PointClass::kCeiling), 1u);
}

// Walls of a result as (start, end) in input coordinates.
std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> WallEnds(const ConvertResult& r) {
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> out;
  const Frame& f = r.model.frame;
  for (const Wall& w : r.model.walls)
    out.push_back({f.FromWorking({w.start.x(), w.start.y(), w.bottom_z}),
                   f.FromWorking({w.end.x(), w.end.y(), w.bottom_z})});
  return out;
}

// Every wall of `a` has a wall of `b` with both ends within 2 cm after `shift`.
void ExpectSameWalls(const ConvertResult& a, const ConvertResult& b, const Eigen::Vector3d& shift,
                     double scale = 1.0) {
  auto wa = WallEnds(a), wb = WallEnds(b);
  ASSERT_EQ(wa.size(), wb.size());
  for (const auto& [s, e] : wa) {
    double best = 1e9;
    for (const auto& [s2, e2] : wb)
      best = std::min(best,
                      std::max((s * scale + shift - s2).norm(), (e * scale + shift - e2).norm()));
    EXPECT_LT(best, 0.02 * scale) << "wall " << s.transpose() << " -> " << e.transpose();
  }
}

TEST(pipeline_degenerate, UtmOffsetGivesTheSameRoom) {
  const Eigen::Vector3d utm(500000.0, 5000000.0, 300.0);
  const std::string dir = testing::TempDir("degenerate_utm");
  // As text (no origins) and as a double PLY (origins): each reader's offset.
  PointCloud shifted = RoomScan();
  shifted.offset = utm;
  const std::string ply = dir + "/utm.ply";
  WritePointCloudPly(ply, shifted);
  ConvertResult r = Convert(ReadPointCloud(ply), ConvertOptions());
  EXPECT_EQ(Count(r, PointClass::kFloor), 1u);
  EXPECT_EQ(Count(r, PointClass::kCeiling), 1u);
  ExpectSameWalls(RoomResult(), r, utm);
  EXPECT_NEAR(r.model.slabs.empty() ? 0.0 : r.model.slabs[0].z, 300.0, 0.5);

  const std::string xyz = dir + "/utm.xyz";
  {
    std::ofstream out(xyz);
    out.precision(12);
    for (const auto& p : RoomScan().points)
      out << p.x() + utm.x() << " " << p.y() + utm.y() << " " << p.z() + utm.z() << "\n";
  }
  PointCloud plain = RoomScan();
  plain.sensor_origins.clear();
  plain.origin_index.clear();
  ConvertResult local = Convert(plain, ConvertOptions());
  ConvertResult far = Convert(ReadPointCloud(xyz), ConvertOptions());
  EXPECT_EQ(Count(far, PointClass::kFloor), Count(local, PointClass::kFloor));
  ExpectSameWalls(local, far, utm);
  fs::remove_all(dir);
}

TEST(pipeline_degenerate, MillimetreAndCentimetreUnits) {
  for (const auto& [units, scale] : {std::pair<std::string, float>{"mm", 1000.f}, {"cm", 100.f}}) {
    PointCloud c = RoomScan();
    for (auto& p : c.points) p *= scale;
    for (auto& o : c.sensor_origins) o *= scale;
    ConvertResult r = Convert(c, ConvertOptions());
    EXPECT_EQ(r.model.frame.units, units);
    EXPECT_EQ(Count(r, PointClass::kFloor), 1u) << units;
    EXPECT_EQ(Count(r, PointClass::kCeiling), 1u) << units;
    ExpectSameWalls(RoomResult(), r, Eigen::Vector3d::Zero(), scale);
  }
}

// `convert` on each refused case: exit 1, "scan2bim: error: STAGE: FILE: CAUSE"
// on stderr, no output directory.
TEST(pipeline_degenerate, CliExitsNonZeroWithoutOutput) {
  const std::string dir = testing::TempDir("degenerate_cli");
  struct Case {
    std::string file, text, error;  // error: what follows "error: "
  };
  std::vector<Case> cases;
  const std::string same = dir + "/same.ply";
  WritePointCloudPly(same, Cloud("", std::vector<Eigen::Vector3f>(50000, {1.f, 2.f, 3.f})));
  cases.push_back({same, "", "frame: " + same + ": all 50000 points lie at one position"});
  std::string line, seven;
  for (int i = 0; i < 2000; ++i)
    line += std::to_string(0.001 * i) + " " + std::to_string(0.002 * i) + " 0.5\n";
  for (int i = 0; i < 7; ++i)
    seven += std::to_string(i % 3) + " " + std::to_string(i / 3) + " " + std::to_string(i) + "\n";
  cases.push_back(
      {dir + "/line.xyz", line, "frame: " + dir + "/line.xyz: the points lie along one line"});
  cases.push_back({dir + "/seven.xyz", seven, "frame: " + dir + "/seven.xyz: too few points (7"});
  // A header promising 100M points over 10 points of data.
  std::string huge =
      "ply\nformat ascii 1.0\nelement vertex 100000000\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n";
  for (int i = 0; i < 10; ++i) huge += std::to_string(i) + " 1 2\n";
  cases.push_back({dir + "/huge.ply", huge, dir + "/huge.ply: "});
  for (const Case& k : cases) {
    if (!k.text.empty()) std::ofstream(k.file) << k.text;
    const std::string out = k.file + ".out", log = k.file + ".log";
    const std::string cmd =
        std::string(SCAN2BIM_BINARY) + " convert " + k.file + " -o " + out + " > " + log + " 2>&1";
    const int rc = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(rc)) << k.file;
    EXPECT_EQ(WEXITSTATUS(rc), 1) << k.file;
    std::ifstream f(log);
    const std::string text((std::istreambuf_iterator<char>(f)), {});
    EXPECT_NE(text.find("scan2bim: error: "), std::string::npos) << text;
    EXPECT_NE(text.find(k.error), std::string::npos) << "expected '" << k.error << "' in: " << text;
    EXPECT_FALSE(fs::exists(out)) << out;
  }
  // The huge header's error names the count it promised.
  std::ifstream f(dir + "/huge.ply.log");
  EXPECT_NE(std::string((std::istreambuf_iterator<char>(f)), {}).find("100000000"),
            std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace scan2bim
