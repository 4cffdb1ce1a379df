// libFuzzer harness for one reader (SCAN2BIM_FUZZ_FORMAT: ply, pcd, xyz, las,
// or the depth images tiff, png, pgm) on arbitrary bytes: a reader may only throw scan2bim::Error;
// any other exception, crash, leak or sanitizer report is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "scan2bim/core/error.h"
#include "scan2bim/formats/depth_image.h"
#include "scan2bim/formats/read_cloud.h"

namespace {

// The readers map files: each input goes through one per-process file.
const std::string& InputPath() {
  static const std::string path =
      "/tmp/scan2bim_fuzz_" + std::to_string(getpid()) + "." SCAN2BIM_FUZZ_FORMAT;
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FILE* f = std::fopen(InputPath().c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  const std::string format = SCAN2BIM_FUZZ_FORMAT;
  try {
    if (format == "tiff" || format == "png" || format == "pgm") {
      scan2bim::ReadDepthImage(InputPath());
    } else {
      scan2bim::ReadOptions options;
      options.format = format;
      scan2bim::ReadPointCloud(InputPath(), options);
    }
  } catch (const scan2bim::Error&) {
    // The documented failure: a clear error naming the file.
  }
  return 0;
}
