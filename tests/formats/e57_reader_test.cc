// E57 reader: the libE57Format-written files of ../shared/data/e57 (skipped
// when absent), a simulated three-station scan written by the test writer and
// read back, and broken files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "format_test_util.h"
#include "formats/station_scans.h"
#include "test_util.h"

namespace scan2bim {
namespace {

using testing::ExpectReadError;
using testing::TempDir;

std::string DataFile(const std::string& name) { return testing::RealData("../e57/" + name); }

#define REQUIRE_DATA(var, name)           \
  const std::string var = DataFile(name); \
  if (var.empty()) GTEST_SKIP() << "no ../shared/data/e57/" << name

float MaxDistance(const PointCloud& a, const PointCloud& b) {
  float d = 0;
  for (size_t i = 0; i < a.size(); ++i) d = std::max(d, (a.points[i] - b.points[i]).norm());
  return d;
}

TEST(E57Reader, BunniesOfEveryCoordinateTypeAgree) {
  REQUIRE_DATA(dbl, "bunnyDouble.e57");
  const PointCloud ref = ReadPointCloud(dbl);
  EXPECT_EQ(ref.format, "e57");
  ASSERT_EQ(ref.size(), 30571u);
  ASSERT_EQ(ref.scans.size(), 1u);
  EXPECT_EQ(ref.scans[0].name, "bunny");
  EXPECT_EQ(ref.sensor_origins.size(), 1u);
  for (const char* name : {"bunnyFloat.e57", "bunnyInt24.e57", "bunnyInt32.e57"}) {
    const PointCloud c = ReadPointCloud(DataFile(name));
    ASSERT_EQ(c.size(), ref.size()) << name;
    // The ScaledInteger files store 1e-6 steps: half a step per axis.
    EXPECT_LT(MaxDistance(c, ref), 1e-6f) << name;
  }
}

TEST(E57Reader, ColourScaledByLimits) {
  REQUIRE_DATA(path, "tinyCartesianFloatRgb.e57");
  const PointCloud c = ReadPointCloud(path);
  ASSERT_EQ(c.size(), 2090u);
  ASSERT_TRUE(c.has_colors());
  int lo = 255, hi = 0;
  for (const auto& rgb : c.colors)
    for (uint8_t v : rgb) lo = std::min<int>(lo, v), hi = std::max<int>(hi, v);
  EXPECT_LT(lo, hi);
  EXPECT_GT(c.points[0].z(), 295.f);  // near 300 m: no offset needed below 1e4
}

TEST(E57Reader, CorruptChecksumIsRefusedWithItsOffset) {
  REQUIRE_DATA(path, "corrupt_crc.e57");
  ExpectReadError(path, "checksum mismatch in the page at byte offset 33792");
}

TEST(E57Reader, InvalidStateDropsPoints) {
  REQUIRE_DATA(path, "cartesian_invalid_state_single.e57");
  const PointCloud c = ReadPointCloud(path);
  // States 0, 1 (direction only), 2 (invalid), stored as Float: one point kept.
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c.points[0], Eigen::Vector3f(-1, -2, -3));
  EXPECT_NE(c.warnings.front().find("marked invalid"), std::string::npos);
}

TEST(E57Reader, IntensityOfEveryKind) {
  REQUIRE_DATA(i, "integer_intensity.e57");
  REQUIRE_DATA(s, "scaled_integer_intensity.e57");
  REQUIRE_DATA(f, "float_intensity_without_min_max.e57");
  for (const std::string& path : {i, s, f}) {
    const PointCloud c = ReadPointCloud(path);
    ASSERT_FALSE(c.intensity.empty()) << path;
    ASSERT_EQ(c.intensity.size(), c.size()) << path;
    for (float v : c.intensity) EXPECT_TRUE(std::isfinite(v)) << path;
  }
  // Raw values: Integer -66..66 (8 bits), ScaledInteger -666..666 x 0.1 (11 bits), Float.
  const PointCloud ci = ReadPointCloud(i), cs = ReadPointCloud(s), cf = ReadPointCloud(f);
  ASSERT_EQ(ci.size(), 2u);
  EXPECT_EQ(ci.intensity, (std::vector<float>{-66.f, 66.f}));
  EXPECT_LT((ci.points[1] - Eigen::Vector3f(4.4f, 5.5f, 6.6f)).norm(), 1e-6f);
  ASSERT_EQ(cs.size(), 2u);
  EXPECT_NEAR(cs.intensity[0], -66.6f, 1e-4);
  EXPECT_NEAR(cs.intensity[1], 66.6f, 1e-4);
  ASSERT_EQ(cf.size(), 1u);
  EXPECT_EQ(cf.intensity[0], 1.f);
}

TEST(E57Reader, ImagesAndExtensionsAreIgnored) {
  for (const char* name : {"tiny_pc_and_images.e57", "tiny_pc_with_extension.e57",
                           "no_ext_namespace.e57", "original_guids.e57"}) {
    REQUIRE_DATA(path, name);
    const PointCloud c = ReadPointCloud(path);
    EXPECT_GE(c.size(), 1u) << name;
    EXPECT_EQ(c.scans.size(), 1u) << name;
  }
  // The surface-normals extension (nor:normalX/Y/Z) becomes the cloud's normals.
  REQUIRE_DATA(ext, "tiny_pc_with_extension.e57");
  const PointCloud c = ReadPointCloud(ext);
  ASSERT_TRUE(c.has_normals());
  EXPECT_EQ(c.points[0], Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(c.normals[0], Eigen::Vector3f(1, 0, 0));
}

TEST(E57Reader, EmptyFileAndEmptyScan) {
  REQUIRE_DATA(empty, "empty.e57");
  REQUIRE_DATA(empty_pc, "empty_pc.e57");
  ExpectReadError(empty, "no data3D scans: empty cloud");
  ExpectReadError(empty_pc, "no valid points (1 scans, 0 records");
}

// --- simulated stations -----------------------------------------------------

class E57Stations : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scans_ = new testing::StationScans(testing::SimulatedStations(0.8));
    dir_ = new std::string(TempDir("e57_stations"));
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete scans_;
    delete dir_;
  }
  static testing::StationScans* scans_;
  static std::string* dir_;
};
testing::StationScans* E57Stations::scans_ = nullptr;
std::string* E57Stations::dir_ = nullptr;

