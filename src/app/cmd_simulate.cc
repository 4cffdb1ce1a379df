// scan2bim simulate SCENE.json -o OUT.ply: a virtual TLS / Kinect scan of a
// scene file (polygon or mesh scene) with per-point ground truth, plus OUT.truth.json.
#include <iostream>

#include "cli_options.h"
#include "commands.h"
#include "scan2bim/core/atomic_file.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/log.h"
#include "scan2bim/core/options.h"
#include "scan2bim/formats/write_ply.h"
#include "scan2bim/sim/scene.h"
#include "scan2bim/sim/simulate.h"

namespace scan2bim::app {
namespace {

// Applies the scene's "simulate" defaults to options the user did not set.
class SceneDefaults {
 public:
  SceneDefaults(const nlohmann::json& defaults, const po::variables_map& vm)
      : defaults_(defaults), vm_(vm) {}
  template <class T>
  void operator()(const char* name, T& value, const Range&, const char*) {
    auto it = defaults_.find(name);
    if (it == defaults_.end()) return;
    const std::string flag = FlagName(name);
    if (vm_.count(flag) && !vm_[flag].defaulted()) return;  // the command line wins
    value = it->template get<T>();
  }

 private:
  const nlohmann::json& defaults_;
  const po::variables_map& vm_;
};

std::string TruthPath(const std::string& ply) {
  const std::string ext = ".ply";
  if (ply.size() > ext.size() && ply.compare(ply.size() - ext.size(), ext.size(), ext) == 0)
    return ply.substr(0, ply.size() - ext.size()) + ".truth.json";
  return ply + ".truth.json";
}

}  // namespace

int RunSimulate(const Args& args) {
  std::string scene_path, out_path;
  sim::SimulateOptions options;
  po::options_description desc("simulate options");
  AddCommonFlags(&desc);
  desc.add_options()("scene", po::value<std::string>(&scene_path), "scene JSON file")(
      "output,o", po::value<std::string>(&out_path), "output PLY (truth JSON written beside it)");
  RegisterOptions("sensor", &options, &desc);
  po::positional_options_description positional;
  positional.add("scene", 1);
  po::variables_map vm;
  if (!ParseCommandLine("simulate", "SCENE.json -o OUT.ply [options]", args, desc, positional, &vm))
    return 0;
  if (scene_path.empty())
    throw Error("simulate", "", "no scene file given (see scan2bim simulate --help)");
  if (out_path.empty()) throw Error("simulate", scene_path, "no output given: use -o OUT.ply");

  const sim::Scene scene = sim::LoadScene(scene_path);
  SceneDefaults defaults(scene.simulate, vm);
  VisitOptions(options, defaults);
  sim::SimulateResult result;
  try {
    result = sim::Simulate(scene, options);
  } catch (const Error& e) {
    if (!e.file().empty()) throw;
    throw Error(e.stage(), scene_path, e.cause());
  }
  result.truth["source"] = scene_path;
  result.truth["options"] = OptionsToJson(options);
  WritePointCloudPly(out_path, result.cloud);
  const std::string truth_path = TruthPath(out_path);
  WriteFileAtomically(truth_path, "simulate",
                      [&](std::ostream& os) { os << result.truth.dump(1) << "\n"; });
  const size_t stations = result.truth["stations"].size();  // after --storey / --stations
  if (GetLogLevel() != LogLevel::kQuiet)
    std::cout << result.cloud.size() << " points (" << options.sensor << ", " << stations
              << " station" << (stations == 1 ? "" : "s") << ") -> " << out_path << ", truth -> "
              << truth_path << "\n";
  return 0;
}

}  // namespace scan2bim::app
