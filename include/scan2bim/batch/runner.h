// Runs batch jobs in worker processes (`scan2bim convert` re-executed), so a
// crash or an exhausted memory limit costs one input, never the batch.
#pragma once

#include <string>
#include <vector>

#include "scan2bim/core/option_range.h"
#include "scan2bim/pipeline/convert.h"

namespace scan2bim::batch {

struct BatchOptions {
  std::string output;
  std::string root;
  std::string manifest;
  std::string summary;
  int jobs = 0;
  bool force = false;
  bool log_json = false;
  double timeout_s = 0.0;
  double kill_grace_s = 5.0;
  template <class V>
  void Visit(V& v) {
    v("output", output, "output root: one result directory per input, mirroring --root");
    v("root", root, "directory the result paths are relative to (default: common parent)");
    v("manifest", manifest, "file with one input per line, optionally followed by its flags");
    v("summary", summary,
      "where to write the summary JSON (default OUTROOT/batch-summary.json; give each "
      "concurrent shard its own)");
    v("jobs", jobs, Ge(0), "parallel conversions (0 = available cores)");
    v("force", force, "reconvert inputs whose results are up to date");
    v("log_json", log_json, "one JSON object per event on stdout");
    v("timeout_s", timeout_s, Ge(0),
      "kill a conversion running longer than this (seconds, 0 = none)");
    v("kill_grace_s", kill_grace_s, Ge(0),
      "on SIGINT/SIGTERM, seconds workers get to exit before SIGKILL");
  }
  void Check() const;
};

// Available cores of this process (cgroup/affinity aware, e.g. under Slurm).
int AvailableCores();

struct BatchJob {
  std::string input;       // file to convert
  std::string result_dir;  // final result directory
  ConvertOptions options;  // resolved: defaults < config < flags < manifest line
  std::string error;       // set: fails without a worker (bad manifest flags, ...)
};

// Marks jobs whose result directory equals or contains another job's
// (scan.ply and scan.pcd side by side) as failed before anything runs.
void MarkCollisions(std::vector<BatchJob>* jobs);

enum class JobStatus { kNotStarted, kConverted, kFailed, kSkipped, kInterrupted };
const char* StatusName(JobStatus s);  // "not_started", "converted", ...

struct JobOutcome {
  JobStatus status = JobStatus::kNotStarted;
  std::string reason;    // failed: why; skipped: "up to date"
  std::string checksum;  // of the input, when known
  double seconds = 0.0;  // worker wall time
};

struct BatchRun {
  std::vector<JobOutcome> outcomes;  // one per job, same order
  int stop_signal = 0;               // SIGINT/SIGTERM/SIGHUP that stopped the run
  double seconds = 0.0;
  int jobs = 0;  // workers used
};

class Reporter;

// Runs every job: skips up-to-date results (unless options.force), converts
// the rest with `exe convert` in up to options.jobs workers, each into a
// temporary directory published on success. SIGINT/SIGTERM/SIGHUP stop it:
// no new jobs, workers terminated, their temporaries removed.
BatchRun RunJobs(const std::vector<BatchJob>& jobs, const BatchOptions& options,
                 const std::string& exe, Reporter* reporter);

}  // namespace scan2bim::batch
