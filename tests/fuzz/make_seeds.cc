// Writes small valid inputs for the fuzzers: make_seeds OUTDIR writes
// OUTDIR/<fuzzer>/seed*.<ext> with the project's writers and the test builders.
#include <lzf.h>
#include <tiffio.h>

#include <filesystem>
#include <fstream>

#include "formats/e57_test_writer.h"
#include "formats/format_test_util.h"
#include "formats/las_test_util.h"
#include "scan2bim/formats/depth_image.h"
#include "scan2bim/formats/write_ply.h"

namespace {

namespace fs = std::filesystem;
using scan2bim::testing::Bytes;

void Put(const std::string& path, const std::string& bytes) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
}

std::vector<Eigen::Vector3f> Points() {
  std::vector<Eigen::Vector3f> p;
  for (int i = 0; i < 12; ++i) p.emplace_back(0.5f * (i % 4), 0.25f * (i / 4), 0.1f * i);
  return p;
}

void PlySeeds(const std::string& dir) {
  fs::create_directories(dir);
  scan2bim::PointCloud c;
  c.points = Points();
  c.sensor_origins = {{1.f, 1.f, 1.f}};
  c.int_fields["class"] = std::vector<int32_t>(c.size(), 3);
  scan2bim::WritePointCloudPly(dir + "/seed_binary.ply", c);
  c.offset = {500000.0, 5000000.0, 10.0};
  scan2bim::WritePointCloudPly(dir + "/seed_double.ply", c);
  std::string a =
      "ply\nformat ascii 1.0\ncomment x\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nproperty uchar red\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n"
      "0 0 0 255\n1 0 0 0\n0 1 0 9\n3 0 1 2\n";
  Put(dir + "/seed_ascii.ply", a);
}

void PcdSeeds(const std::string& dir) {
  const std::string head =
      "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 4\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\nDATA ";
  std::string ascii = head + "ascii\n";
  Bytes bin, soa;
  for (int i = 0; i < 4; ++i) {
    ascii += std::to_string(i) + " 1 2\n";
    bin.le(float(i)).le(1.f).le(2.f);
  }
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i < 4; ++i) soa.le(a == 0 ? float(i) : float(a));
  Put(dir + "/seed_ascii.pcd", ascii);
  Put(dir + "/seed_binary.pcd", head + "binary\n" + bin.str());
  std::string z(soa.size() * 2 + 64, '\0');
  const unsigned m = lzf_compress(soa.str().data(), soa.size(), z.data(), z.size());
  z.resize(m);
  Put(dir + "/seed_lzf.pcd",
      head + "binary_compressed\n" + Bytes().le(uint32_t(m)).le(uint32_t(soa.size())).str() + z);
}

void TextSeeds(const std::string& dir) {
  Put(dir + "/seed_plain.xyz", "0 0 0\n1 0 0\n0 1 0\n1 1 1\n");
  Put(dir + "/seed_header.xyz", "//X,Y,Z,R,G,B,label\n0,0,0,1,2,3,4\n1,0,0,5,6,7,8\n");
  Put(dir + "/seed_pts.xyz", "2\n0.5 0.5 0.5 10 1 2 3\n1.5 0.5 0.5 20 4 5 6\n");
  Put(dir + "/seed_tabs.txt", "x\ty\tz\tintensity\n0\t0\t0\t0.5\n1\t0\t0\t0.25\n");
  Put(dir + "/seed_semicolon.csv", "X;Y;Z\n500000.125;5000000.25;10\n500001;5000000;11\n");
}

