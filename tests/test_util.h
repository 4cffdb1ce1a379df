// Shared helpers for tests: temporary directories and real-data lookup.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace scan2bim::testing {

// Removes the directories TempDir made once the test program has run, so
// repeated suites do not fill the disk (scenes and conversions are 10-170 MB
// each). Kept when a test failed, to look at, or when SCAN2BIM_KEEP_TEST_DIRS
// is set.
class TempDirCleaner : public ::testing::Environment {
 public:
  static TempDirCleaner& Get() {
    // Registered on first use; gtest owns the environment and tears down
    // every registered one after the last test, also one added mid-run.
    static TempDirCleaner* cleaner = [] {
      auto* c = new TempDirCleaner;
      ::testing::AddGlobalTestEnvironment(c);
      return c;
    }();
    return *cleaner;
  }
  void Add(const std::filesystem::path& dir) { dirs_.push_back(dir); }
  void TearDown() override {
    if (::testing::UnitTest::GetInstance()->Failed() || std::getenv("SCAN2BIM_KEEP_TEST_DIRS"))
      return;
    for (const auto& d : dirs_) {
      std::error_code ec;
      std::filesystem::remove_all(d, ec);
    }
  }

 private:
  std::vector<std::filesystem::path> dirs_;
};

// A fresh empty directory under the system temp dir, unique per test
// process, removed after the run unless a test failed.
inline std::string TempDir(const std::string& name) {
  namespace fs = std::filesystem;
  fs::path p =
      fs::temp_directory_path() / ("scan2bim_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  TempDirCleaner::Get().Add(p);
  return p.string();
}

// Path of a real scan under ../shared/data/real (or $SCAN2BIM_DATA); empty if absent.
inline std::string RealData(const std::string& relative) {
  namespace fs = std::filesystem;
  const char* env = std::getenv("SCAN2BIM_DATA");
  std::string root = env ? env : SCAN2BIM_DATA_DIR;
  fs::path p = fs::path(root) / relative;
  return fs::exists(p) ? p.string() : std::string();
}

}  // namespace scan2bim::testing
