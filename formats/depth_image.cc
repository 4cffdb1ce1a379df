// Depth images via libpng / libtiff (allowed in formats/ only) and a plain PGM codec.
#include "scan2bim/formats/depth_image.h"

#include <png.h>
#include <tiffio.h>

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "scan2bim/core/atomic_file.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/options.h"

namespace scan2bim {
namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The libpng calls, apart from every C++ object: a longjmp out of libpng
// must not skip destructors (a vector of rows leaked on every corrupt file)
// nor clobber locals. Returns nullptr or the error; *depth gets the bit depth.
const char* DecodePng(png_structp png, png_infop info, FILE* fp, DepthImage* img,
                      std::vector<png_bytep>* rows, int* depth) {
  if (setjmp(png_jmpbuf(png))) return "corrupt or truncated PNG";
  png_init_io(png, fp);
  png_read_info(png, info);
  *depth = png_get_bit_depth(png, info);
  const int type = png_get_color_type(png, info);
  if (*depth != 16 || (type != PNG_COLOR_TYPE_GRAY && type != PNG_COLOR_TYPE_GRAY_ALPHA))
    return "not a 16-bit greyscale PNG";
  if (type == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_strip_alpha(png);
  png_set_swap(png);  // PNG is big-endian; rows arrive in host order (little-endian x86)
  img->width = static_cast<int>(png_get_image_width(png, info));
  img->height = static_cast<int>(png_get_image_height(png, info));
  // Deflate packs at most ~1032:1: a raster beyond that is a lying header.
  const long at = std::ftell(fp);
  std::fseek(fp, 0, SEEK_END);
  const uint64_t file_size = static_cast<uint64_t>(std::ftell(fp));
  std::fseek(fp, at, SEEK_SET);  // libpng reads on from here
  const uint64_t need = static_cast<uint64_t>(img->width) * img->height * 2;
  if (need > 1032 * file_size + 4096) return "PNG size exceeds its data";
  img->data.resize(static_cast<size_t>(img->width) * img->height);
  rows->resize(img->height);
  for (int y = 0; y < img->height; ++y)
    (*rows)[y] = reinterpret_cast<png_bytep>(&img->data[static_cast<size_t>(y) * img->width]);
  png_read_image(png, rows->data());
  return nullptr;
}

DepthImage ReadPng(const std::string& path) {
  FILE* fp = std::fopen(path.c_str(), "rb");
  if (!fp) throw Error("read", path, "cannot open the depth image");
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  DepthImage img;
  std::vector<png_bytep> rows;
  int depth = 0;
  std::string err = !info ? "out of memory" : "";
  if (info) {
    const char* e = DecodePng(png, info, fp, &img, &rows, &depth);
    if (e) err = e;
    if (e && err.rfind("not a", 0) == 0) err += " (bit depth " + std::to_string(depth) + ")";
  }
  png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
  std::fclose(fp);
  if (!err.empty()) throw Error("read", path, err);
  return img;
}

DepthImage ReadTiff(const std::string& path) {
  TIFFSetWarningHandler(nullptr);
  TIFF* tif = TIFFOpen(path.c_str(), "r");
  if (!tif) throw Error("read", path, "cannot open or parse the TIFF");
  uint32_t w = 0, h = 0;
  uint16_t bits = 0, spp = 1, fmt = SAMPLEFORMAT_UINT;
  TIFFGetField(tif, TIFFTAG_IMAGEWIDTH, &w);
  TIFFGetField(tif, TIFFTAG_IMAGELENGTH, &h);
  TIFFGetField(tif, TIFFTAG_BITSPERSAMPLE, &bits);
  TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLESPERPIXEL, &spp);
  TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLEFORMAT, &fmt);
  const bool u16 = bits == 16 && fmt == SAMPLEFORMAT_UINT,
             f32 = bits == 32 && fmt == SAMPLEFORMAT_IEEEFP;
  std::string err;
  if (spp != 1 || !(u16 || f32) || TIFFIsTiled(tif) || w == 0 || h == 0 || w > 100000 || h > 100000)
    err = "not a one-channel 16-bit unsigned or 32-bit float strip TIFF";
  // A raster larger than the file can hold is a lying header (the fuzzer's
  // 33544 x 65535 image in 218 bytes asked for 4.4 GB): uncompressed strips
  // hold their bytes, LZW packs at most ~2730:1 (12-bit codes of 4096 bytes).
  uint16_t compression = COMPRESSION_NONE;
  TIFFGetFieldDefaulted(tif, TIFFTAG_COMPRESSION, &compression);
  if (err.empty()) {
    std::error_code ec;
    const uint64_t file_size = std::filesystem::file_size(path, ec);
    const uint64_t need = uint64_t{w} * h * (bits / 8);
    const uint64_t ratio = compression == COMPRESSION_NONE ? 1 : 2730;
    if (!ec && need > ratio * file_size + 4096) err = "TIFF size exceeds its data";
  }
  DepthImage img;
  if (err.empty()) {
    img.width = static_cast<int>(w);
    img.height = static_cast<int>(h);
    // Rows are added as they are read: a header may promise 100000 x 100000
    // over a few bytes (fuzz_tiff: 4.4 GB allocated before the first row).
    std::vector<uint8_t> line(TIFFScanlineSize(tif));
    for (uint32_t y = 0; y < h && err.empty(); ++y) {
      if (TIFFReadScanline(tif, line.data(), y) < 0) {
        err = "truncated TIFF (row " + std::to_string(y) + ")";
        break;
      }
      img.data.resize(static_cast<size_t>(y + 1) * w);
      uint16_t* row = &img.data[static_cast<size_t>(y) * w];
      if (u16) {
        std::memcpy(row, line.data(), w * 2);  // libtiff delivers host byte order
      } else {
        for (uint32_t x = 0; x < w; ++x) {
          float m;
          std::memcpy(&m, &line[x * 4], 4);
          row[x] = std::isfinite(m) && m > 0
                       ? static_cast<uint16_t>(std::min(65535.f, std::round(m * 1000)))
                       : 0;
        }
      }
    }
  }
  TIFFClose(tif);
  if (!err.empty()) throw Error("read", path, err);
  return img;
}

