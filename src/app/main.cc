// scan2bim: registered indoor point clouds to semantic building models.
#include <cstring>
#include <iostream>

#include "commands.h"
#include "scan2bim/core/atomic_file.h"
#include "scan2bim/core/error.h"
#include "scan2bim/version.h"

namespace {

struct Command {
  const char* name;
  const char* summary;
  int (*run)(const scan2bim::app::Args&);
};

const Command kCommands[] = {
    {"convert", "point cloud -> labelled cloud, building model and report",
     scan2bim::app::RunConvert},
    {"info", "point count, fields, bounds, units, up axis and density of a cloud",
     scan2bim::app::RunInfo},
    {"simulate", "virtual TLS / Kinect scan of a scene file, with ground truth",
     scan2bim::app::RunSimulate},
    {"evaluate", "score a convert result against ground truth", scan2bim::app::RunEvaluate},
    {"register", "align overlapping scans (or a Kinect tilt/pan sweep) into one cloud",
     scan2bim::app::RunRegister},
    {"refine-openings", "rebuild window frames from dense close-range clouds (paper 001)",
     scan2bim::app::RunRefineOpenings},
    {"capture", "capture a tilt sweep from a Kinect v1 (libfreenect) and register it",
     scan2bim::app::RunCapture},
    {"batch", "convert many scans: parallel, resumable, with a summary", scan2bim::app::RunBatch},
    {"split", "cut a cloud into storey, tile or station parts for separate convert jobs",
     scan2bim::app::RunSplit},
    {"merge", "join the convert results of split parts into one building", scan2bim::app::RunMerge},
};

void PrintHelp() {
  std::cout << "scan2bim " << SCAN2BIM_VERSION
            << ": registered indoor point clouds to semantic building models\n\n"
               "usage: scan2bim <command> [options]\n"
               "       scan2bim <command> --help\n"
               "       scan2bim --version\n\ncommands:\n";
  for (const Command& c : kCommands) std::printf("  %-10s %s\n", c.name, c.summary);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    PrintHelp();
    return argc < 2 ? 2 : 0;
  }
  if (!std::strcmp(argv[1], "--version")) {
    std::cout << "scan2bim " << SCAN2BIM_VERSION << "\n";
    return 0;
  }
  // An interrupted command leaves no temporary files (batch adds its own handling).
  scan2bim::RemoveTemporariesOnSignals();
  for (const Command& c : kCommands) {
    if (std::strcmp(argv[1], c.name) != 0) continue;
    try {
      return c.run(scan2bim::app::Args(argv + 2, argv + argc));
    } catch (const scan2bim::Error& e) {
      std::cerr << "scan2bim: error: " << e.what() << "\n";
      return 1;
    } catch (const std::exception& e) {
      std::cerr << "scan2bim: error: " << c.name << ": " << e.what() << "\n";
      return 1;
    }
  }
  std::cerr << "scan2bim: error: unknown command '" << argv[1] << "' (see scan2bim --help)\n";
  return 2;
}
