#include <gtest/gtest.h>

#include <cmath>

#include "format_test_util.h"
#include "scan2bim/formats/read_cloud.h"
#include "test_util.h"

namespace scan2bim {
namespace {

using testing::Bytes;
using testing::TempDir;
using testing::WriteFile;

TEST(formats_ply, AsciiOddOrderWithFacesAndComments) {
  std::string dir = TempDir("ply_ascii");
  std::string path = WriteFile(dir + "/a.ply",
                               "ply\r\n"
                               "format ascii 1.0\r\n"
                               "comment made by hand\r\n"
                               "obj_info test\r\n"
                               "element vertex 3\r\n"
                               "property uchar green\r\n"
                               "property float z\r\n"
                               "property int label\r\n"
                               "property float nx\r\n"
                               "property float ny\r\n"
                               "property float nz\r\n"
                               "property double x\r\n"
                               "property uchar red\r\n"
                               "property float y\r\n"
                               "property uchar blue\r\n"
                               "property float intensity\r\n"
                               "element face 1\r\n"
                               "property list uchar int vertex_indices\r\n"
                               "end_header\r\n"
                               "10 3 7 0 0 1 1 20 2 30 0.5\r\n"
                               "11 6 -2 1 0 0 4 21 5 31 0.25\r\n"
                               "12 9 0 0 1 0 7 22 8 32 1e-1\r\n"
                               "3 0 1 2\r\n");
  PointCloud c = ReadPointCloud(path);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c.format, "ply");
  EXPECT_EQ(c.source_path, path);
  EXPECT_EQ(c.points[0], Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(c.points[2], Eigen::Vector3f(7, 8, 9));
  ASSERT_TRUE(c.has_normals());
  EXPECT_EQ(c.normals[1], Eigen::Vector3f(1, 0, 0));
  ASSERT_TRUE(c.has_colors());
  EXPECT_EQ(c.colors[1], (std::array<uint8_t, 3>{21, 11, 31}));
  ASSERT_EQ(c.intensity.size(), 3u);
  EXPECT_FLOAT_EQ(c.intensity[2], 0.1f);
  ASSERT_EQ(c.int_fields.count("label"), 1u);
  EXPECT_EQ(c.int_fields["label"], (std::vector<int32_t>{7, -2, 0}));
  EXPECT_EQ(c.int_fields.size(), 1u);  // colours are not int fields
  EXPECT_EQ(c.fields.size(), 11u);
  EXPECT_EQ(c.fields[0], "green");
  EXPECT_TRUE(c.offset.isZero());
}

// One vertex record of every PLY scalar type, in either byte order.
std::string AllTypesPly(bool big_endian) {
  Bytes b;
  b.raw(std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
        " 1.0\n"
        "element face 2\n"
        "property list uchar int vertex_indices\n"
        "property uchar flags\n"
        "element vertex 2\n"
        "property char c\n"
        "property int8 c8\n"
        "property uchar uc\n"
        "property short s\n"
        "property ushort us\n"
        "property int16 s16\n"
        "property uint u\n"
        "property uint32 u32\n"
        "property float32 z\n"
        "property float64 y\n"
        "property double x\n"
        "property int room\n"
        "element edge 1\n"
        "property int vertex1\n"
        "property int vertex2\n"
        "end_header\n");
  auto put = [&](auto v) {
    if (big_endian) {
      b.be(v);
    } else {
      b.le(v);
    }
  };
  // faces first: the reader must step over the lists.
  put(uint8_t{3}), put(int32_t{0}), put(int32_t{1}), put(int32_t{1}), put(uint8_t{9});
  put(uint8_t{4});
  for (int i = 0; i < 4; ++i) put(int32_t{i});
  put(uint8_t{8});
  for (int v = 0; v < 2; ++v) {
    put(int8_t(-5 - v)), put(int8_t(6)), put(uint8_t(200)), put(int16_t(-3000)),
        put(uint16_t(60000)), put(int16_t(7)), put(uint32_t(4000000000u)), put(uint32_t(8)),
        put(float(3.5f + v)), put(double(2.25)), put(double(-1.125 * (v + 1))), put(int32_t(42));
  }
  put(int32_t{0}), put(int32_t{1});
  return b.str();
}

void CheckAllTypes(const PointCloud& c) {
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.points[0], Eigen::Vector3f(-1.125f, 2.25f, 3.5f));
  EXPECT_EQ(c.points[1], Eigen::Vector3f(-2.25f, 2.25f, 4.5f));
  const auto& f = c.int_fields;
  EXPECT_EQ(f.at("c"), (std::vector<int32_t>{-5, -6}));
  EXPECT_EQ(f.at("c8")[0], 6);
  EXPECT_EQ(f.at("uc")[0], 200);
  EXPECT_EQ(f.at("s")[0], -3000);
  EXPECT_EQ(f.at("us")[0], 60000);
  EXPECT_EQ(f.at("s16")[0], 7);
  EXPECT_EQ(f.at("u32")[1], 8);
  EXPECT_EQ(f.at("room"), (std::vector<int32_t>{42, 42}));
  EXPECT_EQ(f.count("u"), 1u);
  EXPECT_FALSE(c.has_colors());
  EXPECT_FALSE(c.has_normals());
}

TEST(formats_ply, BinaryLittleEndianAllTypesFacesFirst) {
  std::string path = WriteFile(TempDir("ply_le") + "/le.ply", AllTypesPly(false));
  CheckAllTypes(ReadPointCloud(path));
}

TEST(formats_ply, BinaryBigEndianAllTypesFacesFirst) {
  std::string path = WriteFile(TempDir("ply_be") + "/be.ply", AllTypesPly(true));
  CheckAllTypes(ReadPointCloud(path));
}

TEST(formats_ply, FloatColoursScalarIntensityAndScalarFields) {
  Bytes b;
  b.raw(
      "ply\nformat binary_little_endian 1.0\nelement vertex 2\n"
      "property float x\nproperty float y\nproperty float z\n"
      "property float red\nproperty float green\nproperty float blue\nproperty float alpha\n"
      "property float scalar_intensity\nproperty int scalar_class\nproperty float scalar_dist\n"
      "end_header\n");
  for (int i = 0; i < 2; ++i) {
    b.le(float(i))
        .le(0.f)
        .le(0.f)
        .le(1.f)
        .le(0.5f)
        .le(0.f)
        .le(1.f)
        .le(7.5f)
        .le(int32_t(i + 3))
        .le(0.1f);
  }
  PointCloud c = ReadPointCloud(WriteFile(TempDir("ply_fc") + "/c.ply", b.str()));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.colors[0], (std::array<uint8_t, 3>{255, 128, 0}));
  EXPECT_FLOAT_EQ(c.intensity[1], 7.5f);
  // CloudCompare's scalar_<name> is the field <name> (the labels.ply contract).
  EXPECT_EQ(c.int_fields.at("class"), (std::vector<int32_t>{3, 4}));
  EXPECT_EQ(c.int_fields.count("scalar_dist"), 0u);  // float scalar fields are not kept
}