TEST_F(E57Stations, ReadBackEqual) {
  const std::string path = *dir_ + "/stations.e57";
  testing::E57TestWriter().Write(path, testing::ToE57(*scans_));
  const PointCloud c = ReadPointCloud(path);
  const PointCloud& ref = scans_->reference;
  ASSERT_EQ(c.size(), ref.size());
  ASSERT_EQ(c.sensor_origins.size(), 3u);
  ASSERT_EQ(c.scans.size(), 3u);
  float worst[3] = {0, 0, 0};
  for (size_t i = 0; i < ref.size(); ++i) {
    const int k = ref.origin_index[i];
    worst[k] = std::max(worst[k], (c.points[i] - ref.points[i]).norm());
    ASSERT_EQ(c.origin_index[i], k) << i;
    EXPECT_EQ(c.int_fields.at("station")[i], k);
    EXPECT_EQ(c.colors[i], ref.colors[i]) << i;
    EXPECT_NEAR(c.intensity[i], ref.intensity[i], 1e-6) << i;
  }
  EXPECT_LT(worst[0], 1e-4f);  // 0.1 mm ScaledInteger: half a step per axis
  EXPECT_LT(worst[1], 1e-5f);  // spherical doubles
  EXPECT_LT(worst[2], 1e-5f);  // single floats of < 10 m
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_LT((c.sensor_origins[k] - ref.sensor_origins[k]).norm(), 1e-6f);
    EXPECT_EQ(c.scans[k].points, scans_->members[k].size());
  }
  EXPECT_EQ(c.scans[0].records, scans_->members[0].size() * 98 / 97);
}

