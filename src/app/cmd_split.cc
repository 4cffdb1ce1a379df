// scan2bim split INPUT -o DIR --by storey|tile|station [--tile-m 30] [--overlap-m 1]
// [--max-memory-gb G]:
// independent parts for separate convert jobs, and DIR/parts.json.
#include <iostream>

#include "cli_options.h"
#include "commands.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/log.h"
#include "scan2bim/pipeline/split.h"

namespace scan2bim::app {

int RunSplit(const Args& args) {
  std::string input, out_dir;
  SplitOptions split;
  ReadOptions read;
  FrameOptions frame;
  po::options_description desc("split");
  AddCommonFlags(&desc);
  desc.add_options()("input", po::value<std::string>(&input), "input point cloud")(
      "output,o", po::value<std::string>(&out_dir), "directory of the parts and parts.json");
  RegisterOptions("split", &split, &desc);
  RegisterOptions("read", &read, &desc);
  RegisterOptions("frame", &frame, &desc);
  po::positional_options_description pos;
  pos.add("input", 1);
  po::variables_map vm;
  if (!ParseCommandLine("split", "INPUT -o DIR --by storey|tile|station [options]", args, desc, pos,
                        &vm))
    return 0;
  if (input.empty()) throw Error("split", "", "no input file given (see scan2bim split --help)");
  if (out_dir.empty()) throw Error("split", input, "no output directory given (-o DIR)");
  const nlohmann::json m = SplitFile(input, out_dir, split, read, frame);
  LogInfo(std::to_string(m["parts"].size()) + " parts in " + out_dir +
          "; convert each with: " + m["convert_flags"].get<std::string>());
  return 0;
}

}  // namespace scan2bim::app
