// Unit tests of the batch building blocks: manifests, result paths, config
// files, temporaries, up-to-date checks, collisions.
#include "scan2bim/batch/inputs.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "scan2bim/batch/config.h"
#include "scan2bim/batch/results.h"
#include "scan2bim/batch/runner.h"
#include "scan2bim/core/error.h"
#include "scan2bim/version.h"
#include "test_util.h"

namespace scan2bim::batch {
namespace {

namespace fs = std::filesystem;

void WriteText(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << text;
}

TEST(batch_inputs, SplitManifestLine) {
  using V = std::vector<std::string>;
  EXPECT_EQ(SplitManifestLine("a/scan.pcd --up -y --voxel-size-m 0.03", "m"),
            (V{"a/scan.pcd", "--up", "-y", "--voxel-size-m", "0.03"}));
  EXPECT_EQ(SplitManifestLine("  # only a comment", "m"), V{});
  EXPECT_EQ(SplitManifestLine("'my scan.ply' x#y # tail", "m"), (V{"my scan.ply", "x#y"}));
  EXPECT_EQ(SplitManifestLine(R"("a \"b\".ply" c\ d)", "m"), (V{"a \"b\".ply", "c d"}));
  EXPECT_THROW(SplitManifestLine("'open", "m"), Error);
}

TEST(batch_inputs, ManifestPathsRelativeToItsDirectory) {
  std::string dir = testing::TempDir("batch_manifest");
  WriteText(dir + "/scans/a.ply", "x");
  WriteText(dir + "/scans/b.ply", "x");
  WriteText(dir + "/lists/m.txt",
            "# comment\n\n../scans/a.ply --up z\r\n" + dir + "/scans/*.ply\nnone/*.ply\n'bad\n");
  auto in = ReadManifest(dir + "/lists/m.txt");
  ASSERT_EQ(in.size(), 5u);
  EXPECT_EQ(in[0].path, dir + "/scans/a.ply");
  EXPECT_EQ(in[0].args, (std::vector<std::string>{"--up", "z"}));
  EXPECT_EQ(in[0].origin, dir + "/lists/m.txt:3");
  EXPECT_EQ(in[1].path, dir + "/scans/a.ply");
  EXPECT_EQ(in[2].path, dir + "/scans/b.ply");
  EXPECT_EQ(in[3].error, "no file matches the pattern");
  EXPECT_EQ(in[4].error, "unterminated quote");
  EXPECT_THROW(ReadManifest(dir + "/nope.txt"), Error);
}

TEST(batch_inputs, DirectoriesExpandToPointCloudsSkippingHidden) {
  std::string dir = testing::TempDir("batch_dir");
  for (const char* f :
       {"a/x.ply", "a/b/y.PCD", "a/notes.txt.bak", "a/.tmp/z.ply", "a/r/labels.ply"})
    WriteText(dir + "/" + f, "x");
  auto in = ExpandInput(dir + "/a", "argument");
  ASSERT_EQ(in.size(), 2u);
  EXPECT_EQ(in[0].path, dir + "/a/b/y.PCD");
  EXPECT_EQ(in[1].path, dir + "/a/x.ply");
  EXPECT_FALSE(ExpandInput(dir + "/empty_dir_missing/*.ply", "argument")[0].error.empty());
}

TEST(batch_inputs, ResultDirsMirrorRelativePaths) {
  EXPECT_EQ(CommonParent({"/d/a/b/x.ply", "/d/a/c/y.ply", "/d/a/z.ply"}), "/d/a");
  EXPECT_EQ(CommonParent({"/d/a/x.ply"}), "/d/a");
  EXPECT_EQ(ResultDirFor("/d/a/b/x.ply", "/d/a/", "out"), "out/b/x");
  EXPECT_EQ(ResultDirFor("/d/a/x.tar.ply", "/d/a", "/o"), "/o/x.tar");
  EXPECT_THROW(ResultDirFor("/e/x.ply", "/d/a", "out"), Error);
}

TEST(batch_inputs, CollisionsAreFailures) {
  std::vector<BatchJob> jobs(4);
  jobs[0].input = "a/scan.ply";
  jobs[0].result_dir = "o/a/scan";
  jobs[1].input = "a/scan.pcd";
  jobs[1].result_dir = "o/a/scan";
  jobs[2].input = "a/scan/inner.ply";
  jobs[2].result_dir = "o/a/scan/inner";
  jobs[3].input = "a/other.ply";
  jobs[3].result_dir = "o/a/other";
  MarkCollisions(&jobs);
  EXPECT_TRUE(jobs[0].error.empty());
  EXPECT_NE(jobs[1].error.find("a/scan.ply"), std::string::npos);
  EXPECT_NE(jobs[2].error.find("inside"), std::string::npos);
  EXPECT_TRUE(jobs[3].error.empty());
}

