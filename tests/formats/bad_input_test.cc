// Every malformed input gives Error("read", path, cause); none crashes or hangs.
#include <gtest/gtest.h>

#include <filesystem>

#include "format_test_util.h"
#include "las_test_util.h"
#include "scan2bim/formats/point_stream.h"
#include "scan2bim/formats/read_cloud.h"
#include "test_util.h"

namespace scan2bim {
namespace {

using testing::Bytes;
using testing::ExpectReadError;
using testing::LasSpec;
using testing::MakeLas;
using testing::TempDir;
using testing::WriteFile;

std::string File(const std::string& name, const std::string& content) {
  return WriteFile(TempDir("bad") + "/" + name, content);
}

const char* kPlyXyz =
    "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n";

TEST(formats_bad_input, MissingFile) {
  ExpectReadError(TempDir("bad_missing") + "/nope.ply", "No such file");
}

TEST(formats_bad_input, Directory) { ExpectReadError(TempDir("bad_dir"), "is a directory"); }

TEST(formats_bad_input, EmptyFile) { ExpectReadError(File("empty.ply", ""), "file is empty"); }

TEST(formats_bad_input, UnknownExtensionAndBinaryContent) {
  ExpectReadError(File("blob.bin", std::string("\x01\x02\x00\xff junk", 9)), "unknown format");
}

// Text in a .ply / .pcd / .las file that is no text cloud either: the
// extension's reader says what is wrong (a broken header), whole or streamed.
TEST(formats_bad_input, BrokenHeaderOfTextContentNamesTheFormat) {
  const std::string dir = TempDir("bad_header");
  const std::string ply = File(
      "broken.ply", std::string("plx\nformat ascii 1.0\n") + kPlyXyz + "0 0 0\n1 0 0\n0 1 0\n");
  ExpectReadError(ply, "not a PLY file (first line is not 'ply') (read as text instead: line 2");
  ExpectReadError(WriteFile(dir + "/broken.pcd", "# .PCD v0.7\nVERSON 0.7\nFIELDS x y z\n0 0 0\n"),
                  "PCD header line 2: unknown keyword 'VERSON'");
  const std::string las = WriteFile(dir + "/broken.las", "garbage header\n1 2 3\n");
  ExpectReadError(las, "not a LAS file");
  for (const std::string& path : {ply, las}) {
    try {
      PointStream::Open(path);
      ADD_FAILURE() << "no error streaming " << path;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("(read as text instead: "), std::string::npos)
          << e.what();
    }
  }
  // A text cloud named .ply is still read, with a warning.
  const PointCloud c = ReadPointCloud(WriteFile(dir + "/text.ply", "0 0 0\n1 0 0\n0 1 0\n"));
  EXPECT_EQ(c.size(), 3u);
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(c.warnings[0].find("content is xyz"), std::string::npos) << c.warnings[0];
}

TEST(formats_bad_input, UnknownForcedFormat) {
  ReadOptions o;
  o.format = "e58";
  EXPECT_THROW(o.Check(), Error);
}

TEST(formats_bad_input, PlyTruncatedBinary) {
  std::string s = std::string("ply\nformat binary_little_endian 1.0\n") + kPlyXyz;
  s += Bytes().le(1.f).le(2.f).le(3.f).le(4.f).str();  // 1.33 of 3 vertices
  ExpectReadError(File("trunc.ply", s), "truncated PLY data: header says 3 vertex");
}

TEST(formats_bad_input, PlyTruncatedAscii) {
  ExpectReadError(File("trunc_a.ply", std::string("ply\nformat ascii 1.0\n") + kPlyXyz +
                                          "1.0 2.0 3.0\n4.0 5.0 6.0\n7.0 8.0\n"),
                  "header says 3 vertex elements, found 2");
}

TEST(formats_bad_input, PlyHeaderCountLies) {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 999999999999999\n"
      "property float x\nproperty float y\nproperty float z\nend_header\n" +
      std::string(24, '\0');
  ExpectReadError(File("lie.ply", s), "header says 999999999999999 vertex");
  std::string a =
      "ply\nformat ascii 1.0\nelement vertex 18446744073709551615\n"
      "property float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n";
  ExpectReadError(File("lie_a.ply", a), "can hold at most");
}

TEST(formats_bad_input, PlyFaceListLies) {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement face 1\n"
      "property list uint int vertex_indices\n" +
      std::string(kPlyXyz);
  s += Bytes().le(uint32_t{4000000000u}).le(int32_t{1}).str();
  ExpectReadError(File("face.ply", s), "truncated or corrupt PLY data in face element 0");
}

TEST(formats_bad_input, PlyUnknownPropertyType) {
  ExpectReadError(File("type.ply",
                       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                       "property quad y\nproperty float z\nend_header\n1 2 3\n"),
                  "unknown property type 'quad'");
}

TEST(formats_bad_input, PlyMissingXyz) {
  ExpectReadError(File("noz.ply",
                       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                       "property float y\nend_header\n1 2\n"),
                  "lacks an x, y or z");
  ExpectReadError(File("xxz.ply",
                       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                       "property float x\nproperty float z\nend_header\n1 2 3\n"),
                  "lacks an x, y or z");
}

TEST(formats_bad_input, PlyNoEndHeader) {
  ExpectReadError(File("noend.ply", "ply\nformat ascii 1.0\nelement vertex 1\n"), "no end_header");
}

TEST(formats_bad_input, PlyNonNumericAscii) {
  ExpectReadError(
      File("nn.ply", std::string("ply\nformat ascii 1.0\n") + kPlyXyz + "1 2 3\n4 five 6\n7 8 9\n"),
      "line 9: non-numeric value 'five' for property 'y'");
}

TEST(formats_bad_input, PlyNoVertexElement) {
  ExpectReadError(File("nov.ply",
                       "ply\nformat ascii 1.0\nelement face 0\n"
                       "property list uchar int vertex_indices\nend_header\n"),
                  "no vertex element");
}

TEST(formats_bad_input, AllPointsNonFinite) {
  ExpectReadError(File("nan.xyz", "nan nan nan\ninf 0 0\n"), "no finite points");
  ExpectReadError(File("zero.ply",
                       "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\n"
                       "property float y\nproperty float z\nend_header\n"),
                  "no finite points");
}

TEST(formats_bad_input, TextNonNumericToken) {
  ExpectReadError(File("nn.xyz", "1 2 3\n4 5 6\n7 x8 9\n"), "line 3: non-numeric value 'x8'");
}

TEST(formats_bad_input, TextInconsistentColumns) {
  ExpectReadError(File("cols.xyz", "1 2 3\n4 5\n"), "line 2: expected 3 values, found 2");
  ExpectReadError(File("cols2.xyz", "1 2 3\n4 5 6 7\n"), "line 2: more than the 3 values");
}

TEST(formats_bad_input, TextTooFewColumns) {
  ExpectReadError(File("two.xyz", "1 2\n3 4\n"), "expected at least 3 values");
}

TEST(formats_bad_input, TextHeaderWithoutXyz) {
  ExpectReadError(File("hdr.csv", "a,b,c\n1,2,3\n"), "no x, y and z columns");
}

TEST(formats_bad_input, TextWithoutNumbers) {
  ExpectReadError(File("words.txt", "hello\n"), "no lines of numbers");
}

const char* kPcdHeader =
    "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 4\nHEIGHT 1\n"
    "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\n";

TEST(formats_bad_input, PcdTruncatedBinary) {
  ExpectReadError(File("t.pcd", std::string(kPcdHeader) + "DATA binary\n" + std::string(30, '\0')),
                  "header says 4 points, the file holds 2");
}

TEST(formats_bad_input, PcdTruncatedAscii) {
  ExpectReadError(File("ta.pcd", std::string(kPcdHeader) +
                                     "DATA ascii\n1.0 2.0 3.0\n4.0 5.0 6.0\n7.0 8.0 9.0\n"),
                  "header says 4 points, the file holds 3");
}

TEST(formats_bad_input, PcdPointsLie) {
  std::string h =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 4000000000\n"
      "HEIGHT 1\nPOINTS 4000000000\n";
  ExpectReadError(File("lie.pcd", h + "DATA binary\n" + std::string(24, '\0')),
                  "header says 4000000000 points");
  ExpectReadError(File("lie_a.pcd", h + "DATA ascii\n1 2 3\n"), "can hold at most");
  // A compressed block claiming far more than LZF can expand to.
  std::string block = Bytes().le(uint32_t{4}).le(uint32_t{48000000}).le(uint32_t{0}).str();
  std::string h2 =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 4000000\n"
      "HEIGHT 1\nPOINTS 4000000\n";
  ExpectReadError(File("lie_c.pcd", h2 + "DATA binary_compressed\n" + block), "implausible size");
}

TEST(formats_bad_input, PcdCorruptCompressedData) {
  std::string block =
      Bytes().le(uint32_t{8}).le(uint32_t{48}).raw("\xff\xff\xff\xff\xff\xff\xff\xff").str();
  ExpectReadError(File("lzf.pcd", std::string(kPcdHeader) + "DATA binary_compressed\n" + block),
                  "LZF decompression failed");
  ExpectReadError(File("lzf2.pcd", std::string(kPcdHeader) + "DATA binary_compressed\n" +
                                       Bytes().le(uint32_t{100}).le(uint32_t{48}).str()),
                  "compressed block of 100 bytes");
}

TEST(formats_bad_input, PcdMissingXyzAndBadTypes) {
  ExpectReadError(File("noz.pcd",
                       "VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\n"
                       "HEIGHT 1\nPOINTS 1\nDATA ascii\n1 2\n"),
                  "lacks an x, y or z");
  ExpectReadError(File("type.pcd",
                       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\n"
                       "HEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n"),
                  "field 'z' has an unsupported SIZE/TYPE/COUNT");
  ExpectReadError(File("dims.pcd",
                       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\n"
                       "HEIGHT 2\nPOINTS 5\nDATA ascii\n1 2 3\n"),
                  "does not match POINTS");
  ExpectReadError(File("nodata.pcd", "VERSION 0.7\nFIELDS x y z\n"), "no DATA line");
}

TEST(formats_bad_input, PcdNonNumericAscii) {
  ExpectReadError(
      File("nn.pcd", std::string(kPcdHeader) + "DATA ascii\n1 2 3\n4 5 6\n7 8 9\n1 2 z\n"),
      "line 14: non-numeric value 'z' for field 'z'");
}

TEST(formats_bad_input, LasTruncatedAndLyingCount) {
  std::vector<testing::LasPoint> pts = {{1, 2, 3}, {4, 5, 6}};
  std::string las = MakeLas(LasSpec{2, 1}, pts);
  ExpectReadError(File("t.las", las.substr(0, las.size() - 10)),
                  "header says 2 points, the file holds 1");
  LasSpec lie{4, 6};
  lie.count_override = 1ll << 40;
  ExpectReadError(File("lie.las", MakeLas(lie, pts)), "header says 1099511627776 points");
}

TEST(formats_bad_input, LasBadHeader) {
  ExpectReadError(File("short.las", "LASF1234"), "not a LAS file");
  std::string las = MakeLas(LasSpec{2, 1}, {{1, 2, 3}});
  las[104] = 42;  // point format
  ExpectReadError(File("fmt.las", las), "unsupported LAS point data format 42");
}

TEST(formats_bad_input, LazIsRefused) {
  const char* cause = "LAZ compression is not supported; decompress with laszip";
  LasSpec spec{2, 3};
  spec.format_flags = 0x80;
  ExpectReadError(File("c.las", MakeLas(spec, {{1, 2, 3}})), cause);
  ExpectReadError(File("c.laz", MakeLas(LasSpec{2, 3}, {{1, 2, 3}})), cause);
}

}  // namespace
}  // namespace scan2bim
