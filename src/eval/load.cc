// File side of `scan2bim evaluate`: reading the result directory and the truth.
#include <filesystem>
#include <fstream>

#include "scan2bim/core/atomic_file.h"
#include "scan2bim/core/error.h"
#include "scan2bim/eval/evaluate.h"
#include "scan2bim/formats/read_cloud.h"

namespace scan2bim::eval {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct LoadedCloud {
  PointLabels labels;
  std::vector<Eigen::Vector3d> xyz;  // file coordinates, for the sanity check
};

LoadedCloud ReadLabels(const std::string& path) {
  PointCloud cloud = ReadPointCloud(path);
  LoadedCloud out;
  out.labels.source = path;
  out.labels.count = cloud.size();
  auto take = [&](const char* name, std::vector<int32_t>* v) {
    auto it = cloud.int_fields.find(name);
    if (it == cloud.int_fields.end()) return;
    if (it->second.size() != cloud.size())
      throw Error("evaluate", path,
                  std::string("int field '") + name + "' has " + std::to_string(it->second.size()) +
                      " values for " + std::to_string(cloud.size()) + " points");
    *v = std::move(it->second);
  };
  take("class", &out.labels.cls);
  take("room", &out.labels.room);
  take("element", &out.labels.element);
  out.xyz.reserve(cloud.size());
  for (const auto& p : cloud.points) out.xyz.push_back(p.cast<double>() + cloud.offset);
  return out;
}

json ReadJsonFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("evaluate", path, "cannot open file");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw Error("evaluate", path, std::string("invalid JSON: ") + e.what());
  }
}

bool EndsWithJson(const std::string& p) {
  std::string ext = fs::path(p).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".json";
}

// The truth files by kind: at most one point cloud and one JSON; a cloud's
// JSON found beside it (NAME.truth.json or NAME.EXT.truth.json) when not given.
struct TruthFiles {
  std::string cloud, json_path;
  bool json_found_beside = false;
};

TruthFiles SortTruthFiles(const std::vector<std::string>& truth_paths, EvalInput* in) {
  TruthFiles t;
  for (const std::string& p : truth_paths) {
    if (!fs::is_regular_file(p)) throw Error("evaluate", p, "no such truth file");
    std::string& slot = EndsWithJson(p) ? t.json_path : t.cloud;
    if (!slot.empty())
      throw Error("evaluate", p,
                  "more than one truth " + std::string(EndsWithJson(p) ? "JSON" : "point cloud") +
                      " given (also " + slot + ")");
    slot = p;
  }
  if (!t.cloud.empty() && t.json_path.empty()) {
    fs::path beside =
        fs::path(t.cloud).parent_path() / (fs::path(t.cloud).stem().string() + ".truth.json");
    fs::path appended = fs::path(t.cloud + ".truth.json");
    if (fs::is_regular_file(beside) || fs::is_regular_file(appended)) {
      t.json_path = fs::is_regular_file(beside) ? beside.string() : appended.string();
      t.json_found_beside = true;
    } else {
      in->warnings.push_back("no truth JSON beside " + t.cloud + " (looked for " + beside.string() +
                             ")");
    }
  }
  return t;
}

// The contract is "same points, same order": positions checked when counts agree.
void CheckSamePoints(const LoadedCloud& result, const LoadedCloud& truth, const std::string& labels,
                     const std::string& truth_cloud, EvalInput* in) {
  if (result.xyz.size() != truth.xyz.size()) return;
  double worst = 0;
  size_t worst_i = 0;
  for (size_t i = 0; i < result.xyz.size(); ++i) {
    double d = (result.xyz[i] - truth.xyz[i]).norm();
    if (d > worst) {
      worst = d;
      worst_i = i;
    }
  }
  if (worst > 0.01)
    in->warnings.push_back("point " + std::to_string(worst_i) + " of " + labels + " lies " +
                           std::to_string(worst) + " m from the same point of " + truth_cloud +
                           ": the clouds may not be in the same order or frame");
}

}  // namespace

EvalInput LoadEvalInput(const std::string& result_dir,
                        const std::vector<std::string>& truth_paths) {
  EvalInput in;
  if (!fs::is_directory(result_dir))
    throw Error("evaluate", result_dir,
                "not a directory (expected the output of scan2bim convert)");
  if (truth_paths.empty()) throw Error("evaluate", "", "--truth is required");
  const TruthFiles truth = SortTruthFiles(truth_paths, &in);
  const std::string labels = (fs::path(result_dir) / "labels.ply").string();
  const std::string report = (fs::path(result_dir) / "report.json").string();
  const bool have_labels = fs::is_regular_file(labels);
  const bool have_report = fs::is_regular_file(report);
  if (!have_labels && !have_report)
    throw Error("evaluate", result_dir, "neither labels.ply nor report.json found");

  in.inputs = {{"result_dir", result_dir},
               {"labels", have_labels ? json(labels) : json(nullptr)},
               {"report", have_report ? json(report) : json(nullptr)},
               {"truth_points", truth.cloud.empty() ? json(nullptr) : json(truth.cloud)},
               {"truth_model", truth.json_path.empty() ? json(nullptr) : json(truth.json_path)},
               {"truth_model_found_beside_cloud", truth.json_found_beside}};

  LoadedCloud result_cloud, truth_pts;
  if (have_labels) {
    result_cloud = ReadLabels(labels);
    in.result_points = result_cloud.labels;
  }
  if (!truth.cloud.empty()) {
    truth_pts = ReadLabels(truth.cloud);
    in.truth_points = truth_pts.labels;
    in.truth_points->xyz = truth_pts.xyz;
  }
  if (have_report) in.result_model = ElementsFromJson(ReadJsonFile(report), report);
  if (!truth.json_path.empty())
    in.truth_model = ElementsFromJson(ReadJsonFile(truth.json_path), truth.json_path);
  if (have_labels && !truth.cloud.empty())
    CheckSamePoints(result_cloud, truth_pts, labels, truth.cloud, &in);
  return in;
}

json EvaluateFiles(const std::string& result_dir, const std::vector<std::string>& truth_paths,
                   const EvaluateOptions& options, std::string output_path) {
  options.Check();
  EvalInput in = LoadEvalInput(result_dir, truth_paths);
  json ev = Evaluate(in, options);
  if (output_path.empty()) output_path = (fs::path(result_dir) / "evaluation.json").string();
  WriteFileAtomically(output_path, "evaluate", [&](std::ostream& os) { os << ev.dump(2) << "\n"; });
  return ev;
}

}  // namespace scan2bim::eval