TEST(formats_ply, ScalarPrefixKeptWhenTheBareNameExists) {
  std::string path = WriteFile(TempDir("ply_scalar_both") + "/c.ply",
                               "ply\nformat ascii 1.0\nelement vertex 1\n"
                               "property float x\nproperty float y\nproperty float z\n"
                               "property int class\nproperty int scalar_class\n"
                               "property int scalar_room\nend_header\n0 0 0 1 2 3\n");
  PointCloud c = ReadPointCloud(path);
  EXPECT_EQ(c.int_fields.at("class"), (std::vector<int32_t>{1}));
  EXPECT_EQ(c.int_fields.at("scalar_class"), (std::vector<int32_t>{2}));
  EXPECT_EQ(c.int_fields.at("room"), (std::vector<int32_t>{3}));
}

TEST(formats_ply, SixteenBitColoursScaled) {
  std::string path = WriteFile(TempDir("ply_c16") + "/c.ply",
                               "ply\nformat ascii 1.0\nelement vertex 2\n"
                               "property float x\nproperty float y\nproperty float z\n"
                               "property ushort red\nproperty ushort green\nproperty ushort blue\n"
                               "end_header\n0 0 0 65535 0 32896\n1 1 1 256 512 0\n");
  PointCloud c = ReadPointCloud(path);
  EXPECT_EQ(c.colors[0], (std::array<uint8_t, 3>{255, 0, 128}));
  EXPECT_EQ(c.colors[1], (std::array<uint8_t, 3>{1, 2, 0}));
}

