// An interrupted `split` or `merge` publishes all its outputs or none: SIGTERM
// while split writes its parts' records or their files, SIGKILL at its last
// file (parts.json), and SIGTERM/SIGKILL while merge writes report.json, after
// its model files. A SIGKILL leaves temporaries (`*.tmp.<pid>.<n>`), which the
// next run of the command into the same directory removes, and, when it lands
// between the publishing renames, some outputs but never the completion mark
// (parts.json, report.json), renamed last. The kills are
// triggered by a temporary appearing, never by a sleep; either outcome of a
// race is checked.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "interrupt_util.h"
#include "scan2bim/formats/write_ply.h"
#include "scan2bim/pipeline/convert.h"
#include "scan2bim/sim/scene.h"
#include "scan2bim/sim/simulate.h"
#include "test_util.h"

namespace scan2bim {
namespace {

namespace fs = std::filesystem;

// Non-temporary files in `dir` (outputs, or anything else a run left).
std::vector<std::string> Published(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.find(".tmp.") == std::string::npos) names.push_back(name);
  }
  return names;
}

// Waits for the run. Stopped by `sig`: nothing published (or everything, when
// the signal came during the publishing renames, held back until they were
// done), and no temporary unless the signal was SIGKILL. Finished first: exit
// 0 with `expected` outputs. Returns true when the signal stopped it.
bool ExpectAllOrNone(pid_t pid, int sig, const std::string& out, size_t expected) {
  int status = 0;
  EXPECT_EQ(waitpid(pid, &status, 0), pid);
  const std::vector<std::string> files = Published(out);
  if (!WIFSIGNALED(status)) {
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
    EXPECT_EQ(files.size(), expected) << out;
    EXPECT_FALSE(testing::HasTemporary(out)) << "temporary left in " << out;
    return false;
  }
  EXPECT_EQ(WTERMSIG(status), sig);
  if (sig != SIGKILL) {
    EXPECT_TRUE(files.empty() || files.size() == expected)
        << "partial result in " << out << ": " << files.size() << " files";
    EXPECT_FALSE(testing::HasTemporary(out)) << "temporary left in " << out;
  } else {
    // SIGKILL cannot be held back: a kill between the publishing renames
    // leaves some of them done, but parts.json, the completion mark, is
    // renamed last, so it is never there without every part.
    EXPECT_TRUE(!fs::exists(out + "/parts.json") || files.size() == expected)
        << "parts.json published without all parts in " << out << ": " << files.size();
  }
  return true;
}

// The two-storey sample (0.2M points): split by storey gives two parts.
const std::string& TwoStoreyScan() {
  static const std::string path = [] {
    const std::string dir = testing::TempDir("interrupt_split_in");
    sim::SimulateOptions o;
    o.tls_step_deg = 0.5;
    WritePointCloudPly(
        dir + "/scan.ply",
        sim::Simulate(sim::LoadScene(std::string(SCAN2BIM_SOURCE_DIR) + "/samples/two_storey.json"),
                      o)
            .cloud);
    return dir + "/scan.ply";
  }();
  return path;
}

pid_t StartSplit(const std::string& out) {
  return testing::StartCli({"split", TwoStoreyScan(), "-o", out, "--by", "storey"});
}

constexpr size_t kSplitOutputs = 3;  // part_0.ply, part_1.ply, parts.json

TEST(pipeline_interrupt_split, SigtermWhileWritingLeavesNothing) {
  // The parts' records (first pass of the write), then the parts' files.
  for (const char* prefix : {"slot_", "part_"}) {
    const std::string out = testing::TempDir(std::string("interrupt_split_") + prefix) + "/out";
    TwoStoreyScan();
    const pid_t pid = StartSplit(out);
    testing::WaitUntilWriting(pid, out, prefix);
    kill(pid, SIGTERM);
    ExpectAllOrNone(pid, SIGTERM, out, kSplitOutputs);
  }
}

TEST(pipeline_interrupt_split, SigkillLeavesTemporariesTheNextRunRemoves) {
  const std::string out = testing::TempDir("interrupt_split_kill") + "/out";
  TwoStoreyScan();
  const pid_t pid = StartSplit(out);
  testing::WaitUntilWriting(pid, out, "parts.json");
  kill(pid, SIGKILL);
  if (ExpectAllOrNone(pid, SIGKILL, out, kSplitOutputs)) {
    EXPECT_TRUE(testing::HasTemporary(out)) << "nothing to clean up: the test proves nothing";
  }
  EXPECT_FALSE(ExpectAllOrNone(StartSplit(out), 0, out, kSplitOutputs));
}

// One converted room as merge's single part.
const std::string& PartDir() {
  static const std::string dir = [] {
    const std::string d = testing::TempDir("interrupt_merge_part");
    sim::SimulateOptions o;
    o.tls_step_deg = 0.8;
    const std::string scan = d + "/room.ply";
    WritePointCloudPly(
        scan, sim::Simulate(
                  sim::LoadScene(std::string(SCAN2BIM_SOURCE_DIR) + "/samples/apartment.json"), o)
                  .cloud);
    ConvertFile(scan, d + "/part", ConvertOptions());
    return d + "/part";
  }();
  return dir;
}

constexpr size_t kMergeOutputs = 7;  // model.obj/.mtl/.glb/.gltf/.om/.ifc, report.json, plans

TEST(pipeline_interrupt_merge, StopAtTheReportPublishesNothing) {
  PartDir();
  // The model files are written before report.json: a stop at its temporary
  // used to leave them published without it.
  int stopped = 0;
  for (int run = 0; run < 4; ++run) {
    const int sig = run % 2 ? SIGKILL : SIGTERM;
    const std::string out = testing::TempDir("interrupt_merge_" + std::to_string(run)) + "/out";
    const pid_t pid = testing::StartCli({"merge", PartDir(), "-o", out});
    testing::WaitUntilWriting(pid, out, "report.json");
    kill(pid, sig);
    int status = 0;
    EXPECT_EQ(waitpid(pid, &status, 0), pid);
    const std::vector<std::string> files = Published(out);
    const bool all = files.size() >= kMergeOutputs && fs::exists(out + "/report.json");
    if (WIFSIGNALED(status)) {
      ++stopped;
      if (sig == SIGTERM) {
        // None, or all when the signal came during the (signal-blocked) renames.
        EXPECT_TRUE(files.empty() || all) << "partial result in " << out << ": " << files.size();
      } else {
        // SIGKILL cannot be blocked: a kill between the renames leaves some
        // model files published, but report.json (the completion mark batch
        // runs and merge read) goes last, so it is never there alone.
        EXPECT_TRUE(!fs::exists(out + "/report.json") || all)
            << "report.json published without the model in " << out << ": " << files.size();
      }
      if (files.empty()) {
        EXPECT_EQ(testing::HasTemporary(out), sig == SIGKILL) << out;
      }
    } else {
      EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
      EXPECT_TRUE(all) << out;
    }
    if (sig != SIGKILL) continue;
    // The next merge into the directory completes and removes the temporaries.
    const pid_t again = testing::StartCli({"merge", PartDir(), "-o", out});
    EXPECT_EQ(waitpid(again, &status, 0), again);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
    EXPECT_TRUE(fs::exists(out + "/report.json")) << out;
    EXPECT_FALSE(testing::HasTemporary(out)) << "temporary left in " << out;
  }
  // Informational: how many runs the signal caught mid-write.
  RecordProperty("stopped_while_writing", stopped);
}

}  // namespace
}  // namespace scan2bim
