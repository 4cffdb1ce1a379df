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
#include "scan2bim/registration/register.h"

namespace scan2bim {

namespace {

// The pairs of dense cloud k (1-based) onto input 0 from the correspondence
// file, in the working frame.
void PairsOf(const std::vector<PointPair>& pairs, int k, const PointCloud& cloud,
             const PointCloud& input, const Frame& frame, std::vector<Eigen::Vector3d>* src,
             std::vector<Eigen::Vector3d>* dst) {
  for (const PointPair& p : pairs) {
    if (p.from != k) continue;
    src->push_back(frame.ToWorking(p.src - cloud.offset));
    dst->push_back(frame.ToWorking(p.dst - input.offset));
  }
}

void Transform(const Eigen::Matrix4d& T, std::vector<Eigen::Vector3f>* pts) {
  for (auto& p : *pts)
    p = (T.topLeftCorner<3, 3>() * p.cast<double>() + T.topRightCorner<3, 1>()).cast<float>();
}

// The conversion recorded in MODEL_DIR/report.json: its input's path and options.
void ReadModelReport(const std::string& model_dir, std::string* report_path,
                     std::string* input_path, ConvertOptions* co) {
  *report_path = (std::filesystem::path(model_dir) / "report.json").string();
  std::ifstream in(*report_path);
  if (!in) throw Error("refine-openings", *report_path, "cannot open (not a convert output?)");
  nlohmann::json report;
  try {
    in >> report;
  } catch (const nlohmann::json::exception& e) {
    throw Error("refine-openings", *report_path, std::string("invalid JSON: ") + e.what());
  }
  if (report.contains("input") && report["input"].is_object() && report["input"].contains("path") &&
      report["input"]["path"].is_string())
    *input_path = report["input"]["path"].get<std::string>();
  if (input_path->empty()) throw Error("refine-openings", *report_path, "no input path recorded");
  if (!report.contains("options"))
    throw Error("refine-openings", *report_path, "no options recorded");
  co->FromJson(report["options"], *report_path);
}

// The correspondence file's pairs, each FROM a dense cloud (1-based) TO the TLS input (0).
std::vector<PointPair> ReadPairs(const std::string& correspondences, size_t dense_count) {
  if (correspondences.empty()) return {};
  std::vector<PointPair> pairs;
  try {
    pairs = ReadPointPairs(correspondences);
  } catch (const Error& e) {
    throw Error("refine-openings", correspondences, e.cause());
  }
  for (const PointPair& p : pairs)
    if (p.to != 0 || p.from < 1 || p.from > static_cast<int>(dense_count))
      throw Error("refine-openings", correspondences,
                  "pairs go FROM a dense cloud (1.." + std::to_string(dense_count) +
                      ") TO 0 (the TLS input); found " + std::to_string(p.from) + " " +
                      std::to_string(p.to));
  return pairs;
}

// Dense cloud k read, in the working frame, and moved onto the TLS by its
// pairs when it has some, else by the automatic alignment; its pose in *poses.
PointCloud PlaceDense(const std::string& path, int k, const std::vector<PointPair>& pairs,
                      const PointCloud& input, const ConvertOptions& co,
                      const ConvertResult& result, const std::vector<Eigen::Vector3f>& tls,
                      const RefineOptions& options, nlohmann::json* poses) {
  const Frame& frame = result.frame.frame;
  PointCloud c = ReadPointCloud(path, co.read);
  for (auto& p : c.points) p = frame.ToWorking(p.cast<double>()).cast<float>();
  for (auto& p : c.sensor_origins) p = frame.ToWorking(p.cast<double>()).cast<float>();
  std::vector<Eigen::Vector3d> src, dst;
  PairsOf(pairs, k, c, input, frame, &src, &dst);
  const DensePose pose = src.empty() ? AlignDense(c, path, result.model, tls, options)
                                     : PoseFromPairs(src, dst, path, options);
  Transform(pose.T, &c.points);
  Transform(pose.T, &c.sensor_origins);
  poses->push_back(pose.ToJson());
  return c;
}

// Opening index -> element id (ListElements lists the hosted openings in order).
std::vector<std::string> OpeningElementIds(const BuildingModel& model) {
  std::vector<std::string> ids(model.openings.size());
  const std::vector<Element> elements = ListElements(model);
  size_t e = 0;
  for (size_t k = 0; k < model.openings.size(); ++k) {
    if (model.openings[k].host_wall < 0) continue;
    while (e < elements.size() && elements[e].cls != "door" && elements[e].cls != "window") ++e;
    if (e < elements.size()) ids[k] = elements[e++].id;
  }
  return ids;
}

}  // namespace

nlohmann::json RefineModelDir(const std::string& model_dir, const std::vector<std::string>& dense,
                              const std::string& out_dir, const RefineOptions& options,
                              const std::string& correspondences) {
  options.Check();
  std::string report_path, input_path;
  ConvertOptions co;
  ReadModelReport(model_dir, &report_path, &input_path, &co);
  const PointCloud input = ReadPointCloud(input_path, co.read);
  ConvertResult result = Convert(input, co);
  std::vector<Eigen::Vector3f> tls;
  tls.reserve(input.points.size());
  for (const auto& p : input.points)
    tls.push_back(result.frame.frame.ToWorking(p.cast<double>()).cast<float>());
  const std::vector<PointPair> pairs = ReadPairs(correspondences, dense.size());
  std::vector<PointCloud> clouds;
  nlohmann::json poses = nlohmann::json::array();
  for (size_t k = 0; k < dense.size(); ++k)
    clouds.push_back(PlaceDense(dense[k], static_cast<int>(k) + 1, pairs, input, co, result, tls,
                                options, &poses));
  const std::vector<OpeningRefinement> refined =
      RefineOpenings(&result.model, tls, clouds, options);
  const std::vector<std::string> ids = OpeningElementIds(result.model);
  for (auto& pj : poses)
    if (pj.contains("opening")) pj["opening_id"] = ids[pj["opening"].get<int>()];
  // The model files and refine.json are published together.
  AtomicFileGroup outputs;
  WriteOutputs(out_dir, input, result, co);
  nlohmann::json doc = {{"model_dir", model_dir},
                        {"input", input_path},
                        {"dense", dense},
                        {"poses", poses},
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
  outputs.Commit();
  LogInfo("refine-openings: " + std::to_string(ok) + " of " + std::to_string(refined.size()) +
          " covered openings refined");
  return doc;
}

}  // namespace scan2bim
