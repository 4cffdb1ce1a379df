// libFuzzer harness for one reader (SCAN2BIM_FUZZ_FORMAT: ply, pcd, xyz, las,
// e57, ptx, or the depth images tiff, png, pgm) on arbitrary bytes: a reader may
// only throw scan2bim::Error; any other exception, crash, leak or sanitizer
// report is a finding.
#include <cstdint>
#include <string>
#include <vector>

#include "formats/e57_test_writer.h"
#include "fuzz/fuzz_input.h"
#include "scan2bim/core/error.h"
#include "scan2bim/formats/depth_image.h"
#include "scan2bim/formats/point_stream.h"
#include "scan2bim/formats/read_cloud.h"

namespace {

constexpr size_t kE57Page = 1024, kE57Payload = 1020;

// E57 pages end in a CRC-32C of their payload: a mutated byte would almost
// always stop at the checksum, so the harness re-seals every whole page and
// the mutations reach the header, XML and binary sections behind it.
std::vector<uint8_t> SealE57Pages(const uint8_t* data, size_t size) {
  std::vector<uint8_t> out(data, data + size);
  for (size_t at = 0; at + kE57Page <= out.size(); at += kE57Page) {
    const uint32_t c = scan2bim::testing::TestCrc32c(out.data() + at, kE57Payload);
    for (int b = 0; b < 4; ++b) out[at + kE57Payload + b] = uint8_t(c >> (8 * (3 - b)));
  }
  return out;
}

// The chunked parsers (PLY, text, LAS) in chunks of 3 records must fail when
// the whole read fails and keep the same points when it succeeds. Only the
// offset may differ (taken on the first chunk for double PLY coordinates
// without an offset comment): it can move extreme values to Inf, so then
// the counts and a "no finite points" failure may differ.
void CheckChunked(const std::string& path, const scan2bim::ReadOptions& options) {
  std::string whole_error, stream_error;
  scan2bim::PointCloud whole;
  size_t kept = 0;
  bool same_offset = false;
  try {
    whole = scan2bim::ReadPointCloud(path, options);
  } catch (const scan2bim::Error& e) {
    whole_error = e.what();
  }
  try {
    auto s = scan2bim::PointStream::Open(path, options);
    scan2bim::PointCloud c;
    while (s->Next(3, &c)) kept += c.size();
    scan2bim::PointCloud h = s->header();
    same_offset = h.offset == whole.offset;
    scan2bim::FinishStream(*s, kept, &h);
  } catch (const scan2bim::Error& e) {
    stream_error = e.what();
  }
  auto offset_dependent = [](const std::string& e) {
    return e.find("no finite points") != std::string::npos;
  };
  if (whole_error.empty() != stream_error.empty() && !offset_dependent(whole_error + stream_error))
    __builtin_trap();
  if (whole_error.empty() && stream_error.empty() && same_offset && kept != whole.size())
    __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string format = SCAN2BIM_FUZZ_FORMAT;
  const std::string& path = scan2bim::fuzz::InputPath(SCAN2BIM_FUZZ_FORMAT);
  if (format == "e57") {
    const std::vector<uint8_t> sealed = SealE57Pages(data, size);
    if (!scan2bim::fuzz::WriteInput(path, sealed.data(), sealed.size())) return 0;
  } else if (!scan2bim::fuzz::WriteInput(path, data, size)) {
    return 0;
  }
  try {
    if (format == "tiff" || format == "png" || format == "pgm") {
      scan2bim::ReadDepthImage(path);
    } else {
      scan2bim::ReadOptions options;
      options.format = format;
      if (format == "ply" || format == "xyz" || format == "las") CheckChunked(path, options);
      scan2bim::ReadPointCloud(path, options);
    }
  } catch (const scan2bim::Error&) {
    // The documented failure: a clear error naming the file.
  }
  return 0;
}
