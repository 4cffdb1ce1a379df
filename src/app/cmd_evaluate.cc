// scan2bim evaluate RESULT_DIR --truth SCAN.ply [--truth SCAN.truth.json] [-o FILE]:
// scores a convert result against the simulator's ground truth and writes
// RESULT_DIR/evaluation.json (or FILE).
#include <filesystem>
#include <iostream>

#include "cli_options.h"
#include "commands.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/log.h"
#include "scan2bim/eval/evaluate.h"

namespace scan2bim::app {

int RunEvaluate(const Args& args) {
  std::string result_dir, out_path;
  std::vector<std::string> truth;
  eval::EvaluateOptions options;
  po::options_description desc("evaluate options");
  AddCommonFlags(&desc);
  desc.add_options()("result", po::value<std::string>(&result_dir),
                     "result directory of scan2bim convert (labels.ply, report.json)")(
      "truth,t", po::value<std::vector<std::string>>(&truth),
      "ground truth: labelled PLY (SCAN.truth.json beside it is used too) and/or truth JSON; "
      "may be repeated")("output,o", po::value<std::string>(&out_path),
                         "evaluation JSON (default RESULT_DIR/evaluation.json)");
  RegisterOptions("measures", &options, &desc);
  po::positional_options_description positional;
  positional.add("result", 1);
  po::variables_map vm;
  if (!ParseCommandLine("evaluate",
                        "RESULT_DIR --truth SCAN.ply [--truth SCAN.truth.json] [-o FILE]", args,
                        desc, positional, &vm))
    return 0;
  if (result_dir.empty())
    throw Error("evaluate", "", "no result directory given (see scan2bim evaluate --help)");
  if (truth.empty())
    throw Error("evaluate", result_dir, "no ground truth given: use --truth SCAN.ply");
  options.Check();
  if (out_path.empty()) out_path = (std::filesystem::path(result_dir) / "evaluation.json").string();

  const nlohmann::json ev = eval::EvaluateFiles(result_dir, truth, options, out_path);
  if (GetLogLevel() != LogLevel::kQuiet) std::cout << eval::FormatSummary(ev);
  LogInfo("evaluation -> " + out_path);
  return 0;
}

}  // namespace scan2bim::app
