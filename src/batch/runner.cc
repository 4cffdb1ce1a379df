#include "scan2bim/batch/runner.h"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "scan2bim/batch/config.h"
#include "scan2bim/batch/progress.h"
#include "scan2bim/batch/results.h"
#include "scan2bim/core/atomic_file.h"
#include "scan2bim/core/checksum.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/options.h"

namespace scan2bim::batch {
namespace {

using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_stop_signal = 0;
void OnStopSignal(int sig) { g_stop_signal = sig; }

constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP};

// The stop handlers for one run; the previous dispositions come back after it.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = OnStopSignal;  // no SA_RESTART: the wait loop wakes up at once
    sigemptyset(&sa.sa_mask);
    for (int i = 0; i < 3; ++i) sigaction(kStopSignals[i], &sa, &old_[i]);
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;  // `--log-json | head` must not kill the batch
    sigemptyset(&ignore.sa_mask);
    sigaction(SIGPIPE, &ignore, &old_pipe_);
  }
  ~StopSignals() {
    for (int i = 0; i < 3; ++i) sigaction(kStopSignals[i], &old_[i], nullptr);
    sigaction(SIGPIPE, &old_pipe_, nullptr);
  }

 private:
  struct sigaction old_[3], old_pipe_;
};

struct Worker {
  pid_t pid = -1;
  size_t job = 0;
  std::string tmp;
  Clock::time_point start;
  bool timed_out = false;
};

const char* SignalName(int sig) {
  return sig == SIGINT    ? "SIGINT"
         : sig == SIGTERM ? "SIGTERM"
         : sig == SIGHUP  ? "SIGHUP"
                          : "a signal";
}

double SecondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// The cause of the last "scan2bim: error: ..." line the worker logged.
std::string LastError(const std::string& log_path) {
  std::ifstream in(log_path);
  const std::string marker = "scan2bim: error: ";
  std::string line, last;
  while (std::getline(in, line)) {
    size_t at = line.find(marker);
    if (at != std::string::npos) last = line.substr(at + marker.size());
  }
  if (last.size() > 1000) last.resize(1000);
  return last;
}

// fork + exec of `exe convert INPUT -o TMP --every-option=value`, output to
// TMP/convert.log. Returns the pid, or -1 with errno set.
pid_t Spawn(const std::string& exe, const BatchJob& job, const std::string& tmp) {
  std::vector<std::string> args = {exe, "convert", job.input, "-o", tmp};
  for (std::string& flag : OptionFlags(job.options)) args.push_back(std::move(flag));
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log = tmp + "/convert.log";
  const pid_t parent = getpid();
  pid_t pid = fork();
  if (pid != 0) return pid;
  // Child: die with the batch (even on kill -9), default signal handling.
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) _exit(127);
  for (int s : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) signal(s, SIG_DFL);
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);
  int out = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  int in = open("/dev/null", O_RDONLY);
  if (out < 0 || in < 0) _exit(126);
  dup2(in, 0);
  dup2(out, 1);
  dup2(out, 2);
  execv(exe.c_str(), argv.data());
  const char msg[] = "scan2bim: error: batch: cannot execute the scan2bim binary\n";
  ssize_t ignored = write(2, msg, sizeof msg - 1);
  (void)ignored;
  _exit(127);
}

// Decides without a worker: failed (cannot run), skipped (up to date), or
// returns true to run it.
bool NeedsRun(const BatchJob& job, bool force, JobOutcome* outcome) {
  if (!job.error.empty()) {
    outcome->status = JobStatus::kFailed;
    outcome->reason = job.error;
    return false;
  }
  if (force) return true;
  try {
    outcome->checksum = FileChecksum(job.input);
  } catch (const Error& e) {
    outcome->status = JobStatus::kFailed;
    outcome->reason = e.what();
    return false;
  }
  if (!WhyNotUpToDate(job.result_dir, outcome->checksum, job.options.ToJson()).empty()) return true;
  outcome->status = JobStatus::kSkipped;
  outcome->reason = "up to date";
  return false;
}

JobOutcome Finish(const BatchJob& job, const Worker& w, int status, const BatchOptions& options) {
  JobOutcome out;
  out.seconds = SecondsSince(w.start);
  out.status = JobStatus::kFailed;
  const std::string error = LastError(w.tmp + "/convert.log");
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    try {
      std::ifstream in(w.tmp + "/report.json");
      nlohmann::json report;
      in >> report;
      out.checksum = report.at("input").value("checksum", "");
      PublishResult(w.tmp, job.result_dir);
      out.status = JobStatus::kConverted;
      return out;
    } catch (const Error& e) {
      out.reason = e.what();
    } catch (const nlohmann::json::exception&) {
      out.reason = "convert exited without a readable report.json";
    }
  } else if (w.timed_out) {
    char text[64];
    std::snprintf(text, sizeof text, "timed out after %g s (--timeout-s)", options.timeout_s);
    out.reason = text;
  } else if (g_stop_signal && WIFSIGNALED(status)) {
    out.status = JobStatus::kInterrupted;
    out.reason = std::string("batch stopped by ") + SignalName(g_stop_signal);
  } else if (WIFSIGNALED(status)) {
    out.reason = "convert crashed: " + std::string(strsignal(WTERMSIG(status)));
    if (!error.empty()) out.reason += " after: " + error;
  } else {
    out.reason = !error.empty() ? error
                                : "convert exited with status " +
                                      std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1);
  }
  RemoveTree(w.tmp);
  return out;
}

}  // namespace