DepthImage ReadPgm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("read", path, "cannot open the depth image");
  std::string magic;
  int w = 0, h = 0, maxval = 0;
  in >> magic;
  auto next_int = [&](int* v) {
    in >> std::ws;
    while (in.peek() == '#') {
      std::string skip;
      std::getline(in, skip);
      in >> std::ws;
    }
    in >> *v;
  };
  next_int(&w);
  next_int(&h);
  next_int(&maxval);
  if (magic != "P5" || !in || w <= 0 || h <= 0 || w > 100000 || h > 100000)
    throw Error("read", path, "not a binary PGM (P5)");
  if (maxval <= 255) throw Error("read", path, "8-bit PGM: a depth image needs 16 bits");
  in.get();  // the single whitespace before the raster
  // The raster size is checked against the file before it is allocated (a
  // header may promise 100000 x 100000).
  const std::streamoff raster_at = in.tellg();
  in.seekg(0, std::ios::end);
  const std::streamoff file_size = in.tellg();
  in.seekg(raster_at);
  const uint64_t need = static_cast<uint64_t>(w) * h * 2;
  if (raster_at < 0 || static_cast<uint64_t>(file_size - raster_at) < need) {
    throw Error("read", path,
                "truncated PGM raster: " + std::to_string(w) + " x " + std::to_string(h) +
                    " needs " + std::to_string(need) + " bytes");
  }
  DepthImage img;
  img.width = w;
  img.height = h;
  std::vector<uint8_t> raw(need);
  in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(raw.size()));
  if (static_cast<size_t>(in.gcount()) != raw.size())
    throw Error("read", path, "truncated PGM raster");
  img.data.resize(static_cast<size_t>(w) * h);
  for (size_t i = 0; i < img.data.size(); ++i)
    img.data[i] = static_cast<uint16_t>(raw[2 * i] << 8 | raw[2 * i + 1]);
  return img;
}

}  // namespace

