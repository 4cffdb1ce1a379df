// Shared by the tests that scan IFC buildings: the scene that
// scripts/ifc_to_scene.mjs exports from ../shared/data/ifc/NAME.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "test_util.h"

namespace scan2bim::testing {

inline std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The exported scene of an IFC file, or "" (and *why) when it cannot be made
// (no node, no web-ifc in tools/node, no IFC data). ctest runs every test in
// its own process: exports are kept in a shared temp directory and redone
// when the IFC file or the exporter is newer.
inline std::string ExportedIfcScene(const std::string& ifc_name, std::string* why) {
  namespace fs = std::filesystem;
  const std::string root = SCAN2BIM_SOURCE_DIR;
  const std::string web_ifc = root + "/tools/node/node_modules/web-ifc";
  const std::string ifc = RealData("../ifc/" + ifc_name);
  if (std::system("node --version > /dev/null 2>&1") != 0) return *why = "node not installed", "";
  if (!fs::exists(web_ifc)) return *why = "web-ifc not installed (scripts/install-deps.sh)", "";
  if (ifc.empty()) return *why = "no ../shared/data/ifc/" + ifc_name, "";
  const fs::path dir = fs::temp_directory_path() / "scan2bim_test_ifc_scenes";
  fs::create_directories(dir);
  const std::string out = (dir / (fs::path(ifc_name).stem().string() + ".json")).string();
  auto newest_input =
      std::max({fs::last_write_time(ifc), fs::last_write_time(root + "/scripts/ifc_to_scene.mjs"),
                fs::last_write_time(root + "/scripts/ifc_scene")});
  for (const auto& e : fs::directory_iterator(root + "/scripts/ifc_scene"))
    newest_input = std::max(newest_input, fs::last_write_time(e.path()));
  if (fs::exists(out) && fs::last_write_time(out) > newest_input) return out;
  const std::string tmp = out + "." + std::to_string(::getpid());
  const std::string cmd = "node " + root + "/scripts/ifc_to_scene.mjs " + ifc + " -o " + tmp +
                          " > " + tmp + ".log 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << Slurp(tmp + ".log");
  fs::remove(tmp + ".log");
  fs::rename(tmp, out);  // atomic: a concurrent test sees the old file or the new one
  return out;
}

}  // namespace scan2bim::testing
