#include "scan2bim/batch/index.h"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "scan2bim/formats/write_plan.h"

namespace scan2bim::batch {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The result directory's counts and plan files, added to its summary entry.
json Describe(const json& input, const fs::path& index_dir) {
  json e = input;
  const fs::path dir = input.value("output", "");
  std::error_code ec;
  if (dir.empty() || !fs::is_directory(dir, ec)) return e;
  e["link"] =
      fs::absolute(dir, ec).lexically_relative(fs::absolute(index_dir, ec)).generic_string();
  std::ifstream in(dir / "report.json");
  json report = json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (report.is_object()) e["element_counts"] = report.value("element_counts", json::object());
  std::vector<std::string> plans;
  for (const auto& f : fs::directory_iterator(dir, ec)) {
    const std::string name = f.path().filename().string();
    if (name.rfind("floorplan_", 0) == 0 && f.path().extension() == ".svg") plans.push_back(name);
  }
  std::sort(plans.begin(), plans.end());
  e["plans"] = plans;
  e["report_html"] = fs::is_regular_file(dir / "report.html", ec);
  return e;
}

}  // namespace

void WriteBatchIndex(const json& summary, const std::string& path) {
  const fs::path index_dir =
      fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  json entries = json::array();
  for (const json& input : summary.value("inputs", json::array()))
    entries.push_back(Describe(input, index_dir));
  const json c = summary.value("counts", json::object());
  const std::string title = "scan2bim batch: " + std::to_string(c.value("converted", 0)) +
                            " converted, " + std::to_string(c.value("skipped", 0)) +
                            " up to date, " + std::to_string(c.value("failed", 0)) + " failed of " +
                            std::to_string(c.value("total", 0));
  WriteTextFile(path, BatchIndexHtml(entries, title));
}

}  // namespace scan2bim::batch