TEST_F(E57Stations, OnePacketPerScanReadsTheSame) {
  const std::string a = *dir_ + "/small_packets.e57", b = *dir_ + "/big_packets.e57";
  testing::E57TestWriter(997).Write(a, testing::ToE57(*scans_));
  testing::E57TestWriter(60000).Write(b, testing::ToE57(*scans_));
  const PointCloud ca = ReadPointCloud(a), cb = ReadPointCloud(b);
  ASSERT_EQ(ca.size(), cb.size());
  EXPECT_EQ(MaxDistance(ca, cb), 0.f);
}

// --- broken files ----------------------------------------------------------

// Rewrites bytes at a logical offset and fixes that page's checksum, so only
// the content is wrong.
void Patch(const std::string& path, uint64_t logical, const std::string& bytes) {
  std::string s;
  {
    std::ifstream in(path, std::ios::binary);
    s.assign(std::istreambuf_iterator<char>(in), {});
  }
  for (size_t i = 0; i < bytes.size(); ++i)
    s[testing::E57TestWriter::Physical(logical + i)] = bytes[i];
  for (size_t page = 0; page * 1024 < s.size(); ++page) {
    const uint32_t c =
        testing::TestCrc32c(reinterpret_cast<const uint8_t*>(s.data()) + page * 1024, 1020);
    for (int b = 0; b < 4; ++b) s[page * 1024 + 1020 + b] = char((c >> (8 * (3 - b))) & 0xFF);
  }
  testing::WriteFile(path, s);
}

std::vector<testing::E57TestScan> TinyScan(size_t n) {
  std::vector<double> x(n), y(n), z(n);
  for (size_t i = 0; i < n; ++i) x[i] = double(i), y[i] = 1, z[i] = 2;
  testing::E57TestScan s;
  s.name = "tiny";
  s.fields = {testing::FloatField("cartesianX", x, false),
              testing::FloatField("cartesianY", y, false),
              testing::FloatField("cartesianZ", z, false)};
  return {s};
}

TEST(E57Reader, GeoreferencedPoseGetsAnOffsetAndRowIndex) {
  const std::string dir = TempDir("e57_geo");
  auto scans = TinyScan(50);
  scans[0].translation = {500000.25, 5000000.5, 300};
  scans[0].rotation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  std::vector<int64_t> rows(50);
  for (size_t i = 0; i < rows.size(); ++i) rows[i] = int64_t(i % 7);
  scans[0].fields.push_back(testing::IntegerField("rowIndex", rows, 0, 6));
  testing::E57TestWriter().Write(dir + "/g.e57", scans);
  const PointCloud c = ReadPointCloud(dir + "/g.e57");
  ASSERT_EQ(c.size(), 50u);
  // The first point rounded down to whole metres: (500000.25 - 1, 5000000.5, 302).
  EXPECT_EQ(c.offset, Eigen::Vector3d(499999, 5000000, 302));
  // Local (i, 1, 2) rotated 90 degrees about z: (-1, i, 2), plus the translation.
  const Eigen::Vector3d p = c.points[10].cast<double>() + c.offset;
  EXPECT_LT((p - Eigen::Vector3d(500000.25 - 1, 5000000.5 + 10, 302)).norm(), 1e-3);
  EXPECT_LT((c.sensor_origins[0] - Eigen::Vector3f(1.25f, 0.5f, -2.f)).norm(), 1e-6f);
  ASSERT_EQ(c.int_fields.at("row").size(), 50u);
  EXPECT_EQ(c.int_fields.at("row")[10], 3);
}

TEST(E57Reader, SignatureWinsOverTheExtension) {
  const std::string dir = TempDir("e57_sniff");
  testing::E57TestWriter().Write(dir + "/scan.ply", TinyScan(20));
  const PointCloud c = ReadPointCloud(dir + "/scan.ply");
  EXPECT_EQ(c.format, "e57");
  EXPECT_EQ(c.size(), 20u);
  EXPECT_EQ(c.warnings.back(), "extension .ply but the content is e57; read as e57");
  ReadOptions forced;
  forced.format = "e57";
  EXPECT_EQ(ReadPointCloud(dir + "/scan.ply", forced).size(), 20u);
}

