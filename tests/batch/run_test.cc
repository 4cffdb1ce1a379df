// End-to-end tests of `scan2bim batch` (the real executable) on simulated
// scans and corrupt files: summary, resumption, --force, kill -9, SIGTERM.
// No sleeps: runs are stopped at known points by stand-in workers that hold
// jobs back, and followed through their --log-json events.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "scan2bim/batch/progress.h"
#include "scan2bim/batch/runner.h"
#include "scan2bim/batch/summary.h"
#include "scan2bim/formats/write_ply.h"
#include "scan2bim/sim/simulate.h"
#include "test_util.h"

namespace scan2bim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteText(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

// A small furnished room: ~60k points at a 1 degree step, well under a second to convert.
void WriteScan(const std::string& path, double w, double d, uint64_t seed) {
  sim::Scene s;
  sim::SceneRoom r;
  r.name = "room";
  r.polygon = {{0, 0}, {w, 0}, {w, d}, {0, d}};
  r.ceiling_z = 2.6;
  s.rooms.push_back(r);
  sim::SceneBox table;
  table.min = {1.0, 1.0, 0.0};
  table.max = {1.8, 1.6, 0.75};
  s.boxes.push_back(table);
  sim::SceneStation st;
  st.position = {w * 0.5, d * 0.45, 1.4};
  s.stations.push_back(st);
  sim::SimulateOptions o;
  o.tls_step_deg = 1.0;
  o.seed = seed;
  fs::create_directories(fs::path(path).parent_path());
  WritePointCloudPly(path, sim::Simulate(s, o).cloud);
}

struct Data {
  std::string dir;
  std::vector<std::string> good, bad;  // relative to dir
};

// good/...: n simulated scans; bad/: truncated PLY, PLY whose header lies
// about its vertex count, PCD with an inconsistent header.
Data MakeData(const std::string& dir, int n) {
  Data data{dir, {}, {}};
  for (int i = 0; i < n; ++i) {
    std::string rel = (i % 2 ? "good/sub/room" : "good/room") + std::to_string(i) + ".ply";
    WriteScan(dir + "/" + rel, 3.5 + 0.3 * i, 3.0 + 0.2 * (i % 3), 1 + i);
    data.good.push_back(rel);
  }
  const std::string ply = Slurp(dir + "/" + data.good[0]);
  WriteText(dir + "/bad/truncated.ply", ply.substr(0, ply.size() / 2));
  std::string lying = ply;
  size_t at = lying.find("element vertex ") + 15;
  lying.replace(at, lying.find('\n', at) - at, "987654");
  WriteText(dir + "/bad/lying.ply", lying);
  WriteText(dir + "/bad/header.pcd",
            "VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\n"
            "POINTS 3\nDATA ascii\n1 2 3\n4 5 6\n7 8 9\n");
  data.bad = {"bad/header.pcd", "bad/lying.ply", "bad/truncated.ply"};
  return data;
}

struct Result {
  int status = -1;
  std::string out, err;
};

// A stand-in worker for SCAN2BIM_BATCH_WORKER: the first `pass` workers run
// the real conversion, every later one blocks on opening a FIFO that nobody
// writes (until the batch kills it). A run held this way stops at a known
// point without timing assumptions. Returns the script's path.
std::string HoldingWorker(const std::string& dir, int pass) {
  fs::create_directories(dir);
  const std::string fifo = dir + "/never-written";
  if (!fs::exists(fifo) && mkfifo(fifo.c_str(), 0600) != 0) ADD_FAILURE() << "mkfifo " << fifo;
  std::string script = "#!/bin/sh\n";
  // mkdir is atomic: exactly `pass` workers get a pass.
  for (int i = 0; i < pass; ++i)
    script += "mkdir '" + dir + "/pass" + std::to_string(i) + "' 2>/dev/null && exec '" +
              SCAN2BIM_BINARY + "' \"$@\"\n";
  script += "read line < '" + fifo + "'\nexit 1\n";
  WriteText(dir + "/worker.sh", script);
  fs::permissions(dir + "/worker.sh", fs::perms::owner_all);
  return dir + "/worker.sh";
}

// Runs `scan2bim batch ARGS` in `cwd`, with a stand-in worker when given.
Result Batch(const std::string& cwd, const std::string& args, const std::string& worker = "") {
  const std::string out = cwd + "/.stdout", err = cwd + "/.stderr";
  std::string cmd = "cd '" + cwd + "' && SCAN2BIM_BATCH_WORKER='" + worker +
                    "' '" SCAN2BIM_BINARY "' batch " + args + " >'" + out + "' 2>'" + err + "'";
  int rc = std::system(cmd.c_str());
  Result r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.out = Slurp(out);
  r.err = Slurp(err);
  return r;
}

json ReadJson(const std::string& path) { return json::parse(Slurp(path)); }

std::map<std::string, json> ByInput(const json& summary) {
  std::map<std::string, json> m;
  for (const auto& e : summary["inputs"]) m[e["input"].get<std::string>()] = e;
  return m;
}

// Every directory holding labels.ply or report.json must be a complete
// result; temporaries are hidden and named .<name>.s2b-tmp.*. Returns the
// complete results.
int CheckNoPartialResults(const std::string& out_root) {
  int complete = 0;
  for (auto it = fs::recursive_directory_iterator(out_root); it != fs::end(it); ++it) {
    if (!it->is_directory()) continue;
    const std::string name = it->path().filename().string();
    if (name[0] == '.') {
      EXPECT_NE(name.find(".s2b-tmp."), std::string::npos) << it->path();
      it.disable_recursion_pending();
      continue;
    }
    bool has_files =
        fs::exists(it->path() / "labels.ply") || fs::exists(it->path() / "report.json");
    if (!has_files) continue;
    json report = ReadJson((it->path() / "report.json").string());  // throws if partial
    EXPECT_TRUE(report["input"].contains("checksum")) << it->path();
    EXPECT_TRUE(fs::exists(it->path() / "labels.ply")) << it->path();
    ++complete;
  }
  return complete;
}

class batch_run : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(testing::TempDir("batch_run"));
    data_ = new Data(MakeData(*dir_ + "/data", 3));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete data_;
    delete dir_;
  }
  static std::string* dir_;
  static Data* data_;
};
std::string* batch_run::dir_ = nullptr;
Data* batch_run::data_ = nullptr;

