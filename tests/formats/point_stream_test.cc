// PointStream: chunked reads give exactly the whole-file read, for every
// chunked format; PlyChunkWriter writes WritePointCloudPly's bytes.
#include "scan2bim/formats/point_stream.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "format_test_util.h"
#include "las_test_util.h"
#include "scan2bim/formats/read_cloud.h"
#include "scan2bim/formats/write_ply.h"
#include "test_util.h"

namespace scan2bim {
namespace {

using testing::TempDir;
using testing::WriteFile;

// 3000 points on a slanted grid with every attribute and two stations.
PointCloud Synthetic() {
  PointCloud c;
  for (int i = 0; i < 3000; ++i) {
    c.points.emplace_back(0.01f * (i % 60), 0.02f * (i / 60), 0.001f * i);
    c.normals.emplace_back(0, 0, 1);
    c.colors.push_back({uint8_t(i % 256), uint8_t(i % 7), 200});
    c.intensity.push_back(0.5f * (i % 10));
    c.int_fields["label"].push_back(i % 5);
    c.origin_index.push_back(i < 1700 ? 0 : 1);
  }
  c.sensor_origins = {{0, 0, 1.5f}, {2, 1, 1.5f}};
  return c;
}

// The whole read and the chunks of `chunk` records concatenated.
struct Both {
  PointCloud whole, streamed;
  size_t chunks = 0;
};

Both ReadBoth(const std::string& path, size_t chunk) {
  Both b;
  b.whole = ReadPointCloud(path);
  auto s = PointStream::Open(path);
  EXPECT_TRUE(s->streamed());
  PointCloud c;
  PointCloud& all = b.streamed;
  while (s->Next(chunk, &c)) {
    ++b.chunks;
    EXPECT_LE(c.size(), chunk);
    all.points.insert(all.points.end(), c.points.begin(), c.points.end());
    all.normals.insert(all.normals.end(), c.normals.begin(), c.normals.end());
    all.colors.insert(all.colors.end(), c.colors.begin(), c.colors.end());
    all.intensity.insert(all.intensity.end(), c.intensity.begin(), c.intensity.end());
    all.origin_index.insert(all.origin_index.end(), c.origin_index.begin(), c.origin_index.end());
    for (const auto& [n, v] : c.int_fields) {
      auto& out = all.int_fields[n];
      out.insert(out.end(), v.begin(), v.end());
    }
    EXPECT_EQ(c.offset, s->header().offset);
  }
  PointCloud h = s->header();
  FinishStream(*s, all.size(), &h);
  all.offset = h.offset;
  all.sensor_origins = h.sensor_origins;
  all.warnings = h.warnings;
  all.dropped_nonfinite = h.dropped_nonfinite;
  all.fields = h.fields;
  all.format = h.format;
  return b;
}

void ExpectSame(const Both& b) {
  const PointCloud &w = b.whole, &s = b.streamed;
  EXPECT_GT(b.chunks, 2u);
  EXPECT_EQ(w.points, s.points);
  EXPECT_EQ(w.normals, s.normals);
  EXPECT_EQ(w.colors, s.colors);
  EXPECT_EQ(w.intensity, s.intensity);
  EXPECT_EQ(w.origin_index, s.origin_index);
  EXPECT_EQ(w.int_fields, s.int_fields);
  EXPECT_EQ(w.offset, s.offset);
  EXPECT_EQ(w.sensor_origins, s.sensor_origins);
  EXPECT_EQ(w.dropped_nonfinite, s.dropped_nonfinite);
  EXPECT_EQ(w.warnings, s.warnings);
  EXPECT_EQ(w.fields, s.fields);
  EXPECT_EQ(w.format, s.format);
}

TEST(formats_point_stream, BinaryPlyChunksEqualTheWholeRead) {
  const std::string path = TempDir("stream_ply") + "/a.ply";
  PointCloud c = Synthetic();
  c.offset = Eigen::Vector3d(500000, 4000000, 10);  // doubles and an offset comment
  WritePointCloudPly(path, c);
  Both b = ReadBoth(path, 777);
  ExpectSame(b);
  EXPECT_EQ(b.whole.size(), 3000u);
  EXPECT_EQ(b.whole.origin_index.size(), 3000u);
}

TEST(formats_point_stream, AsciiPlyWithListsAndNaNChunksEqualTheWholeRead) {
  std::ostringstream f;
  f << "ply\nformat ascii 1.0\nelement face 2\nproperty list uchar int idx\n"
    << "element vertex 2000\nproperty float x\nproperty float y\nproperty float z\n"
    << "property list uchar float extra\nproperty uchar red\nproperty uchar green\n"
    << "property uchar blue\nend_header\n3 0 1 2\n2 3 4\n";
  for (int i = 0; i < 2000; ++i) {
    if (i % 97 == 5) {
      f << "nan 0 0 1 9 1 2 3\n";
    } else {
      const char* items[] = {"", " 7", " 7 8"};
      f << i * 0.01 << " " << (i % 13) * 0.1 << " 1.5 " << (i % 3) << items[i % 3] << " "
        << (i % 256) << " 3 4\n";
    }
  }
  const std::string path = WriteFile(TempDir("stream_ply_ascii") + "/a.ply", f.str());
  Both b = ReadBoth(path, 300);
  ExpectSame(b);
  EXPECT_GT(b.whole.dropped_nonfinite, 0u);
}

TEST(formats_point_stream, TextChunksEqualTheWholeRead) {
  std::ostringstream f;
  f << "// x y z intensity label\n";
  for (int i = 0; i < 2500; ++i) {
    if (i == 1234) f << "# a comment in the data\n";
    if (i % 500 == 7) {
      f << "nan 1 2 3 4\n";
      continue;
    }
    f << 300000.0 + i * 0.01 << " " << 5000000.0 + (i % 17) * 0.1 << " 2.5 " << i % 100 << " "
      << i % 9 << "\n";
  }
  const std::string path = WriteFile(TempDir("stream_text") + "/a.xyz", f.str());
  Both b = ReadBoth(path, 400);
  ExpectSame(b);
  EXPECT_EQ(b.whole.int_fields.count("label"), 1u);
  EXPECT_FALSE(b.whole.offset.isZero());
}

TEST(formats_point_stream, LasChunksEqualTheWholeRead) {
  testing::LasSpec spec;
  spec.format = 2;
  std::vector<testing::LasPoint> pts;
  for (int i = 0; i < 2100; ++i) {
    testing::LasPoint p{i * 0.01, (i % 31) * 0.1, 1.0 + (i % 5) * 0.1};
    p.intensity = static_cast<uint16_t>(i);
    p.classification = static_cast<uint8_t>(i % 7);
    p.r = static_cast<uint16_t>(i * 20), p.g = 300, p.b = 65535;  // 16-bit colours
    pts.push_back(p);
  }
  const std::string path = WriteFile(TempDir("stream_las") + "/a.las", MakeLas(spec, pts));
  ExpectSame(ReadBoth(path, 500));
}

TEST(formats_point_stream, BadDataFailsInTheChunkThatHoldsIt) {
  std::ostringstream f;
  for (int i = 0; i < 1000; ++i) f << i * 0.01 << " 1 2\n";
  f << "1 2 oops\n";
  const std::string path = WriteFile(TempDir("stream_bad") + "/a.xyz", f.str());
  testing::ExpectReadError(path, "line 1001: non-numeric value");
  auto s = PointStream::Open(path);
  PointCloud c;
  EXPECT_TRUE(s->Next(600, &c));
  EXPECT_EQ(c.size(), 600u);
  try {
    s->Next(600, &c);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("line 1001: non-numeric value"), std::string::npos);
  }
  // A lying header is refused when the stream opens, as by the whole read.
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 100\n"
      "property float x\nproperty float y\nproperty float z\nend_header\n";
  ply += std::string(12 * 10, '\0');
  const std::string lying = WriteFile(TempDir("stream_bad") + "/b.ply", ply);
  testing::ExpectReadError(lying, "truncated PLY data");
  EXPECT_THROW(PointStream::Open(lying), Error);
}

TEST(formats_point_stream, ChunkWriterWritesTheWholeWritersBytes) {
  const std::string dir = TempDir("stream_writer");
  PointCloud c = Synthetic();
  c.offset = Eigen::Vector3d(1000, 20000, 0);
  WritePointCloudPly(dir + "/whole.ply", c);
  {
    PlyChunkWriter w(dir + "/chunks.ply", c);
    std::vector<uint32_t> a, b;
    for (uint32_t i = 0; i < 1000; ++i) a.push_back(i);
    for (uint32_t i = 1000; i < 3000; ++i) b.push_back(i);
    w.Append(c, a);
    w.Append(c, b);
    EXPECT_EQ(w.size(), 3000u);
    w.Finish();
  }
  auto slurp = [](const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(slurp(dir + "/whole.ply"), slurp(dir + "/chunks.ply"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/chunks.ply.records." + std::to_string(getpid())));
}

TEST(formats_point_stream, PeekNamesTheDeclaredCountAndOrigins) {
  const std::string path = TempDir("stream_peek") + "/a.ply";
  WritePointCloudPly(path, Synthetic());
  const CloudSize s = PeekCloudSize(path);
  EXPECT_EQ(s.points, 3000u);
  EXPECT_TRUE(s.exact);
  EXPECT_TRUE(s.origins);
}

}  // namespace
}  // namespace scan2bim
