// Per-point labels of a Kinect v1 room sweep exported without sensor origins
// (bare x y z): the far floor and ceiling, sampled too sparsely at the end of
// the camera's range for the statistical outlier removal, keep their class.
#include <gtest/gtest.h>

#include <cstdio>

#include "pipeline_test_util.h"
#include "scan2bim/pipeline/convert.h"

namespace scan2bim {
namespace {

struct ClassScore {
  size_t truth = 0, as_other = 0, tp = 0, fp = 0;
  double Iou() const { return tp ? double(tp) / double(truth + fp) : 0.0; }
  double OtherShare() const { return truth ? double(as_other) / double(truth) : 1.0; }
};

ClassScore Score(const PointCloud& c, const ConvertResult& r, PointClass cls) {
  const auto& truth = c.int_fields.at("class");
  ClassScore s;
  for (size_t i = 0; i < c.size(); ++i) {
    const bool t = truth[i] == static_cast<int32_t>(cls);
    const bool p = r.point_class[i] == static_cast<int32_t>(cls);
    s.truth += t;
    s.tp += t && p;
    s.fp += !t && p;
    s.as_other += t && r.point_class[i] == static_cast<int32_t>(PointClass::kOther);
  }
  return s;
}

// A 9 x 6 m room (table, cupboard, door) swept from near its middle: its far
// floor and ceiling lie 4-5 m away, where a stride-8 sweep samples them
// 5-10 cm apart. Until the points of dropped voxels took their kept
// neighbours' planes, 1.0% of the floor and ceiling points were `other` here
// (IoU 0.984, 0.985; now 0.09% and 0.02%, IoU 0.993, 0.994); on the IFC
// bench's Kinect sweeps 0.9-4.4% (IfcOpenHouse ceiling IoU 0.953 -> 0.986).
TEST(ConvertKinect, FarFloorAndCeilingKeepTheirClass) {
  sim::SimulateOptions so;
  so.sensor = "kinect";
  so.kinect_pixel_stride = 8;
  PointCloud c = sim::Simulate(testing::BoxRoom(9.0, 6.0, 2.7), so).cloud;
  c.sensor_origins.clear();
  c.origin_index.clear();
  c.organized_width = c.organized_height = 0;
  const ConvertResult r = Convert(c, ConvertOptions());
  ASSERT_EQ(r.point_class.size(), c.size());
  for (PointClass cls : {PointClass::kFloor, PointClass::kCeiling}) {
    const ClassScore s = Score(c, r, cls);
    std::printf("class %d: %zu truth points, IoU %.4f, %.4f labelled other\n", int(cls), s.truth,
                s.Iou(), s.OtherShare());
    EXPECT_GT(s.Iou(), 0.99) << int(cls);
    EXPECT_LT(s.OtherShare(), 0.003) << int(cls);
  }
}

}  // namespace
}  // namespace scan2bim
