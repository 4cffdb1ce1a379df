// Independent readers of written models for the pipeline tests: web-ifc
// (scripts/check_ifc.mjs) and assimp. Each says why when it is missing, so
// the test can skip instead of passing silently.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace scan2bim::testing {

// tools/node's web-ifc (or $WEB_IFC_DIR), "" when not installed.
inline std::string WebIfcDir() {
  const char* env = std::getenv("WEB_IFC_DIR");
  std::string d = env ? env : std::string(SCAN2BIM_SOURCE_DIR) + "/tools/node/node_modules/web-ifc";
  return std::filesystem::exists(d + "/web-ifc-api-node.js") ? d : std::string();
}

// The web-ifc directory, or "" with *why when node or web-ifc is missing.
inline std::string WebIfcOrWhy(std::string* why) {
  if (std::system("node --version > /dev/null 2>&1") != 0) return *why = "node not installed", "";
  const std::string d = WebIfcDir();
  if (d.empty()) *why = "web-ifc not installed (scripts/install-deps.sh)";
  return d;
}

inline nlohmann::json ReadJsonFile(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// scripts/check_ifc.mjs on dir/model.ifc: its JSON (dir/check.json), *rc its exit code.
inline nlohmann::json CheckIfc(const std::string& web_ifc, const std::string& dir, int* rc) {
  const std::string cmd = "WEB_IFC_DIR=" + web_ifc + " node " + SCAN2BIM_SOURCE_DIR +
                          "/scripts/check_ifc.mjs " + dir + "/model.ifc > " + dir +
                          "/check.json 2> " + dir + "/check.log";
  *rc = std::system(cmd.c_str());
  return ReadJsonFile(dir + "/check.json");
}

// `assimp info FILE`'s output, or "" with *why when assimp is missing or
// fails to load the file.
inline std::string AssimpInfo(const std::string& file, std::string* why) {
  if (std::system("command -v assimp > /dev/null 2>&1") != 0)
    return *why = "assimp not installed", "";
  const std::string out = file + ".assimp.txt";
  if (std::system(("assimp info " + file + " > " + out + " 2>&1").c_str()) != 0)
    *why = "assimp could not load " + file;
  std::ifstream in(out);
  std::stringstream s;
  s << in.rdbuf();
  return why->empty() ? s.str() : std::string();
}

}  // namespace scan2bim::testing
