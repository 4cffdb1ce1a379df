// Readers on degenerate input: headers that promise 100M points over 10 points
// of data fail fast without allocating for the promise; NaN/Inf points are
// dropped; georeferenced text keeps millimetres.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "format_test_util.h"
#include "las_test_util.h"
#include "scan2bim/formats/depth_image.h"
#include "scan2bim/formats/read_cloud.h"
#include "test_util.h"

namespace scan2bim {
namespace {

using testing::Bytes;
using testing::ExpectReadError;
using testing::WriteFile;

constexpr uint64_t kPromised = 100000000;  // points the headers claim
constexpr int kHeld = 10;                  // points the files hold

std::string Dir() {
  static const std::string d = testing::TempDir("degenerate_input");
  return d;
}

// A depth image reader error naming the file and the cause.
void ExpectDepthImageError(const std::string& path, const std::string& cause) {
  try {
    ReadDepthImage(path);
    ADD_FAILURE() << "no error reading " << path;
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(e.cause().find(cause), std::string::npos) << e.what();
  }
}

std::string PlyHeader(const std::string& format) {
  return "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(kPromised) +
         "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
}

std::string PcdHeader(const std::string& data) {
  const std::string n = std::to_string(kPromised);
  return "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " + n +
         "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + n + "\nDATA " + data + "\n";
}

TEST(formats_degenerate, HugePlyHeaderBinary) {
  Bytes b;
  b.raw(PlyHeader("binary_little_endian"));
  for (int i = 0; i < kHeld; ++i) b.le(float(i)).le(float(2 * i)).le(float(3 * i));
  ExpectReadError(WriteFile(Dir() + "/huge_bin.ply", b.str()), "100000000");
}

TEST(formats_degenerate, HugePlyHeaderAscii) {
  std::string s = PlyHeader("ascii");
  for (int i = 0; i < kHeld; ++i) s += std::to_string(i) + " 1 2\n";
  ExpectReadError(WriteFile(Dir() + "/huge_ascii.ply", s), "100000000");
}

TEST(formats_degenerate, HugePcdHeaders) {
  Bytes bin;
  bin.raw(PcdHeader("binary"));
  for (int i = 0; i < kHeld; ++i) bin.le(float(i)).le(1.f).le(2.f);
  ExpectReadError(WriteFile(Dir() + "/huge_bin.pcd", bin.str()), "100000000");
  std::string ascii = PcdHeader("ascii");
  for (int i = 0; i < kHeld; ++i) ascii += std::to_string(i) + " 1 2\n";
  ExpectReadError(WriteFile(Dir() + "/huge_ascii.pcd", ascii), "100000000");
  // LZF block sizes: 120 bytes compressed and uncompressed (10 points).
  Bytes lzf;
  lzf.raw(PcdHeader("binary_compressed")).le(uint32_t{120}).le(uint32_t{120}).zeros(120);
  ExpectReadError(WriteFile(Dir() + "/huge_lzf.pcd", lzf.str()), "100000000");
}

TEST(formats_degenerate, HugeLasHeader) {
  std::vector<testing::LasPoint> pts;
  for (int i = 0; i < kHeld; ++i) pts.push_back({double(i), 1.0, 2.0});
  for (int minor : {2, 4}) {
    testing::LasSpec spec;
    spec.minor = minor;
    spec.count_override = static_cast<int64_t>(kPromised);
    const std::string path = Dir() + "/huge_1" + std::to_string(minor) + ".las";
    ExpectReadError(WriteFile(path, testing::MakeLas(spec, pts)), "100000000");
  }
}

TEST(formats_degenerate, NanAndInfPointsAreDropped) {
  std::string s;
  for (int i = 0; i < 20; ++i) s += std::to_string(i) + " 1 2\n";
  s += "nan 1 2\ninf 0 0\n1 -inf 2\n1 2 NaN\n";
  PointCloud c = ReadPointCloud(WriteFile(Dir() + "/mixed.xyz", s));
  EXPECT_EQ(c.size(), 20u);
  EXPECT_EQ(c.dropped_nonfinite, 4u);
  ASSERT_FALSE(c.warnings.empty());
  EXPECT_NE(c.warnings[0].find("dropped 4"), std::string::npos) << c.warnings[0];

  Bytes b;
  b.raw(
      "ply\nformat binary_little_endian 1.0\nelement vertex 12\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  for (int i = 0; i < 12; ++i) b.le(i % 2 ? nan : inf).le(1.f).le(2.f);
  ExpectReadError(WriteFile(Dir() + "/all_nan.ply", b.str()), "no finite points");
}

TEST(formats_degenerate, GeoreferencedTextKeepsMillimetres) {
  // UTM-like coordinates: floats alone resolve 0.5 m at y = 5,000,000.
  std::string s;
  for (int i = 0; i < 20; ++i) s += "500123." + std::to_string(100 + i) + " 5000456.789 312.001\n";
  PointCloud c = ReadPointCloud(WriteFile(Dir() + "/utm.xyz", s));
  ASSERT_EQ(c.size(), 20u);
  EXPECT_GT(c.offset.norm(), 1e6);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d p = c.points[i].cast<double>() + c.offset;
    EXPECT_NEAR(p.x(), 500123.1 + 0.001 * i, 1e-4);
    EXPECT_NEAR(p.y(), 5000456.789, 1e-4);
    EXPECT_NEAR(p.z(), 312.001, 1e-4);
  }
}

// Found by fuzz_ply / fuzz_pcd (UBSan: offset applied to the null data
// pointer of a cloud without points); the sanitizer build checks these.
TEST(formats_degenerate, ZeroPointHeaders) {
  for (const char* format : {"binary_little_endian", "ascii"}) {
    const std::string ply = "ply\nformat " + std::string(format) +
                            " 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                            "property float z\nend_header\n";
    ExpectReadError(WriteFile(Dir() + "/zero_" + format + ".ply", ply), "no finite points");
  }
  for (const char* data : {"ascii", "binary", "binary_compressed"}) {
    std::string pcd =
        "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\nHEIGHT 1\n"
        "POINTS 0\nDATA " +
        std::string(data) + "\n";
    if (std::string(data) == "binary_compressed")
      pcd += Bytes().le(uint32_t{0}).le(uint32_t{0}).str();
    ExpectReadError(WriteFile(Dir() + "/zero_" + data + ".pcd", pcd), "no finite points");
  }
}

// Found by fuzz_pgm: a PGM header of 44445 x 44442 made the reader allocate
// 4 GB before it looked at the file size.
TEST(formats_degenerate, HugePgmHeader) {
  std::string pgm = "P5 44445 44442 65535\n";
  pgm += std::string(20, '\0');
  ExpectDepthImageError(WriteFile(Dir() + "/huge.pgm", pgm), "truncated PGM raster");
}

// Found by fuzz_tiff (CI, 18k executions): a 218-byte TIFF whose header
// claims 33544 x 65535 16-bit pixels made the reader allocate 4.4 GB.
TEST(formats_degenerate, HugeTiffHeader) {
  static const char kTiff[] =
      "\x49\x49\x2a\x00\x68\x00\x00\x00\x20\x03\x2a\x03\x34\x03\x3e\x03"
      "\x48\x03\x52\x03\x5c\x03\x66\x03\x70\x03\x7a\x03\x84\x03\x8e\x03"
      "\x98\x03\xa2\x03\xac\x03\xb6\x03\xc0\x03\xca\x03\xd4\x03\xde\x03"
      "\xe8\x03\xf2\x03\xfc\x03\x06\x04\x10\x04\x1a\x04\x24\x04\x2e\x04"
      "\x38\x04\x42\x0b\x4c\x04\x56\x04\x60\x04\x6a\x04\x74\x04\x7e\x04"
      "\x88\x04\x92\x04\x9c\x04\xa6\x04\xb0\x04\xba\x04\xc4\x04\xce\x04"
      "\xd8\x04\xe2\x04\xec\x04\xf6\x04\x09\x00\x00\x01\x03\x00\x01\x00"
      "\x00\x00\x08\x83\x00\x00\x01\x01\x03\x00\x01\x00\x00\x00\xff\xff"
      "\x00\x00\x02\x01\x03\x00\x01\x00\x00\x00\x10\x00\x00\x00\x03\x01"
      "\x03\x00\x01\x00\x00\x00\x01\x00\x00\x00\x06\x01\x03\x00\x01\x00"
      "\x00\x00\x01\x00\x00\x00\x11\x01\x04\x00\x01\x00\x00\x00\x08\x00"
      "\xf6\x04\x09\x00\x00\x01\x03\x00\x01\x00\x00\x00\x08\x00\x00\x00"
      "\x01\x01\x03\x00\x01\x00\x00\x00\x06\x00\x00\x00\x02\x01\x03\x00"
      "\x01\x00\x00\x00\x10\x00\x00\x00\x03\x00";
  ExpectDepthImageError(WriteFile(Dir() + "/huge.tiff", std::string(kTiff, sizeof(kTiff) - 1)),
                        "TIFF size exceeds its data");
}

}  // namespace
}  // namespace scan2bim