void DepthIntrinsics::Check() const {
  CheckOptionRanges("capture", *this);
  if (!(max_depth_m > min_depth_m))
    throw Error("capture", "", "capture_max_depth_m must exceed the minimum");
}

void ReadIntrinsicsJson(const std::string& path, DepthIntrinsics* k) {
  std::ifstream in(path);
  if (!in) throw Error("read", path, "cannot open the intrinsics file");
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    auto get = [&](const char* a, const char* b, double* v) {
      if (j.contains(a)) *v = j.at(a).get<double>();
      if (j.contains(b)) *v = j.at(b).get<double>();
    };
    get("fx", "capture_fx_px", &k->fx_px);
    get("fy", "capture_fy_px", &k->fy_px);
    get("cx", "capture_cx_px", &k->cx_px);
    get("cy", "capture_cy_px", &k->cy_px);
    get("depth_scale_m", "capture_depth_scale_m", &k->depth_scale_m);
  } catch (const nlohmann::json::exception& e) {
    throw Error("read", path, std::string("bad intrinsics JSON: ") + e.what());
  }
  k->Check();
}

DepthImage ReadDepthImage(const std::string& path) {
  const size_t dot = path.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : Lower(path.substr(dot + 1));
  if (ext == "png") return ReadPng(path);
  if (ext == "tif" || ext == "tiff") return ReadTiff(path);
  if (ext == "pgm") return ReadPgm(path);
  throw Error("read", path, "unknown depth image extension (png, pgm, tif, tiff)");
}

void WriteDepthPng(const std::string& path, const DepthImage& image) {
  // libpng writes to a FILE*: encode to memory first, then write atomically.
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  std::vector<uint8_t> bytes;
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    throw Error("write", path, "PNG encoding failed");
  }
  png_set_write_fn(
      png, &bytes,
      [](png_structp p, png_bytep data, png_size_t n) {
        auto* out = static_cast<std::vector<uint8_t>*>(png_get_io_ptr(p));
        out->insert(out->end(), data, data + n);
      },
      nullptr);
  png_set_IHDR(png, info, image.width, image.height, 16, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_set_swap(png);
  for (int y = 0; y < image.height; ++y)
    png_write_row(
        png, reinterpret_cast<png_const_bytep>(&image.data[static_cast<size_t>(y) * image.width]));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  WriteFileAtomically(path, "write", [&](std::ostream& os) {
    os.write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
  });
}

void WriteDepthPgm(const std::string& path, const DepthImage& image, bool little_endian) {
  WriteFileAtomically(path, "write", [&](std::ostream& os) {
    os << "P5 " << image.width << " " << image.height << " 65535\n";
    std::vector<uint8_t> raw(image.data.size() * 2);
    for (size_t i = 0; i < image.data.size(); ++i) {
      const uint8_t hi = image.data[i] >> 8, lo = image.data[i] & 0xff;
      raw[2 * i] = little_endian ? lo : hi;
      raw[2 * i + 1] = little_endian ? hi : lo;
    }
    os.write(reinterpret_cast<const char*>(raw.data()), static_cast<std::streamsize>(raw.size()));
  });
}

PointCloud DepthToCloud(const DepthImage& image, const DepthIntrinsics& k) {
  k.Check();
  PointCloud c;
  c.points.reserve(image.data.size() / 2);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const uint16_t d = image.at(x, y);
      const double z = d * k.depth_scale_m;
      if (d == 0 || z < k.min_depth_m || z > k.max_depth_m) continue;
      c.points.emplace_back(static_cast<float>((x - k.cx_px) * z / k.fx_px),
                            static_cast<float>((y - k.cy_px) * z / k.fy_px), static_cast<float>(z));
    }
  c.sensor_origins.push_back(Eigen::Vector3f::Zero());
  c.format = "depth";
  c.fields = {"x", "y", "z"};
  return c;
}

}  // namespace scan2bim