TEST_F(batch_run, GoodConvertBadReportedResumeAndForce) {
  const std::string& dir = *dir_;
  Result r = Batch(dir, "'data/good/*.ply' data/good/sub data/bad -o out1 -j 2 --log-json");
  ASSERT_EQ(r.status, 3) << r.err;
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << "control characters in a log";
  EXPECT_EQ(r.err.find('\r'), std::string::npos);
  json s = ReadJson(dir + "/out1/batch-summary.json");
  EXPECT_EQ(s["counts"]["converted"], 3) << s.dump(2);
  EXPECT_EQ(s["counts"]["failed"], 3);
  EXPECT_EQ(s["root"], fs::absolute(dir + "/data").string());
  auto by = ByInput(s);
  for (const auto& rel : data_->good) {
    const json& e = by.at("data/" + rel);
    EXPECT_EQ(e["status"], "converted") << e.dump();
    std::string result = "out1/" + rel.substr(0, rel.size() - 4);
    EXPECT_EQ(e["output"], result);
    json report = ReadJson(dir + "/" + result + "/report.json");
    EXPECT_EQ(report["input"]["checksum"], e["checksum"]);
    EXPECT_TRUE(fs::exists(dir + "/" + result + "/labels.ply"));
  }
  EXPECT_NE(by.at("data/bad/truncated.ply")["reason"].get<std::string>().find("truncated"),
            std::string::npos)
      << s.dump(2);
  EXPECT_NE(by.at("data/bad/lying.ply")["reason"].get<std::string>().find("987654"),
            std::string::npos);
  EXPECT_NE(by.at("data/bad/header.pcd")["reason"].get<std::string>().find("PCD header"),
            std::string::npos);
  for (const auto& rel : data_->bad)
    EXPECT_FALSE(fs::exists(dir + "/out1/" + rel.substr(0, rel.size() - 4))) << rel;
  EXPECT_EQ(CheckNoPartialResults(dir + "/out1"), 3);

  // Every stdout line is one JSON event.
  std::map<std::string, int> events;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) ++events[json::parse(line)["event"]];
  EXPECT_EQ(events["start"], 6);
  EXPECT_EQ(events["done"], 3);
  EXPECT_EQ(events["failed"], 3);
  EXPECT_EQ(events["summary"], 1);

  // Again: nothing converts, the corrupt inputs fail again.
  r = Batch(dir, "data/good data/bad -o out1 -j 2");
  EXPECT_EQ(r.status, 3) << r.err;
  s = ReadJson(dir + "/out1/batch-summary.json");
  EXPECT_EQ(s["counts"]["converted"], 0) << s.dump(2);
  EXPECT_EQ(s["counts"]["skipped"], 3);
  EXPECT_EQ(s["counts"]["failed"], 3);

  // Good inputs alone: exit 0, all skipped; --force redoes them.
  r = Batch(dir, "data/good -o out1 --root data");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(ReadJson(dir + "/out1/batch-summary.json")["counts"]["skipped"], 3);
  r = Batch(dir, "data/good -o out1 --root data --force -j 2");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(ReadJson(dir + "/out1/batch-summary.json")["counts"]["converted"], 3);
  EXPECT_EQ(CheckNoPartialResults(dir + "/out1"), 3);

  // A changed option reconverts (and is recorded); a changed input too.
  r = Batch(dir, "data/good -o out1 --root data --voxel-size-m 0.03");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(ReadJson(dir + "/out1/batch-summary.json")["counts"]["converted"], 3);
  json report = ReadJson(dir + "/out1/good/room0/report.json");
  EXPECT_DOUBLE_EQ(report["options"]["preprocess"]["voxel_size_m"].get<double>(), 0.03);
}

