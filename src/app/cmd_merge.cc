// scan2bim merge PART_OUT_DIRS... -o OUT: the convert results of split parts
// joined into one building (report.json, OBJ, glTF, OpenMesh, IFC, plans).
#include <iostream>

#include "cli_options.h"
#include "commands.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/log.h"
#include "scan2bim/pipeline/merge.h"

namespace scan2bim::app {

int RunMerge(const Args& args) {
  std::vector<std::string> dirs;
  std::string out_dir;
  MergeOptions options;
  po::options_description desc("merge");
  AddCommonFlags(&desc);
  desc.add_options()("parts", po::value<std::vector<std::string>>(&dirs),
                     "convert output directories of the parts")(
      "output,o", po::value<std::string>(&out_dir), "output directory of the merged building");
  RegisterOptions("merge", &options, &desc);
  po::positional_options_description pos;
  pos.add("parts", -1);
  po::variables_map vm;
  if (!ParseCommandLine("merge", "PART_OUT_DIRS... -o OUT [options]", args, desc, pos, &vm))
    return 0;
  if (dirs.empty())
    throw Error("merge", "", "no part directories given (see scan2bim merge --help)");
  if (out_dir.empty()) throw Error("merge", "", "no output directory given (-o OUT)");
  const nlohmann::json s = MergeParts(dirs, out_dir, options);
  LogInfo("merged " + std::to_string(dirs.size()) + " parts: walls " + s["walls_in"].dump() +
          " -> " + s["walls_out"].dump() + " (" + s["walls_rejoined"].dump() +
          " rejoined), openings " + s["openings_in"].dump() + " -> " + s["openings_out"].dump() +
          ", rooms " + s["rooms_in"].dump() + " -> " + s["rooms_out"].dump() + "; outputs in " +
          out_dir);
  return 0;
}

}  // namespace scan2bim::app
