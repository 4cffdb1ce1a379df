// An interrupted `convert` leaves every output or none, no stray file and its
// input untouched: SIGTERM/SIGINT before and while it writes (at its first,
// a middle and its last temporary), SIGKILL while it writes; the next run
// into the same directory removes what a SIGKILL left. The kills are
// triggered by what the run does (a temporary file appearing), never by a
// sleep; either outcome of a race is checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <iterator>
#include <string>
#include <vector>

#include "interrupt_util.h"
#include "scan2bim/core/checksum.h"
#include "scan2bim/formats/write_ply.h"
#include "scan2bim/sim/scene.h"
#include "scan2bim/sim/simulate.h"
#include "test_util.h"

namespace scan2bim {
namespace {

namespace fs = std::filesystem;

const char* const kOutputs[] = {"labels.ply",      "labels.las",  "model.obj",  "model.mtl",
                                "model.glb",       "model.gltf",  "model.om",   "model.ifc",
                                "floorplan_0.svg", "report.html", "report.json"};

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

// The input's checksum before any run.
const std::string& InputChecksum() {
  static const std::string sum = FileChecksum(BigScan());
  return sum;
}

pid_t StartConvert(const std::string& out) {
  InputChecksum();
  return testing::StartCli({"convert", BigScan(), "-o", out});
}

// Files in `dir` that are neither outputs nor temporaries.
std::vector<std::string> StrayFiles(const std::string& dir) {
  std::vector<std::string> stray;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.find(".tmp.") != std::string::npos) continue;
    if (std::find(std::begin(kOutputs), std::end(kOutputs), name) == std::end(kOutputs))
      stray.push_back(name);
  }
  return stray;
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
  // Stopped: none, or all when the signal came during the publishing renames
  // (held back until they are done).
  const int all = static_cast<int>(std::size(kOutputs));
  EXPECT_TRUE(present == all || (stopped && present == 0)) << "partial result in " << out;
  if (!temporaries_allowed) {
    EXPECT_FALSE(testing::HasTemporary(out)) << "temporary left in " << out;
  }
  EXPECT_TRUE(StrayFiles(out).empty()) << StrayFiles(out)[0] << " in " << out;
  EXPECT_EQ(FileChecksum(BigScan()), InputChecksum()) << "the input changed";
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
    testing::WaitUntilWriting(pid, out);
    kill(pid, sig);
    stopped += ExpectCleanEnd(pid, sig, out, false);
  }
  // Informational: how many of the two runs the signal caught mid-write.
  RecordProperty("stopped_while_writing", stopped);
}

// Later points of the write: a middle output and the last one (report.json,
// written just before the group is published).
TEST(pipeline_interrupt, SigtermAndSigintLaterInTheWrite) {
  const std::pair<int, const char*> points[] = {{SIGTERM, "model.gltf"}, {SIGINT, "report.json"}};
  for (const auto& [sig, file] : points) {
    const std::string out = testing::TempDir(std::string("interrupt_late_") + file) + "/out";
    const pid_t pid = StartConvert(out);
    testing::WaitUntilWriting(pid, out, file);
    kill(pid, sig);
    ExpectCleanEnd(pid, sig, out, false);
  }
}

TEST(pipeline_interrupt, SigkillWhileWritingPublishesNothing) {
  const std::string out = testing::TempDir("interrupt_kill") + "/out";
  const pid_t pid = StartConvert(out);
  testing::WaitUntilWriting(pid, out, "model.obj");
  kill(pid, SIGKILL);
  // SIGKILL cannot be caught: its temporaries stay, but no output is published.
  const bool stopped = ExpectCleanEnd(pid, SIGKILL, out, true);
  if (stopped) {
    EXPECT_TRUE(testing::HasTemporary(out)) << "nothing to clean up: the test proves nothing";
  }
  // The next convert into the directory removes the dead run's temporaries.
  const pid_t again = StartConvert(out);
  EXPECT_FALSE(ExpectCleanEnd(again, 0, out, false));
}

}  // namespace
}  // namespace scan2bim