// Two scans: Cartesian scaled integers with colour and invalid states, and
// spherical doubles without a pose; one packet per scan and several packets.
void E57Seeds(const std::string& dir) {
  using scan2bim::testing::E57TestScan;
  std::vector<double> x, y, z, range, az, el;
  std::vector<int64_t> red, state;
  for (const auto& p : Points()) {
    x.push_back(p.x());
    y.push_back(p.y());
    z.push_back(p.z());
    range.push_back(1.0 + p.norm());
    az.push_back(0.1 * p.x());
    el.push_back(0.05 * p.y());
    red.push_back(int64_t(p.z() * 100) % 256);
    state.push_back(red.size() % 5 == 0 ? 1 : 0);
  }
  E57TestScan a, b;
  a.name = "cartesian";
  a.translation = {1, 2, 3};
  a.fields = {scan2bim::testing::ScaledField("cartesianX", x, 1e-3, -10000, 10000),
              scan2bim::testing::ScaledField("cartesianY", y, 1e-3, -10000, 10000),
              scan2bim::testing::FloatField("cartesianZ", z, true),
              scan2bim::testing::IntegerField("colorRed", red, 0, 255),
              scan2bim::testing::IntegerField("cartesianInvalidState", state, 0, 2)};
  b.name = "spherical";
  b.pose = false;
  b.fields = {scan2bim::testing::FloatField("sphericalRange", range, false),
              scan2bim::testing::FloatField("sphericalAzimuth", az, false),
              scan2bim::testing::FloatField("sphericalElevation", el, false)};
  fs::create_directories(dir);
  scan2bim::testing::E57TestWriter().Write(dir + "/seed.e57", {a, b});
  scan2bim::testing::E57TestWriter(24).Write(dir + "/seed_packets.e57", {a});
}

// One 4-column scan with a no-return, one 7-column (RGB) scan.
void PtxSeeds(const std::string& dir) {
  scan2bim::testing::PtxTestScan a, b;
  for (const auto& p : Points()) {
    a.local.push_back(p.cast<double>());
    a.intensity.push_back(0.5f);
  }
  a.local[3].setZero();
  a.columns = 4;
  a.rows = 3;
  b = a;
  b.position = {2, 0, 1};
  b.rgb.assign(b.local.size(), {10, 20, 30});
  fs::create_directories(dir);
  scan2bim::testing::WritePtx(dir + "/seed.ptx", {a, b});
}

void LasSeeds(const std::string& dir) {
  std::vector<scan2bim::testing::LasPoint> pts;
  for (const auto& p : Points()) pts.push_back({p.x(), p.y(), p.z(), 100, 2, 1, 2, 3});
  for (int format : {0, 3, 7}) {
    scan2bim::testing::LasSpec s;
    s.format = format;
    s.minor = format >= 6 ? 4 : 2;
    Put(dir + "/seed_" + std::to_string(format) + ".las", scan2bim::testing::MakeLas(s, pts));
  }
}

void DepthSeeds(const std::string& dir) {
  scan2bim::DepthImage img;
  img.width = 8;
  img.height = 6;
  for (int i = 0; i < img.width * img.height; ++i) img.data.push_back(uint16_t(800 + 10 * i));
  for (const char* d : {"/png", "/pgm", "/tiff"}) fs::create_directories(dir + d);
  scan2bim::WriteDepthPng(dir + "/png/seed.png", img);
  scan2bim::WriteDepthPgm(dir + "/pgm/seed.pgm", img);
  scan2bim::WriteDepthPgm(dir + "/pgm/seed_le.pgm", img, true);
  TIFF* t = TIFFOpen((dir + "/tiff/seed.tiff").c_str(), "w");
  TIFFSetField(t, TIFFTAG_IMAGEWIDTH, img.width);
  TIFFSetField(t, TIFFTAG_IMAGELENGTH, img.height);
  TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, 16);
  TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, 1);
  TIFFSetField(t, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
  TIFFSetField(t, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
  for (int y = 0; y < img.height; ++y)
    TIFFWriteScanline(t, img.data.data() + y * img.width, static_cast<uint32_t>(y), 0);
  TIFFClose(t);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const std::string out = argv[1];
  PlySeeds(out + "/ply");
  PcdSeeds(out + "/pcd");
  TextSeeds(out + "/xyz");
  LasSeeds(out + "/las");
  DepthSeeds(out);
  E57Seeds(out + "/e57");
  PtxSeeds(out + "/ptx");
  return 0;
}