TEST_F(batch_run, ManifestWithPerInputFlagsAndYamlConfig) {
  const std::string& dir = *dir_;
  WriteText(dir + "/m/list.txt",
            "# scans of the first floor\n"
            "\n"
            "../data/good/room0.ply --up z --voxel-size-m 0.03   # finer\n"
            "'../data/good/sub/room1.ply'\n"
            "../data/good/room2.ply --no-such-flag 1\n");
  WriteText(dir + "/m/opts.yaml", "preprocess:\n  voxel_size_m: 0.05\nnormal_k: 20\n");
  Result r = Batch(dir, "--manifest m/list.txt --config m/opts.yaml --normal-k 18 -o out2");
  EXPECT_EQ(r.status, 3) << r.err;
  json s = ReadJson(dir + "/out2/batch-summary.json");
  EXPECT_EQ(s["counts"]["converted"], 2) << s.dump(2);
  auto by = ByInput(s);
  json& bad = by.at("data/good/room2.ply");
  EXPECT_NE(bad["reason"].get<std::string>().find("list.txt:5"), std::string::npos) << bad;
  json r0 = ReadJson(dir + "/out2/room0/report.json");
  EXPECT_DOUBLE_EQ(r0["options"]["preprocess"]["voxel_size_m"].get<double>(), 0.03);
  EXPECT_EQ(r0["options"]["preprocess"]["normal_k"], 18);  // flag over config
  json r1 = ReadJson(dir + "/out2/sub/room1/report.json");
  EXPECT_DOUBLE_EQ(r1["options"]["preprocess"]["voxel_size_m"].get<double>(), 0.05);

  // The same manifest again: the per-input options match, nothing reconverts.
  r = Batch(dir, "--manifest m/list.txt --config m/opts.yaml --normal-k 18 -o out2");
  EXPECT_EQ(ReadJson(dir + "/out2/batch-summary.json")["counts"]["skipped"], 2) << r.err;
}

