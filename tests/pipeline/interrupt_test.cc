// An interrupted `convert` leaves every output or none, and no temporaries:
// SIGTERM/SIGINT before and while it writes, SIGKILL while it writes. The
// kills are triggered by what the run does (its first temporary file
// appearing), never by a sleep; either outcome of a race is checked.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <iterator>
#include <thread>

#include "scan2bim/formats/write_ply.h"
#include "scan2bim/sim/scene.h"
#include "scan2bim/sim/simulate.h"
#include "test_util.h"

namespace scan2bim {
namespace {

namespace fs = std::filesystem;

const char* const kOutputs[] = {"labels.ply",  "labels.las", "model.obj", "model.mtl",
                                "model.glb",   "model.gltf", "model.om",  "floorplan_0.svg",
                                "report.html", "report.json"};

// The sample apartment at 0.5 degrees: about a million points, seconds to convert.
const std::string& BigScan() {
  static const std::string path = [] {
    const std::string dir = testing::TempDir("interrupt_in");
    sim::SimulateOptions o;
    o.tls_step_deg = 0.5;
    sim::Scene scene = sim::LoadScene(std::string(SCAN2BIM_SOURCE_DIR) + "/samples/apartment.json");
    WritePointCloudPly(dir + "/apartment.ply", sim::Simulate(scene, o).cloud);
    return dir + "/apartment.ply";
  }();
  return path;
}

pid_t StartConvert(const std::string& out) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    execl(SCAN2BIM_BINARY, SCAN2BIM_BINARY, "convert", BigScan().c_str(), "-o", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

bool HasTemporary(const std::string& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) return true;
  return false;
}

// Polls (1 ms) until the run has a temporary output file or has ended.
void WaitUntilWriting(pid_t pid, const std::string& out) {
  for (;;) {
    if (HasTemporary(out)) return;
    siginfo_t info{};
    if (waitid(P_PID, pid, &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

// Waits for the run; checks all-or-none outputs. Returns true when the signal
// stopped it (false: it had finished first, with every output).
bool ExpectCleanEnd(pid_t pid, int sig, const std::string& out, bool temporaries_allowed) {
  int status = 0;
  EXPECT_EQ(waitpid(pid, &status, 0), pid);
  const bool stopped = WIFSIGNALED(status);
  if (stopped) {
    EXPECT_EQ(WTERMSIG(status), sig);
  } else {
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
  }
  int present = 0;
  for (const char* f : kOutputs) present += fs::exists(out + "/" + f);
  EXPECT_EQ(present, stopped ? 0 : static_cast<int>(std::size(kOutputs)))
      << "partial result in " << out;
  if (!temporaries_allowed) {
    EXPECT_FALSE(HasTemporary(out)) << "temporary left in " << out;
  }
  return stopped;
}

TEST(pipeline_interrupt, SigtermBeforeWriting) {
  const std::string out = testing::TempDir("interrupt_early") + "/out";
  BigScan();
  const pid_t pid = StartConvert(out);
  kill(pid, SIGTERM);  // long before a million points are read and converted
  EXPECT_TRUE(ExpectCleanEnd(pid, SIGTERM, out, false));
}

TEST(pipeline_interrupt, SigtermAndSigintWhileWriting) {
  int stopped = 0;
  for (int sig : {SIGTERM, SIGINT}) {
    const std::string out = testing::TempDir("interrupt_write_" + std::to_string(sig)) + "/out";
    const pid_t pid = StartConvert(out);
    WaitUntilWriting(pid, out);
    kill(pid, sig);
    stopped += ExpectCleanEnd(pid, sig, out, false);
  }
  // Informational: how many of the two runs the signal caught mid-write.
  RecordProperty("stopped_while_writing", stopped);
}

TEST(pipeline_interrupt, SigkillWhileWritingPublishesNothing) {
  const std::string out = testing::TempDir("interrupt_kill") + "/out";
  const pid_t pid = StartConvert(out);
  WaitUntilWriting(pid, out);
  kill(pid, SIGKILL);
  // SIGKILL cannot be caught: its temporaries stay, but no output is published.
  ExpectCleanEnd(pid, SIGKILL, out, true);
}

}  // namespace
}  // namespace scan2bim
