// Helpers for tests that interrupt a scan2bim command: start it as a child,
// wait until it writes (a temporary output appears), check what it left.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

namespace scan2bim::testing {

// Runs `scan2bim args...` as a child process, its output to /dev/null.
inline pid_t StartCli(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    std::vector<char*> argv{const_cast<char*>(SCAN2BIM_BINARY)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(SCAN2BIM_BINARY, argv.data());
    _exit(127);
  }
  return pid;
}

// True when `dir` holds a temporary (`<target>.tmp.<pid>.<n>`) whose name
// starts with `prefix`.
inline bool HasTemporary(const std::string& dir, const std::string& prefix = "") {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.find(".tmp.") != std::string::npos && name.rfind(prefix, 0) == 0) return true;
  }
  return false;
}

// Polls (1 ms) until the run has a temporary of `prefix` (any when empty) in
// `dir` or has ended.
inline void WaitUntilWriting(pid_t pid, const std::string& dir, const std::string& prefix = "") {
  for (;;) {
    if (HasTemporary(dir, prefix)) return;
    siginfo_t info{};
    if (waitid(P_PID, pid, &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

}  // namespace scan2bim::testing