TEST(batch_config, JsonAndYamlConfigs) {
  std::string dir = testing::TempDir("batch_config");
  ConvertOptions o;
  WriteText(dir + "/a.json", R"({"preprocess": {"voxel_size_m": 0.03}, "up": "-y"})");
  LoadConvertConfig(dir + "/a.json", &o);
  EXPECT_DOUBLE_EQ(o.preprocess.voxel_size_m, 0.03);
  EXPECT_EQ(o.frame.up, "-y");
  if (!YamlConfigSupported()) GTEST_SKIP() << "built without yaml-cpp";
  WriteText(dir + "/b.yaml", "# yaml\nvoxel_size_m: 1\nclassify:\n  contact_m: 0.2\nup: z\n");
  LoadConvertConfig(dir + "/b.yaml", &o);
  EXPECT_DOUBLE_EQ(o.preprocess.voxel_size_m, 1.0);
  EXPECT_DOUBLE_EQ(o.classify.contact_m, 0.2);
  EXPECT_EQ(o.frame.up, "z");
  WriteText(dir + "/c.yml", "voxel_sise_m: 0.1\n");
  EXPECT_THROW(LoadConvertConfig(dir + "/c.yml", &o), Error);
  WriteText(dir + "/d.yml", "voxel_size_m: fine\n");
  EXPECT_THROW(LoadConvertConfig(dir + "/d.yml", &o), Error);
  WriteText(dir + "/e.yaml", "voxel_size_m: [1\n");
  EXPECT_THROW(LoadConvertConfig(dir + "/e.yaml", &o), Error);
  WriteText(dir + "/empty.yaml", "");
  EXPECT_NO_THROW(LoadConvertConfig(dir + "/empty.yaml", &o));
}

// Found by fuzz_config_yaml: a complex key ("? name" followed by a sequence or
// map) threw YAML::BadConversion out of LoadConvertConfig instead of an Error.
TEST(batch_config, YamlComplexKeysAreAnError) {
  if (!YamlConfigSupported()) GTEST_SKIP() << "built without yaml-cpp";
  std::string dir = testing::TempDir("batch_config_keys");
  ConvertOptions o;
  for (const char* text : {"classify:\n  contact_m: 0.1\n? [max_gap_m]\n: 1\n",
                           "classify:\n  ? {a: 1}\n  : 2\n", "[voxel_size_m]: 0.1\n"}) {
    WriteText(dir + "/k.yaml", text);
    try {
      LoadConvertConfig(dir + "/k.yaml", &o);
      ADD_FAILURE() << "no error for: " << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("option names must be plain words"), std::string::npos)
          << e.what();
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(batch_config, OptionFlagsCoverEveryOptionExactly) {
  ConvertOptions o;
  o.preprocess.voxel_size_m = 0.1 + 0.2;  // not representable in few digits
  auto flags = OptionFlags(o);
  size_t n = 0;
  for (const auto& section : o.ToJson()) n += section.size();
  EXPECT_EQ(flags.size(), n);
  bool found = false;
  for (const auto& f : flags) {
    if (f.rfind("--voxel-size-m=", 0) != 0) continue;
    found = true;
    EXPECT_EQ(std::stod(f.substr(15)), 0.1 + 0.2);
  }
  EXPECT_TRUE(found);
}

TEST(batch_results, TempNamesAndStaleCleanup) {
  std::string dir = testing::TempDir("batch_tmp");
  std::string tmp = TempDirFor(dir + "/sub/scan");
  std::string name = fs::path(tmp).filename().string();
  EXPECT_EQ(name.rfind(".scan.s2b-tmp.", 0), 0u) << name;
  EXPECT_TRUE(IsTempName(name));
  EXPECT_TRUE(IsTempName(name + ".old"));
  EXPECT_FALSE(IsTempName("scan"));
  fs::create_directories(tmp);  // ours: alive, kept
  // A dead process of this host (pid far above pid_max is never alive).
  std::string dead = std::string(tmp).replace(tmp.rfind(std::to_string(getpid())),
                                              std::to_string(getpid()).size(), "999999999");
  fs::create_directories(dead + "/x");
  fs::create_directories(dir + "/sub/scan2");
  EXPECT_EQ(RemoveStaleTemporaries(dir), 1u);
  EXPECT_TRUE(fs::exists(tmp));
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(dir + "/sub/scan2"));
}

TEST(batch_results, PublishReplacesAndUpToDateChecks) {
  std::string dir = testing::TempDir("batch_publish");
  ConvertOptions o;
  nlohmann::json options = o.ToJson();
  nlohmann::json report = {{"scan2bim_version", SCAN2BIM_VERSION},
                           {"input", {{"checksum", "fnv1a64:1"}}},
                           {"options", options}};
  std::string final_dir = dir + "/r";
  EXPECT_EQ(WhyNotUpToDate(final_dir, "fnv1a64:1", options), "no result yet");
  for (int round = 0; round < 2; ++round) {  // the second replaces the first
    std::string tmp = TempDirFor(final_dir);
    WriteText(tmp + "/report.json", report.dump());
    WriteText(tmp + "/labels.ply", std::to_string(round));
    PublishResult(tmp, final_dir);
    EXPECT_FALSE(fs::exists(tmp));
  }
  std::ifstream labels(final_dir + "/labels.ply");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(labels), {}), "1");
  EXPECT_EQ(WhyNotUpToDate(final_dir, "fnv1a64:1", options), "");
  EXPECT_EQ(WhyNotUpToDate(final_dir, "fnv1a64:2", options), "the input changed");
  o.preprocess.voxel_size_m = 0.05;
  EXPECT_EQ(WhyNotUpToDate(final_dir, "fnv1a64:1", o.ToJson()), "the options changed");
  fs::remove(final_dir + "/labels.ply");
  EXPECT_EQ(WhyNotUpToDate(final_dir, "fnv1a64:1", options), "labels.ply is missing");
  EXPECT_TRUE(fs::remove_all(dir) > 0);
}

}  // namespace
}  // namespace scan2bim::batch
