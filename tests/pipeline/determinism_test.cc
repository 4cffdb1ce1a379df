// Same input and options -> byte-identical outputs: across runs, for 1, 2 and
// 3 worker threads ($SCAN2BIM_THREADS) and for `batch -j 1` vs `-j 2`.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>

#include "scan2bim/core/checksum.h"
#include "scan2bim/formats/write_ply.h"
#include "scan2bim/sim/scene.h"
#include "scan2bim/sim/simulate.h"
#include "test_util.h"

namespace scan2bim {
namespace {

namespace fs = std::filesystem;

const char* const kOutputs[] = {"labels.ply", "labels.las", "model.obj",
                                "model.mtl",  "model.glb",  "model.gltf",
                                "model.om",   "model.ifc",  "floorplan_0.svg"};

int RunCommand(const std::string& env_and_args, const std::string& log) {
  const std::string cmd = env_and_args + " > " + log + " 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Checksums of a result directory's files; report.json without its timings.
std::map<std::string, std::string> Fingerprint(const std::string& dir) {
  std::map<std::string, std::string> f;
  for (const char* name : kOutputs) {
    const std::string path = dir + "/" + name;
    f[name] = fs::exists(path) ? FileChecksum(path) : "missing";
  }
  nlohmann::json report = nlohmann::json::parse(Slurp(dir + "/report.json"));
  report.erase("timings_s");
  f["report.json"] = report.dump();
  // report.html without its timings table.
  std::string html = Slurp(dir + "/report.html");
  const size_t t0 = html.find("<h2 id=\"timings\">"), t1 = html.find("<h2 id=\"options\">");
  if (t0 != std::string::npos && t1 > t0) html.erase(t0, t1 - t0);
  f["report.html"] = html.empty() ? "missing" : std::to_string(std::hash<std::string>{}(html));
  return f;
}

// The sample apartment (doors, windows, several rooms) at a coarse step: every
// parallel stage (normals, viewpoints, openings per wall) has work.
std::string ApartmentScan(const std::string& dir) {
  sim::Scene scene = sim::LoadScene(std::string(SCAN2BIM_SOURCE_DIR) + "/samples/apartment.json");
  sim::SimulateOptions o;
  o.tls_step_deg = 0.8;
  const std::string path = dir + "/apartment.ply";
  WritePointCloudPly(path, sim::Simulate(scene, o).cloud);
  return path;
}

void ExpectSame(const std::map<std::string, std::string>& a,
                const std::map<std::string, std::string>& b, const std::string& what) {
  for (const auto& [name, sum] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    EXPECT_EQ(sum, b.at(name)) << name << " differs: " << what;
  }
}

TEST(pipeline_determinism, SameOutputAcrossRunsAndThreadCounts) {
  const std::string dir = testing::TempDir("determinism");
  const std::string in = ApartmentScan(dir), bin = SCAN2BIM_BINARY;
  std::map<std::string, std::map<std::string, std::string>> runs;
  for (const char* run : {"1", "2", "2b", "3"}) {
    const std::string threads(run, 1), out = dir + "/out" + run, log = out + ".log";
    ASSERT_EQ(RunCommand(
                  "SCAN2BIM_THREADS=" + threads + " " + bin + " convert " + in + " -o " + out, log),
              0)
        << Slurp(log);
    runs[run] = Fingerprint(out);
  }
  for (const auto& [name, sum] : runs["1"]) EXPECT_NE(sum, "missing") << name;
  EXPECT_EQ(runs["1"].at("model.obj").rfind("fnv1a64:", 0), 0u);
  ExpectSame(runs["2"], runs["2b"], "two runs with 2 threads");
  ExpectSame(runs["1"], runs["2"], "1 vs 2 threads");
  ExpectSame(runs["1"], runs["3"], "1 vs 3 threads");
  fs::remove_all(dir);
}

TEST(pipeline_determinism, BatchJobsDoNotChangeResults) {
  const std::string dir = testing::TempDir("determinism_batch");
  fs::create_directories(dir + "/in");
  const std::string in = ApartmentScan(dir + "/in");
  // A second input, so that -j 2 really runs two conversions side by side.
  fs::copy_file(in, dir + "/in/copy.ply");
  const std::string bin = SCAN2BIM_BINARY;
  for (const char* j : {"1", "2"}) {
    const std::string out = dir + "/j" + j;
    ASSERT_EQ(RunCommand(bin + " batch " + dir + "/in -o " + out + " -j " + j, out + ".log"), 0)
        << Slurp(out + ".log");
  }
  for (const char* name : {"apartment", "copy"}) {
    ASSERT_TRUE(fs::exists(dir + "/j1/" + name + "/report.json")) << name;
    ExpectSame(Fingerprint(dir + "/j1/" + name), Fingerprint(dir + "/j2/" + name),
               std::string("batch -j 1 vs -j 2, ") + name);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace scan2bim
