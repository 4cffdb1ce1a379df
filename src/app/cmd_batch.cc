// scan2bim batch INPUT... [--manifest FILE] -o OUTROOT [options]
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <set>

#include "cli_options.h"
#include "commands.h"
#include "convert_flags.h"
#include "scan2bim/batch/config.h"
#include "scan2bim/batch/index.h"
#include "scan2bim/batch/inputs.h"
#include "scan2bim/batch/progress.h"
#include "scan2bim/batch/results.h"
#include "scan2bim/batch/runner.h"
#include "scan2bim/batch/summary.h"
#include "scan2bim/core/atomic_file.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/log.h"

namespace scan2bim::app {

namespace {

using batch::BatchInput;
using batch::BatchJob;

// The batch flags with the short forms scripts expect (-o, -j).
class BatchRegistrar {
 public:
  explicit BatchRegistrar(po::options_description* desc) : inner_(desc) {}
  template <class T>
  void operator()(const char* name, T& value, const Range& range, const char* help) {
    std::string flag = name;
    if (flag == "output") flag += ",o";
    if (flag == "jobs") flag += ",j";
    inner_(flag.c_str(), value, range, help);
  }

 private:
  ProgramOptionsRegistrar inner_;
};

// Applies the flags of one manifest line on top of the batch's options;
// returns why they are unusable, or "".
std::string ApplyInputFlags(const std::vector<std::string>& flags, ConvertOptions* options) {
  if (flags.empty()) return "";
  po::options_description desc;
  RegisterConvertOptions(options, &desc);
  try {
    po::variables_map vm;
    po::store(po::command_line_parser(flags).options(desc).run(), vm);
    po::notify(vm);
    options->Check();
  } catch (const po::error& e) {
    return std::string("bad flags: ") + e.what();
  } catch (const Error& e) {
    return std::string("bad flags: ") + e.what();
  }
  return "";
}

std::vector<BatchInput> CollectInputs(const std::vector<std::string>& args,
                                      const std::string& manifest) {
  std::vector<BatchInput> all;
  for (const auto& a : args)
    for (BatchInput& in : batch::ExpandInput(a, "argument")) all.push_back(std::move(in));
  if (!manifest.empty())
    for (BatchInput& in : batch::ReadManifest(manifest)) all.push_back(std::move(in));
  // The same file given twice the same way (an argument and a glob) runs once.
  std::set<std::pair<std::string, std::vector<std::string>>> seen;
  std::vector<BatchInput> unique;
  for (BatchInput& in : all) {
    auto key =
        std::make_pair(std::filesystem::absolute(in.path).lexically_normal().string(), in.args);
    if (seen.insert(key).second) unique.push_back(std::move(in));
  }
  return unique;
}

// One job per input: its options (base plus the manifest's per-input flags),
// its result directory under the output root, or the error that skips it.
std::vector<BatchJob> MakeJobs(const std::vector<BatchInput>& found, const ConvertOptions& base,
                               const std::string& root, const std::string& output) {
  std::vector<BatchJob> jobs;
  for (const BatchInput& in : found) {
    BatchJob job;
    job.input = in.path;
    job.options = base;
    job.error = in.error;
    if (job.error.empty()) job.error = ApplyInputFlags(in.args, &job.options);
    try {
      job.result_dir = batch::ResultDirFor(in.path, root, output);
    } catch (const Error& e) {
      if (job.error.empty()) job.error = e.cause();
    }
    if (!job.error.empty() && in.origin != "argument") job.error = in.origin + ": " + job.error;
    jobs.push_back(std::move(job));
  }
  batch::MarkCollisions(&jobs);
  return jobs;
}

// The output and summary directories made, temporaries of interrupted runs
// removed; returns the summary file's path.
std::string PrepareOutput(const batch::BatchOptions& options) {
  MakeDirectories(options.output, "batch");
  const std::string summary_file =
      options.summary.empty() ? options.output + "/batch-summary.json" : options.summary;
  const std::string summary_dir = std::filesystem::path(summary_file).parent_path().string();
  if (!summary_dir.empty()) MakeDirectories(summary_dir, "batch");
  size_t removed = batch::RemoveStaleTemporaries(options.output);
  if (removed) LogInfo("removed " + std::to_string(removed) + " temporaries of interrupted runs");
  return summary_file;
}

// batch-summary.json, index.html beside the results (status, counts and plan
// thumbnails per input) and the printed summary.
void WriteSummary(const std::vector<BatchJob>& jobs, const batch::BatchRun& run,
                  const batch::BatchOptions& options, const std::string& root,
                  const std::string& summary_file, batch::Reporter* reporter) {
  nlohmann::json summary = batch::MakeSummary(jobs, run, options.output, root);
  summary["summary_file"] = summary_file;
  WriteFileAtomically(summary_file, "batch",
                      [&](std::ostream& out) { out << summary.dump(2) << "\n"; });
  batch::WriteBatchIndex(summary, options.output + "/index.html");
  reporter->Summary(summary);
  LogInfo(batch::FormatSummary(summary));
  LogInfo("summary in " + summary_file);
}

}  // namespace

int RunBatch(const Args& args) {
  batch::BatchOptions options;
  ConvertOptions base;
  ApplyConfigFiles(args, &base);
  std::vector<std::string> inputs;
  po::options_description desc("general");
  AddCommonFlags(&desc);
  desc.add_options()("input", po::value(&inputs), "input files, globs or directories")(
      "config", po::value<std::vector<std::string>>(),
      "JSON or YAML (.yaml/.yml) file with convert options (flags override it)");
  AddPrintOptionsFlag(&desc);
  po::options_description batch_flags("batch");
  BatchRegistrar reg(&batch_flags);
  VisitOptions(options, reg);
  desc.add(batch_flags);
  RegisterConvertOptions(&base, &desc);
  po::positional_options_description pos;
  pos.add("input", -1);
  po::variables_map vm;
  if (!ParseCommandLine("batch", "INPUT... | --manifest FILE -o OUTROOT [options]", args, desc, pos,
                        &vm))
    return 0;
  if (vm.count("print-options")) {
    PrintConvertOptions("batch", vm["print-options"].as<std::string>(), base);
    return 0;
  }
  options.Check();
  base.Check();
  if (("," + base.output.formats + ",").find(",json,") == std::string::npos)
    throw Error("batch", "",
                "--formats must include json: report.json tells a re-run what is done");

  std::vector<BatchInput> found = CollectInputs(inputs, options.manifest);
  if (found.empty())
    throw Error("batch", options.manifest,
                "no inputs (give files, globs, directories or --manifest)");
  std::vector<std::string> paths;
  for (const auto& in : found)  // a pattern matching nothing must not move the root
    if (in.error.empty()) paths.push_back(in.path);
  const std::string root = options.root.empty() ? batch::CommonParent(paths) : options.root;
  std::vector<BatchJob> jobs = MakeJobs(found, base, root, options.output);
  const std::string summary_file = PrepareOutput(options);
  const int workers = options.jobs > 0 ? options.jobs : batch::AvailableCores();
  LogInfo("batch: " + std::to_string(jobs.size()) + " inputs, " + std::to_string(workers) +
          " jobs, results in " + options.output);

  batch::Reporter reporter(jobs.size(), isatty(fileno(stderr)), options.log_json);
  // Workers run this very executable, whatever its path or name. Tests put a
  // stand-in worker in SCAN2BIM_BATCH_WORKER (called as `WORKER convert INPUT
  // -o TMP ...`, e.g. one that holds a job back) to stop a run at a known point.
  const char* worker = std::getenv("SCAN2BIM_BATCH_WORKER");
  batch::BatchRun run =
      batch::RunJobs(jobs, options, worker && *worker ? worker : "/proc/self/exe", &reporter);
  WriteSummary(jobs, run, options, root, summary_file, &reporter);
  return batch::ExitStatus(run);
}

}  // namespace scan2bim::app
