#include "scan2bim/batch/summary.h"

#include <cstdio>

#include "scan2bim/version.h"

namespace scan2bim::batch {

nlohmann::json MakeSummary(const std::vector<BatchJob>& jobs, const BatchRun& run,
                           const std::string& out_root, const std::string& root) {
  nlohmann::json counts = {{"total", jobs.size()}, {"converted", 0},   {"failed", 0},
                           {"skipped", 0},         {"interrupted", 0}, {"not_started", 0}};
  nlohmann::json inputs = nlohmann::json::array();
  for (size_t i = 0; i < jobs.size(); ++i) {
    const JobOutcome& o = run.outcomes[i];
    const char* status = StatusName(o.status);
    counts[status] = counts[status].get<int>() + 1;
    nlohmann::json entry = {
        {"input", jobs[i].input}, {"output", jobs[i].result_dir}, {"status", status}};
    if (!o.reason.empty()) entry["reason"] = o.reason;
    if (!o.checksum.empty()) entry["checksum"] = o.checksum;
    if (o.status == JobStatus::kConverted || o.status == JobStatus::kFailed)
      entry["seconds"] = o.seconds;
    inputs.push_back(entry);
  }
  nlohmann::json s;
  s["scan2bim_version"] = SCAN2BIM_VERSION;
  s["out_root"] = out_root;
  s["root"] = root;
  s["jobs"] = run.jobs;
  s["seconds"] = run.seconds;
  s["interrupted"] = run.stop_signal != 0;
  s["exit_status"] = ExitStatus(run);
  s["counts"] = counts;
  s["inputs"] = inputs;
  return s;
}

std::string FormatSummary(const nlohmann::json& summary) {
  const nlohmann::json& c = summary["counts"];
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "batch: %d converted, %d failed, %d skipped as up to date (of %d) in %.1f s",
                c["converted"].get<int>(), c["failed"].get<int>(), c["skipped"].get<int>(),
                c["total"].get<int>(), summary["seconds"].get<double>());
  std::string text = buf;
  int left = c["interrupted"].get<int>() + c["not_started"].get<int>();
  if (summary["interrupted"].get<bool>())
    text += "; interrupted, " + std::to_string(left) + " not done (run again to finish)";
  for (const auto& input : summary["inputs"])
    if (input["status"] == "failed")
      text += "\n  failed: " + input["input"].get<std::string>() + ": " +
              input.value("reason", std::string());
  return text;
}

int ExitStatus(const BatchRun& run) {
  if (run.stop_signal) return 128 + run.stop_signal;
  for (const JobOutcome& o : run.outcomes)
    if (o.status != JobStatus::kConverted && o.status != JobStatus::kSkipped)
      return kExitInputsFailed;
  return kExitOk;
}

}  // namespace scan2bim::batch