TEST_F(batch_run, TimeoutFailsThatInputOnly) {
  const std::string& dir = *dir_;
  // Every worker is held back: both inputs time out however fast the machine is.
  const std::string hold = HoldingWorker(dir + "/hold5", 0);
  Result r = Batch(dir, "data/good/room0.ply data/good/sub -o out5 --timeout-s 0.1 -j 1", hold);
  EXPECT_EQ(r.status, 3) << r.err;
  json s = ReadJson(dir + "/out5/batch-summary.json");
  EXPECT_EQ(s["counts"]["failed"], 2) << s.dump(2);
  for (const json& e : s["inputs"])
    EXPECT_NE(e["reason"].get<std::string>().find("timed out"), std::string::npos) << e;
  EXPECT_EQ(CheckNoPartialResults(dir + "/out5"), 0);
  r = Batch(dir, "data/good/room0.ply -o out5 --root data/good");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(CheckNoPartialResults(dir + "/out5"), 1);
}

// The runner with a stand-in worker: a crash costs that input only.
TEST_F(batch_run, CrashingWorkerFailsThatInputOnly) {
  const std::string dir = *dir_ + "/runner";
  WriteText(dir + "/worker.sh",
            "#!/bin/sh\n"  // convert INPUT -o TMP ...
            "case \"$2\" in *crash.ply) kill -SEGV $$;; esac\n"
            "echo '{\"input\": {\"checksum\": \"c\"}}' > \"$4/report.json\"\n");
  fs::permissions(dir + "/worker.sh", fs::perms::owner_all);
  std::vector<batch::BatchJob> jobs(3);
  const char* names[] = {"a.ply", "crash.ply", "b.ply"};
  for (int i = 0; i < 3; ++i) {
    jobs[i].input = dir + "/" + names[i];
    jobs[i].result_dir = dir + "/out/" + std::string(names[i], 1);
  }
  batch::BatchOptions options;
  options.output = dir + "/out";
  options.force = true;  // no checksums of the (absent) inputs
  options.jobs = 2;
  batch::Reporter reporter(jobs.size(), false, false);
  batch::BatchRun run = batch::RunJobs(jobs, options, dir + "/worker.sh", &reporter);
  EXPECT_EQ(run.outcomes[0].status, batch::JobStatus::kConverted);
  EXPECT_EQ(run.outcomes[1].status, batch::JobStatus::kFailed);
  EXPECT_NE(run.outcomes[1].reason.find("crashed"), std::string::npos) << run.outcomes[1].reason;
  EXPECT_EQ(run.outcomes[2].status, batch::JobStatus::kConverted);
  EXPECT_TRUE(fs::exists(dir + "/out/a/report.json"));
  EXPECT_FALSE(fs::exists(dir + "/out/c"));
  EXPECT_EQ(batch::ExitStatus(run), batch::kExitInputsFailed);
}

// A batch running as a child process (--log-json), held by a stand-in worker.
struct RunningBatch {
  pid_t pid = -1;
  std::FILE* events = nullptr;  // the batch's stdout
  int alive = -1;  // read end of a pipe whose write end only the batch and its workers hold
};

RunningBatch StartBatch(const std::string& cwd, const std::string& worker,
                        const std::vector<std::string>& args) {
  int events[2], alive[2];
  if (pipe2(events, O_CLOEXEC) != 0 || pipe2(alive, O_CLOEXEC) != 0) return {};
  RunningBatch b;
  b.pid = fork();
  if (b.pid == 0) {
    if (chdir(cwd.c_str()) != 0) _exit(120);
    dup2(events[1], 1);
    fcntl(alive[1], F_SETFD, 0);  // inherited by the batch and every worker
    setenv("SCAN2BIM_BATCH_WORKER", worker.c_str(), 1);
    std::vector<std::string> all = {SCAN2BIM_BINARY, "batch"};
    all.insert(all.end(), args.begin(), args.end());
    all.push_back("--log-json");  // last: it takes an optional value
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    freopen("/dev/null", "w", stderr);
    execv(argv[0], argv.data());
    _exit(121);
  }
  close(events[1]);
  close(alive[1]);
  b.events = fdopen(events[0], "r");
  b.alive = alive[0];
  return b;
}

