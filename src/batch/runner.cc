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

namespace {

// The workers of one RunJobs call: started up to the job limit, reaped as
// they exit, killed on a timeout or a stop signal.
class Scheduler {
 public:
  Scheduler(const std::vector<BatchJob>& jobs, const BatchOptions& options, const std::string& exe,
            Reporter* reporter, BatchRun* run)
      : jobs_(jobs), options_(options), exe_(exe), reporter_(reporter), run_(run) {}

  int Running() const { return static_cast<int>(workers_.size()); }
  bool Done() const { return workers_.empty() && next_ >= jobs_.size(); }

  // Collects the workers that have exited.
  void Reap() {
    for (size_t k = 0; k < workers_.size();) {
      int status = 0;
      if (waitpid(workers_[k].pid, &status, WNOHANG) == workers_[k].pid) {
        Worker w = workers_[k];
        workers_.erase(workers_.begin() + static_cast<long>(k));
        Finished(w.job, Finish(jobs_[w.job], w, status, options_));
      } else {
        ++k;
      }
    }
  }

  // Starts jobs until the limit runs; jobs whose results are current are
  // reported without a worker.
  void StartJobs() {
    while (!g_stop_signal && Running() < run_->jobs && next_ < jobs_.size()) StartJob(next_++);
  }

  void KillTimedOut() {
    for (Worker& w : workers_) {
      if (options_.timeout_s > 0 && !w.timed_out && SecondsSince(w.start) > options_.timeout_s) {
        kill(w.pid, SIGKILL);
        w.timed_out = true;
      }
    }
  }

  // SIGTERM to every worker, SIGKILL to those still there after the grace
  // period, and every one reaped.
  void StopAll() {
    for (const Worker& w : workers_) kill(w.pid, SIGTERM);
    const Clock::time_point deadline =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(
                           std::chrono::duration<double>(options_.kill_grace_s));
    while (!workers_.empty() && Clock::now() < deadline) {
      Reap();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    for (const Worker& w : workers_) kill(w.pid, SIGKILL);
    while (!workers_.empty()) {
      Reap();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }

 private:
  void Finished(size_t i, JobOutcome outcome) {
    run_->outcomes[i] = std::move(outcome);
    reporter_->Finished(jobs_[i], run_->outcomes[i], Running());
  }

  void StartJob(size_t i) {
    JobOutcome outcome;
    if (!NeedsRun(jobs_[i], options_.force, &outcome)) {
      Finished(i, outcome);
      return;
    }
    Worker w;
    w.job = i;
    w.tmp = TempDirFor(jobs_[i].result_dir);
    w.start = Clock::now();
    try {
      MakeDirectories(w.tmp, "batch");
    } catch (const Error& e) {
      Finished(i, {JobStatus::kFailed, e.what(), outcome.checksum, 0.0});
      return;
    }
    w.pid = Spawn(exe_, jobs_[i], w.tmp);
    if (w.pid < 0) {
      RemoveTree(w.tmp);
      Finished(i, {JobStatus::kFailed,
                   std::string("cannot start a worker: ") + std::strerror(errno), "", 0.0});
      return;
    }
    workers_.push_back(w);
    reporter_->Started(jobs_[i], Running());
  }

  const std::vector<BatchJob>& jobs_;
  const BatchOptions& options_;
  const std::string& exe_;
  Reporter* reporter_;
  BatchRun* run_;
  std::vector<Worker> workers_;
  size_t next_ = 0;
};

}  // namespace

BatchRun RunJobs(const std::vector<BatchJob>& jobs, const BatchOptions& options,
                 const std::string& exe, Reporter* reporter) {
  BatchRun run;
  run.outcomes.resize(jobs.size());
  run.jobs = options.jobs > 0 ? options.jobs : AvailableCores();
  const Clock::time_point start = Clock::now();
  StopSignals signals;
  Scheduler scheduler(jobs, options, exe, reporter, &run);
  while (true) {
    scheduler.Reap();
    scheduler.StartJobs();
    if (g_stop_signal || scheduler.Done()) break;
    scheduler.KillTimedOut();
    reporter->Tick(scheduler.Running());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (g_stop_signal) {
    run.stop_signal = g_stop_signal;
    scheduler.StopAll();
  }
  run.seconds = SecondsSince(start);
  return run;
}

}  // namespace scan2bim::batch