TEST(formats_ply, SensorOriginsAndStations) {
  std::string path = WriteFile(TempDir("ply_orig") + "/o.ply",
                               "ply\nformat ascii 1.0\n"
                               "comment scan2bim sensor_origin 1 2 1.5\n"
                               "comment scan2bim sensor_origin -4 0.5 1.25\n"
                               "element vertex 3\n"
                               "property float x\nproperty float y\nproperty float z\n"
                               "property int station\nend_header\n"
                               "0 0 0 1\n1 1 1 0\n2 2 2 1\n");
  PointCloud c = ReadPointCloud(path);
  ASSERT_EQ(c.sensor_origins.size(), 2u);
  EXPECT_EQ(c.sensor_origins[1], Eigen::Vector3f(-4, 0.5f, 1.25f));
  EXPECT_EQ(c.origin_index, (std::vector<int32_t>{1, 0, 1}));
  EXPECT_EQ(c.int_fields.count("station"), 0u);
  EXPECT_EQ(*c.OriginOf(1), Eigen::Vector3f(1, 2, 1.5f));
}

TEST(formats_ply, StationWithoutOriginsIsAnIntField) {
  std::string path = WriteFile(TempDir("ply_st") + "/s.ply",
                               "ply\nformat ascii 1.0\n"
                               "comment scan2bim sensor_origin 1 2 3\n"
                               "element vertex 2\n"
                               "property float x\nproperty float y\nproperty float z\n"
                               "property int station\nend_header\n0 0 0 5\n1 1 1 0\n");
  PointCloud c = ReadPointCloud(path);
  ASSERT_EQ(c.sensor_origins.size(), 1u);
  EXPECT_TRUE(c.origin_index.empty());  // 5 does not index one origin
  EXPECT_EQ(c.int_fields.at("station"), (std::vector<int32_t>{5, 0}));
  EXPECT_FALSE(c.warnings.empty());
}

TEST(formats_ply, VertexWithListProperty) {
  Bytes b;
  b.raw(
      "ply\nformat binary_little_endian 1.0\nelement vertex 2\n"
      "property float x\nproperty list uchar float extra\nproperty float y\nproperty float z\n"
      "property uchar label\nend_header\n");
  b.le(1.f).le(uint8_t{2}).le(9.f).le(9.f).le(2.f).le(3.f).le(uint8_t{5});
  b.le(4.f).le(uint8_t{0}).le(5.f).le(6.f).le(uint8_t{6});
  PointCloud c = ReadPointCloud(WriteFile(TempDir("ply_vl") + "/v.ply", b.str()));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.points[0], Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(c.points[1], Eigen::Vector3f(4, 5, 6));
  EXPECT_EQ(c.int_fields.at("label"), (std::vector<int32_t>{5, 6}));
}

TEST(formats_ply, NonFinitePointsDropped) {
  std::string path = WriteFile(TempDir("ply_nan") + "/n.ply",
                               "ply\nformat ascii 1.0\nelement vertex 4\n"
                               "property float x\nproperty float y\nproperty float z\n"
                               "property uchar label\nend_header\n"
                               "nan 0 0 1\n1 1 1 2\n2 inf 2 3\n3 3 3 4\n");
  PointCloud c = ReadPointCloud(path);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.dropped_nonfinite, 2u);
  EXPECT_EQ(c.points[1], Eigen::Vector3f(3, 3, 3));
  EXPECT_EQ(c.int_fields.at("label"), (std::vector<int32_t>{2, 4}));
  ASSERT_FALSE(c.warnings.empty());
  EXPECT_NE(c.warnings[0].find("2 points"), std::string::npos);
}

TEST(formats_ply, LargeDoubleCoordinatesGetAnOffset) {
  Bytes b;
  b.raw(
      "ply\nformat binary_little_endian 1.0\nelement vertex 2\n"
      "property double x\nproperty double y\nproperty double z\nend_header\n");
  b.le(500000.25).le(5400000.5).le(120.75).le(500010.5).le(5400003.0).le(121.0);
  PointCloud c = ReadPointCloud(WriteFile(TempDir("ply_geo") + "/g.ply", b.str()));
  EXPECT_EQ(c.offset, Eigen::Vector3d(500000, 5400000, 120));
  EXPECT_EQ(c.points[0], Eigen::Vector3f(0.25f, 0.5f, 0.75f));
  EXPECT_EQ(c.points[1], Eigen::Vector3f(10.5f, 3.0f, 1.0f));
}

}  // namespace
}  // namespace scan2bim