void BatchOptions::Check() const {
  if (output.empty()) throw Error("batch", "", "no output root given (-o OUTROOT)");
  CheckOptionRanges("batch", *this);
}

int AvailableCores() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

const char* StatusName(JobStatus s) {
  switch (s) {
    case JobStatus::kNotStarted:
      return "not_started";
    case JobStatus::kConverted:
      return "converted";
    case JobStatus::kFailed:
      return "failed";
    case JobStatus::kSkipped:
      return "skipped";
    case JobStatus::kInterrupted:
      return "interrupted";
  }
  return "?";
}

void MarkCollisions(std::vector<BatchJob>* jobs) {
  namespace fs = std::filesystem;
  std::map<std::string, size_t> owner;
  for (size_t i = 0; i < jobs->size(); ++i) {
    BatchJob& job = (*jobs)[i];
    if (!job.error.empty()) continue;
    auto [it, inserted] = owner.emplace(job.result_dir, i);
    if (!inserted) job.error = "same result directory as " + (*jobs)[it->second].input;
  }
  for (BatchJob& job : *jobs) {
    if (!job.error.empty()) continue;
    for (fs::path p = fs::path(job.result_dir).parent_path(); !p.empty() && p != p.parent_path();
         p = p.parent_path()) {
      auto it = owner.find(p.string());
      if (it != owner.end()) {
        job.error = "result directory would be inside that of " + (*jobs)[it->second].input;
        break;
      }
    }
  }
}

BatchRun RunJobs(const std::vector<BatchJob>& jobs, const BatchOptions& options,
                 const std::string& exe, Reporter* reporter) {
  BatchRun run;
  run.outcomes.resize(jobs.size());
  run.jobs = options.jobs > 0 ? options.jobs : AvailableCores();
  const Clock::time_point start = Clock::now();
  StopSignals signals;
  std::vector<Worker> workers;
  auto running = [&] { return static_cast<int>(workers.size()); };
  auto finished = [&](size_t i, JobOutcome outcome) {
    run.outcomes[i] = std::move(outcome);
    reporter->Finished(jobs[i], run.outcomes[i], running());
  };
  // Collects the workers that have exited.
  auto reap = [&] {
    for (size_t k = 0; k < workers.size();) {
      int status = 0;
      if (waitpid(workers[k].pid, &status, WNOHANG) == workers[k].pid) {
        Worker w = workers[k];
        workers.erase(workers.begin() + static_cast<long>(k));
        finished(w.job, Finish(jobs[w.job], w, status, options));
      } else {
        ++k;
      }
    }
  };

  size_t next = 0;
  while (true) {
    reap();
    while (!g_stop_signal && running() < run.jobs && next < jobs.size()) {
      const size_t i = next++;
      JobOutcome outcome;
      if (!NeedsRun(jobs[i], options.force, &outcome)) {
        finished(i, outcome);
        continue;
      }
      Worker w;
      w.job = i;
      w.tmp = TempDirFor(jobs[i].result_dir);
      w.start = Clock::now();
      try {
        MakeDirectories(w.tmp, "batch");
      } catch (const Error& e) {
        finished(i, {JobStatus::kFailed, e.what(), outcome.checksum, 0.0});
        continue;
      }
      w.pid = Spawn(exe, jobs[i], w.tmp);
      if (w.pid < 0) {
        RemoveTree(w.tmp);
        finished(i, {JobStatus::kFailed,
                     std::string("cannot start a worker: ") + std::strerror(errno), "", 0.0});
        continue;
      }
      workers.push_back(w);
      reporter->Started(jobs[i], running());
    }
    if (g_stop_signal || (workers.empty() && next >= jobs.size())) break;
    for (Worker& w : workers) {
      if (options.timeout_s > 0 && !w.timed_out && SecondsSince(w.start) > options.timeout_s) {
        kill(w.pid, SIGKILL);
        w.timed_out = true;
      }
    }
    reporter->Tick(running());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

  if (g_stop_signal) {
    run.stop_signal = g_stop_signal;
    for (const Worker& w : workers) kill(w.pid, SIGTERM);
    const Clock::time_point deadline =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(
                           std::chrono::duration<double>(options.kill_grace_s));
    while (!workers.empty() && Clock::now() < deadline) {
      reap();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    for (const Worker& w : workers) kill(w.pid, SIGKILL);
    while (!workers.empty()) {
      reap();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  run.seconds = SecondsSince(start);
  return run;
}

}  // namespace scan2bim::batch
