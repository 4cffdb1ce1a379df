// A simulated three-station scan converted from E57 and from PTX (test
// writers, one scan per station with its pose) gives the labels and model of
// the same scan converted from PLY with its sensor origins.
#include <gtest/gtest.h>

#include <filesystem>

#include "formats/station_scans.h"
#include "scan2bim/formats/write_ply.h"
#include "scan2bim/pipeline/convert.h"
#include "test_util.h"

namespace scan2bim {
namespace {

std::map<int, int> PlanesPerClass(const ConvertResult& r) {
  std::map<int, int> n;
  for (const Plane& p : r.model.planes) ++n[int(p.cls)];
  return n;
}

double Agreement(const ConvertResult& a, const ConvertResult& b) {
  size_t same = 0;
  for (size_t i = 0; i < a.point_class.size(); ++i) same += a.point_class[i] == b.point_class[i];
  return a.point_class.empty() ? 0.0 : double(same) / double(a.point_class.size());
}

TEST(ScanFormats, E57AndPtxConvertLikeThePlyWithOrigins) {
  const testing::StationScans s = testing::SimulatedStations(0.6);
  const std::string dir = testing::TempDir("scan_formats");
  const std::string ply = dir + "/ref.ply", e57 = dir + "/ref.e57", ptx = dir + "/ref.ptx";
  WritePointCloudPly(ply, s.reference);
  testing::E57TestWriter().Write(e57, testing::ToE57(s));
  testing::WritePtx(ptx, testing::ToPtx(s));

  const PointCloud from_ply = ReadPointCloud(ply);
  ASSERT_EQ(from_ply.sensor_origins.size(), 3u);
  const ConvertResult ref = Convert(from_ply, ConvertOptions());
  for (const std::string& path : {e57, ptx}) {
    const PointCloud c = ReadPointCloud(path);
    ASSERT_EQ(c.size(), from_ply.size()) << path;
    const ConvertResult r = Convert(c, ConvertOptions());
    ASSERT_EQ(r.point_class.size(), ref.point_class.size()) << path;
    const double agree = Agreement(ref, r);
    std::printf("%s: class agreement with the PLY %.5f, %zu planes, %zu rooms\n", path.c_str(),
                agree, r.model.planes.size(), r.model.rooms.size());
    EXPECT_GE(agree, 0.99) << path;
    EXPECT_EQ(PlanesPerClass(r), PlanesPerClass(ref)) << path;
    EXPECT_EQ(r.model.rooms.size(), ref.model.rooms.size()) << path;
    EXPECT_EQ(r.origins.keep, ref.origins.keep) << path;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace scan2bim
