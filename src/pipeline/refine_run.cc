// refine-openings as a command: the recorded conversion, the dense clouds,
// the refinement and the outputs.
#include <filesystem>
#include <fstream>

#include "scan2bim/core/atomic_file.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/log.h"
#include "scan2bim/formats/read_cloud.h"
#include "scan2bim/pipeline/convert.h"
#include "scan2bim/pipeline/elements.h"
#include "scan2bim/pipeline/refine_openings.h"

namespace scan2bim {

nlohmann::json RefineModelDir(const std::string& model_dir, const std::vector<std::string>& dense,
                              const std::string& out_dir, const RefineOptions& options) {
  options.Check();
  const std::string report_path = (std::filesystem::path(model_dir) / "report.json").string();
  std::ifstream in(report_path);
  if (!in) throw Error("refine-openings", report_path, "cannot open (not a convert output?)");
  nlohmann::json report;
  try {
    in >> report;
  } catch (const nlohmann::json::exception& e) {
    throw Error("refine-openings", report_path, std::string("invalid JSON: ") + e.what());
  }
  std::string input_path;
  if (report.contains("input") && report["input"].is_object() && report["input"].contains("path") &&
      report["input"]["path"].is_string())
    input_path = report["input"]["path"].get<std::string>();
  if (input_path.empty()) throw Error("refine-openings", report_path, "no input path recorded");
  ConvertOptions co;
  if (!report.contains("options"))
    throw Error("refine-openings", report_path, "no options recorded");
  co.FromJson(report["options"], report_path);
  const PointCloud input = ReadPointCloud(input_path, co.read);
  ConvertResult result = Convert(input, co);
  std::vector<Eigen::Vector3f> tls;
  tls.reserve(input.points.size());
  for (const auto& p : input.points)
    tls.push_back(result.frame.frame.ToWorking(p.cast<double>()).cast<float>());
  std::vector<PointCloud> clouds;
  for (const std::string& path : dense) {
    PointCloud c = ReadPointCloud(path, co.read);
    for (auto& p : c.points) p = result.frame.frame.ToWorking(p.cast<double>()).cast<float>();
    for (auto& p : c.sensor_origins)
      p = result.frame.frame.ToWorking(p.cast<double>()).cast<float>();
    clouds.push_back(std::move(c));
  }
  const std::vector<OpeningRefinement> refined =
      RefineOpenings(&result.model, tls, clouds, options);
  // Opening index -> element id (ListElements lists the hosted openings in order).
  std::vector<std::string> ids(result.model.openings.size());
  {
    const std::vector<Element> elements = ListElements(result.model);
    size_t e = 0;
    for (size_t k = 0; k < result.model.openings.size(); ++k) {
      if (result.model.openings[k].host_wall < 0) continue;
      while (e < elements.size() && elements[e].cls != "door" && elements[e].cls != "window") ++e;
      if (e < elements.size()) ids[k] = elements[e++].id;
    }
  }
  WriteOutputs(out_dir, input, result, co);
  nlohmann::json doc = {{"model_dir", model_dir},
                        {"input", input_path},
                        {"dense", dense},
                        {"openings", nlohmann::json::array()}};
  size_t ok = 0;
  for (const OpeningRefinement& r : refined) {
    nlohmann::json j = r.ToJson();
    j["id"] = ids[r.opening];
    doc["openings"].push_back(j);
    ok += r.ok;
  }
  doc["refined"] = ok;
  WriteFileAtomically((std::filesystem::path(out_dir) / "refine.json").string(), "refine-openings",
                      [&](std::ostream& os) { os << doc.dump(1) << "\n"; });
  LogInfo("refine-openings: " + std::to_string(ok) + " of " + std::to_string(refined.size()) +
          " covered openings refined");
  return doc;
}

}  // namespace scan2bim