// Reads the batch's events until `done` inputs are done (their results are
// published before the event) and `started` workers were started; false if
// the batch ended first.
bool WaitForEvents(const RunningBatch& b, int done, int started) {
  char* line = nullptr;
  size_t size = 0;
  int d = 0, s = 0;
  while ((d < done || s < started) && getline(&line, &size, b.events) > 0) {
    const json event = json::parse(line);
    d += event["event"] == "done";
    s += event["event"] == "start";
  }
  free(line);
  return d >= done && s >= started;
}

// Waits for the batch to exit and for every process it started to be gone
// (the last holder of the lifetime pipe closes it); returns the wait status.
int WaitForExit(RunningBatch* b) {
  int status = 0;
  waitpid(b->pid, &status, 0);
  char c;
  while (read(b->alive, &c, 1) > 0) {
  }
  close(b->alive);
  std::fclose(b->events);
  return status;
}

TEST_F(batch_run, KillNineLeavesNoPartialResultAndRerunCompletes) {
  const std::string& dir = *dir_;
  if (!fs::exists(dir + "/many")) MakeData(dir + "/many", 6);
  // Two conversions run, the next ones are held until the kill.
  RunningBatch b =
      StartBatch(dir, HoldingWorker(dir + "/hold3", 2), {"many/good", "-o", "out3", "-j", "2"});
  ASSERT_GT(b.pid, 0);
  ASSERT_TRUE(WaitForEvents(b, 2, 2));
  kill(b.pid, SIGKILL);
  const int status = WaitForExit(&b);  // the workers die with the batch
  EXPECT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(CheckNoPartialResults(dir + "/out3"), 2);

  Result r = Batch(dir, "many/good -o out3 -j 2");
  ASSERT_EQ(r.status, 0) << r.err;
  json s = ReadJson(dir + "/out3/batch-summary.json");
  EXPECT_EQ(s["counts"]["skipped"], 2) << s.dump(2);
  EXPECT_EQ(s["counts"]["converted"], 4);
  EXPECT_EQ(CheckNoPartialResults(dir + "/out3"), 6);
  for (auto it = fs::recursive_directory_iterator(dir + "/out3"); it != fs::end(it); ++it)
    EXPECT_EQ(it->path().string().find(".s2b-tmp."), std::string::npos) << "left: " << it->path();
}

TEST_F(batch_run, SigtermStopsCleanlyWithSummary) {
  const std::string& dir = *dir_;
  if (!fs::exists(dir + "/many")) MakeData(dir + "/many", 6);
  RunningBatch b =
      StartBatch(dir, HoldingWorker(dir + "/hold4", 1), {"many/good", "-o", "out4", "-j", "1"});
  ASSERT_GT(b.pid, 0);
  ASSERT_TRUE(WaitForEvents(b, 1, 2));  // the second one is held
  kill(b.pid, SIGTERM);
  const int status = WaitForExit(&b);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
  json s = ReadJson(dir + "/out4/batch-summary.json");
  EXPECT_TRUE(s["interrupted"].get<bool>());
  EXPECT_EQ(s["counts"]["converted"], 1) << s.dump(2);
  EXPECT_EQ(s["counts"]["interrupted"], 1);  // the held worker, terminated
  EXPECT_EQ(s["counts"]["not_started"], 4);
  EXPECT_EQ(CheckNoPartialResults(dir + "/out4"), 1);
  for (auto it = fs::recursive_directory_iterator(dir + "/out4"); it != fs::end(it); ++it)
    EXPECT_EQ(it->path().string().find(".s2b-tmp."), std::string::npos) << "left: " << it->path();
}

}  // namespace
}  // namespace scan2bim
