// PTX reader: a simulated three-station scan written as PTX and read back,
// and truncated or lying files.
#include <gtest/gtest.h>

#include <filesystem>

#include "format_test_util.h"
#include "formats/station_scans.h"
#include "test_util.h"

namespace scan2bim {
namespace {

using testing::ExpectReadError;
using testing::TempDir;
using testing::WriteFile;

TEST(PtxReader, SimulatedStationsReadBackEqual) {
  const testing::StationScans s = testing::SimulatedStations(0.8);
  const std::string dir = TempDir("ptx_stations");
  const std::string path = dir + "/stations.ptx";
  const auto ptx = testing::ToPtx(s);
  testing::WritePtx(path, ptx);
  const PointCloud c = ReadPointCloud(path);
  const PointCloud& ref = s.reference;
  EXPECT_EQ(c.format, "ptx");
  ASSERT_EQ(c.size(), ref.size());
  ASSERT_EQ(c.sensor_origins.size(), 3u);
  ASSERT_EQ(c.scans.size(), 3u);
  float worst = 0;
  for (size_t i = 0; i < ref.size(); ++i) {
    worst = std::max(worst, (c.points[i] - ref.points[i]).norm());
    ASSERT_EQ(c.origin_index[i], ref.origin_index[i]) << i;
    EXPECT_EQ(c.colors[i], ref.colors[i]) << i;
    EXPECT_NEAR(c.intensity[i], ref.intensity[i], 1e-4) << i;
  }
  EXPECT_LT(worst, 1e-5f);  // 1 um text + float rounding
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_LT((c.sensor_origins[k] - ref.sensor_origins[k]).norm(), 1e-6f);
    EXPECT_EQ(c.scans[k].points, s.members[k].size());
    EXPECT_EQ(c.scans[k].records, ptx[k].local.size());
  }
  EXPECT_NE(c.warnings.front().find("without return"), std::string::npos);
  std::filesystem::remove_all(dir);
}

const char* kHeader = "2\n2\n1 2 3\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n1 2 3 1\n";

TEST(PtxReader, TranslationAndNoReturn) {
  const std::string dir = TempDir("ptx_small");
  const PointCloud c = ReadPointCloud(WriteFile(
      dir + "/a.ptx", std::string(kHeader) + "1 0 0 0.5\n0 0 0 0.5\n0 1 0 0.2\n0 0 1 0.1\n"));
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c.points[0], Eigen::Vector3f(2, 2, 3));
  ASSERT_EQ(c.sensor_origins.size(), 1u);
  EXPECT_EQ(c.sensor_origins[0], Eigen::Vector3f(1, 2, 3));
  EXPECT_FLOAT_EQ(c.intensity[2], 0.1f);
}

TEST(PtxBadInput, TruncatedPointsNameTheLine) {
  const std::string dir = TempDir("ptx_bad_trunc");
  ExpectReadError(WriteFile(dir + "/t.ptx", std::string(kHeader) + "1 0 0 0.5\n0 1 0 0.5\n"),
                  "PTX line 13: truncated PTX: scan 0 header says 4 points, the file ends after 2");
}

TEST(PtxBadInput, TruncatedHeader) {
  const std::string dir = TempDir("ptx_bad_header");
  ExpectReadError(WriteFile(dir + "/h.ptx", "2\n2\n1 2 3\n1 0 0\n"),
                  "PTX line 5: file ends before the scanner axis");
  ExpectReadError(WriteFile(dir + "/r.ptx", "2\n2\n1 2 3\n1 0 0\n0 1 0\n0 0 1\n1 0 0\n"),
                  "PTX line 7: expected 4 numbers (the 4x4 transform row)");
  ExpectReadError(WriteFile(dir + "/c.ptx", "two\n2\n"), "PTX line 1: expected the column count");
}

// Found by fuzz_ptx: 10^12 columns in one row passed the size check (it allowed
// one row more than fits) and Reserve() threw std::bad_alloc instead of an Error.
TEST(PtxBadInput, HugeColumnCountInOneRow) {
  const std::string dir = TempDir("ptx_bad_columns");
  for (const char* cols : {"1000000000000\n1\n", "18446744073709551615\n1\n", "300\n1\n"})
    ExpectReadError(
        WriteFile(dir + "/c.ptx", std::string(cols) + std::string(kHeader).substr(4) + "1 0 0 0\n"),
        "more than the file holds");
  std::filesystem::remove_all(dir);
}

TEST(PtxBadInput, LyingCountsAndBadPoints) {
  const std::string dir = TempDir("ptx_bad_count");
  ExpectReadError(WriteFile(dir + "/l.ptx", std::string("100000\n100000\n") +
                                                std::string(kHeader).substr(4) + "1 0 0 0\n"),
                  "more than the file holds");
  ExpectReadError(WriteFile(dir + "/p.ptx", std::string(kHeader) + "1 0 0 0.5\n1 0 x 0.5\n"),
                  "PTX line 12: expected a point 'x y z intensity [r g b]'");
  ExpectReadError(WriteFile(dir + "/m.ptx", std::string(kHeader) + "1 0 0 0.5\n1 0 1 0.5 1 2 3\n"),
                  "PTX line 12: expected a point");
}

TEST(PtxBadInput, EveryTruncationIsAnErrorOrFewerScans) {
  const std::string dir = TempDir("ptx_bad_every");
  const std::string full = std::string(kHeader) + "1 0 0 0.5\n0 0 0 0.5\n0 1 0 0.2\n0 0 1 0.1\n";
  for (size_t cut = 1; cut + 1 < full.size(); ++cut) {
    const std::string p = WriteFile(dir + "/cut.ptx", full.substr(0, cut));
    try {
      const PointCloud c = ReadPointCloud(p);
      // A cut inside the last number can still parse as a shorter number.
      EXPECT_EQ(c.size(), 3u) << cut;
    } catch (const Error&) {
    }
  }
}

}  // namespace
}  // namespace scan2bim
