// Benchmark helper for scripts/bench_e57.sh (not a test): writes a simulated
// multi-station scan as E57 / PTX with the test-only writers, and times
// reading a file with ReadPointCloud. Speed is measured by the script, not by
// a unit test.
//
//   formats_scan_file_bench write OUT.e57|OUT.ptx STEP_DEG [SCANS]
//   formats_scan_file_bench read FILE
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "formats/station_scans.h"
#include "scan2bim/core/error.h"
#include "scan2bim/formats/read_cloud.h"

namespace {

int Write(const std::string& path, double step_deg, int copies) {
  using namespace scan2bim::testing;
  StationScans s = SimulatedStations(step_deg);
  const bool ptx = path.size() > 4 && path.compare(path.size() - 4, 4, ".ptx") == 0;
  if (ptx) {
    WritePtx(path, ToPtx(s));
  } else {
    // More scans than the three simulated stations repeat them (same poses):
    // the reader's cost per point, not the geometry, is what is measured.
    std::vector<E57TestScan> base = ToE57(s), scans;
    for (int k = 0; k < std::max(copies, 1); ++k) {
      scans.push_back(base[k % base.size()]);
      scans.back().name = "station " + std::to_string(k);
    }
    E57TestWriter(60000).Write(path, scans);
  }
  std::printf("wrote %s\n", path.c_str());
  return 0;
}

int Read(const std::string& path) {
  const auto t0 = std::chrono::steady_clock::now();
  const scan2bim::PointCloud c = scan2bim::ReadPointCloud(path);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  std::printf("%s\t%zu\t%zu\t%.3f\t%.2f\t%.0f\n", path.c_str(), c.size(), c.scans.size(), s,
              c.size() / s / 1e6, ru.ru_maxrss / 1024.0);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string mode = argc > 1 ? argv[1] : "";
    if (mode == "write" && argc >= 4)
      return Write(argv[2], std::atof(argv[3]), argc > 4 ? std::atoi(argv[4]) : 3);
    if (mode == "read" && argc == 3) return Read(argv[2]);
  } catch (const scan2bim::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "usage: %s write OUT.e57|OUT.ptx STEP_DEG [SCANS] | read FILE\n", argv[0]);
  return 2;
}