TEST(E57BadInput, TruncatedFile) {
  const std::string dir = TempDir("e57_bad_trunc");
  const std::string path = dir + "/t.e57";
  testing::E57TestWriter().Write(path, TinyScan(2000));
  std::filesystem::resize_file(path, 4096);
  ExpectReadError(path, "truncated E57 file: the header says");
  std::filesystem::resize_file(path, 100);
  ExpectReadError(path, "truncated E57 file");
}

TEST(E57BadInput, LyingRecordCount) {
  const std::string dir = TempDir("e57_bad_count");
  const std::string path = dir + "/c.e57";
  auto scans = TinyScan(100);
  testing::E57TestWriter().Write(path, scans);
  std::string s;
  {
    std::ifstream in(path, std::ios::binary);
    s.assign(std::istreambuf_iterator<char>(in), {});
  }
  // recordCount="100" -> "900" in the XML (same length, checksum fixed).
  const size_t at = s.find("recordCount=\"100\"");
  ASSERT_NE(at, std::string::npos);
  const uint64_t logical = at / 1024 * 1020 + at % 1024;
  Patch(path, logical + 13, "9");
  ExpectReadError(path, "truncated compressed vector: 100 of 900 records");
}

TEST(E57BadInput, BytestreamOverrunsItsPacket) {
  const std::string dir = TempDir("e57_bad_stream");
  const std::string path = dir + "/s.e57";
  testing::E57TestWriter().Write(path, TinyScan(100));
  // The first data packet follows the 48-byte header and the 32-byte section
  // header; its first bytestream length (800) becomes 0xFFFF.
  Patch(path, 48 + 32 + 6, "\xff\xff");
  ExpectReadError(path, "bytestream 0 of the data packet at logical offset 80 overruns its packet");
}

TEST(E57BadInput, UnknownPrototypeType) {
  const std::string dir = TempDir("e57_bad_type");
  const std::string path = dir + "/u.e57";
  auto scans = TinyScan(10);
  scans[0].fields[2].xml = "<cartesianZ type=\"String\"/>";
  testing::E57TestWriter().Write(path, scans);
  ExpectReadError(path, "unsupported E57 prototype type 'String' of field cartesianZ");
}

TEST(E57BadInput, MalformedXmlAndWrongSignature) {
  const std::string dir = TempDir("e57_bad_xml");
  const std::string path = dir + "/x.e57";
  testing::E57TestWriter().Write(path, TinyScan(10));
  std::string s;
  {
    std::ifstream in(path, std::ios::binary);
    s.assign(std::istreambuf_iterator<char>(in), {});
  }
  const size_t at = s.find("<data3D");
  const uint64_t logical = at / 1024 * 1020 + at % 1024;
  Patch(path, logical, "<<");
  ExpectReadError(path, "malformed E57 XML section");
  ExpectReadError(testing::WriteFile(dir + "/n.e57", "ASTM-E58 not really"),
                  "not an E57 file (no ASTM-E57 signature)");
}

TEST(E57BadInput, DeepXmlIsRefused) {
  const std::string dir = TempDir("e57_bad_deep");
  const std::string path = dir + "/d.e57";
  auto scans = TinyScan(10);
  std::string deep;
  for (int i = 0; i < 100000; ++i) deep += "<a>";
  for (int i = 0; i < 100000; ++i) deep += "</a>";
  scans[0].name = "]]></name>" + deep + "<name><![CDATA[x";
  testing::E57TestWriter().Write(path, scans);
  ExpectReadError(path, "E57 XML nested deeper than 64 elements");
}

TEST(E57BadInput, EveryTruncationIsAnError) {
  const std::string dir = TempDir("e57_bad_every");
  const std::string path = dir + "/e.e57";
  testing::E57TestWriter(300).Write(path, TinyScan(300));
  const auto size = std::filesystem::file_size(path);
  std::string s;
  {
    std::ifstream in(path, std::ios::binary);
    s.assign(std::istreambuf_iterator<char>(in), {});
  }
  for (size_t cut = 1; cut < size; cut += 37) {
    testing::WriteFile(dir + "/cut.e57", s.substr(0, cut));
    EXPECT_THROW(ReadPointCloud(dir + "/cut.e57"), Error) << cut;
  }
}

}  // namespace
}  // namespace scan2bim
