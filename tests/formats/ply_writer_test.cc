#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "format_test_util.h"
#include "scan2bim/formats/read_cloud.h"
#include "scan2bim/formats/write_ply.h"
#include "test_util.h"

namespace scan2bim {
namespace {

using testing::TempDir;

PointCloud FullCloud() {
  PointCloud c;
  for (int i = 0; i < 100; ++i) {
    c.points.emplace_back(0.1f * i, -0.37f * i, 1.0f / (i + 1));
    c.normals.emplace_back(0, std::sin(0.1f * i), std::cos(0.1f * i));
    c.colors.push_back({uint8_t(i), uint8_t(255 - i), uint8_t(2 * i)});
    c.intensity.push_back(0.01f * i);
    c.int_fields["label"].push_back(i % 7 - 3);
    c.int_fields["room"].push_back(i / 10);
    c.origin_index.push_back(i % 3);
  }
  c.sensor_origins = {{0, 0, 1.5f}, {3.25f, -1, 1.4f}, {0.1f, 0.2f, 0.3f}};
  return c;
}

void ExpectSameCloud(const PointCloud& a, const PointCloud& b) {
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.offset, b.offset);
  EXPECT_EQ(a.normals, b.normals);
  EXPECT_EQ(a.colors, b.colors);
  EXPECT_EQ(a.intensity, b.intensity);
  EXPECT_EQ(a.int_fields, b.int_fields);
  EXPECT_EQ(a.sensor_origins, b.sensor_origins);
  EXPECT_EQ(a.origin_index, b.origin_index);
}

TEST(formats_ply_writer, RoundTripFloat) {
  std::string path = TempDir("plyw_f") + "/c.ply";
  PointCloud c = FullCloud();
  WritePointCloudPly(path, c);
  PointCloud r = ReadPointCloud(path);
  ExpectSameCloud(c, r);
  EXPECT_EQ(r.dropped_nonfinite, 0u);
  EXPECT_TRUE(r.warnings.empty());
  // Binary little-endian with float positions when there is no offset.
  std::ifstream in(path, std::ios::binary);
  std::string head((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(head.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
  EXPECT_NE(head.find("property float x\n"), std::string::npos);
  EXPECT_NE(head.find("comment scan2bim sensor_origin 3.25 -1 "), std::string::npos);
  EXPECT_NE(head.find("property int station\n"), std::string::npos);
}

TEST(formats_ply_writer, RoundTripWithOffsetUsesDoubles) {
  std::string path = TempDir("plyw_d") + "/c.ply";
  PointCloud c = FullCloud();
  c.offset = Eigen::Vector3d(512000, 5400000, 100);
  WritePointCloudPly(path, c);
  PointCloud r = ReadPointCloud(path);
  ExpectSameCloud(c, r);
  std::ifstream in(path, std::ios::binary);
  std::string head((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(head.find("property double x\n"), std::string::npos);
  EXPECT_NE(head.find("comment scan2bim sensor_origin 512000 5400000 101.5\n"), std::string::npos);
}

TEST(formats_ply_writer, RoundTripMinimalAndSingleOrigin) {
  std::string path = TempDir("plyw_min") + "/m.ply";
  PointCloud c;
  c.points = {{1, 2, 3}, {4, 5, 6}};
  c.sensor_origins = {{0, 0, 0}};
  WritePointCloudPly(path, c);
  PointCloud r = ReadPointCloud(path);
  ExpectSameCloud(c, r);
  EXPECT_FALSE(r.has_normals());
  EXPECT_FALSE(r.has_colors());
}

TEST(formats_ply_writer, MismatchedAttributeSizesThrow) {
  std::string path = TempDir("plyw_bad") + "/b.ply";
  PointCloud c;
  c.points = {{1, 2, 3}, {4, 5, 6}};
  c.intensity = {1};
  EXPECT_THROW(WritePointCloudPly(path, c), Error);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(formats_ply_writer, LabelsContract) {
  std::string dir = TempDir("plyw_labels");
  std::string path = dir + "/labels.ply";
  std::vector<Eigen::Vector3d> pts = {{1.5, 2, 3}, {-1, 0.25, 8}, {0, 0, 0}};
  std::vector<int32_t> cls = {1, 3, 0}, room = {-1, 2, 2};
  WriteLabelsPly(path, pts, {{"class", &cls}, {"room", &room}});
  std::ifstream in(path, std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(in)), {});
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
      "property float x\nproperty float y\nproperty float z\n"
      "property int scalar_class\nproperty int scalar_room\nend_header\n";
  ASSERT_EQ(all.substr(0, header.size()), header);
  EXPECT_EQ(all.size(), header.size() + 3 * 20);
  PointCloud r = ReadPointCloud(path);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r.points[1], Eigen::Vector3f(-1, 0.25f, 8));
  EXPECT_EQ(r.int_fields.at("class"), cls);
  EXPECT_EQ(r.int_fields.at("room"), room);
  EXPECT_EQ(r.fields, (std::vector<std::string>{"x", "y", "z", "scalar_class", "scalar_room"}));
  // No temporary files left beside it.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);
}

TEST(formats_ply_writer, LabelsSizeMismatchThrows) {
  std::string path = TempDir("plyw_labels_bad") + "/labels.ply";
  std::vector<Eigen::Vector3d> pts = {{1, 2, 3}};
  std::vector<int32_t> cls = {1, 2};
  try {
    WriteLabelsPly(path, pts, {{"class", &cls}});
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.stage(), "write");
    EXPECT_NE(std::string(e.what()).find("class"), std::string::npos);
  }
}

}  // namespace
}  // namespace scan2bim
