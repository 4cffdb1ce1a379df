// scan2bim refine-openings MODEL_DIR CLOSE_RANGE.ply... -o OUT: window frames
// rebuilt from dense close-range clouds (paper 001), see pipeline/refine_openings.h.
#include <iostream>

#include "cli_options.h"
#include "commands.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/log.h"
#include "scan2bim/pipeline/refine_openings.h"

namespace scan2bim::app {

int RunRefineOpenings(const Args& args) {
  std::vector<std::string> inputs;
  std::string out_dir;
  RefineOptions options;
  po::options_description desc("refine-openings options");
  AddCommonFlags(&desc);
  desc.add_options()("inputs", po::value<std::vector<std::string>>(&inputs),
                     "MODEL_DIR (a convert output) then the dense close-range clouds")(
      "output,o", po::value<std::string>(&out_dir), "output directory");
  RegisterOptions("refine", &options, &desc);
  po::positional_options_description pos;
  pos.add("inputs", -1);
  po::variables_map vm;
  if (!ParseCommandLine("refine-openings", "MODEL_DIR CLOSE_RANGE.ply... -o OUT [options]", args,
                        desc, pos, &vm))
    return 0;
  if (inputs.size() < 2)
    throw Error("refine-openings", "", "give MODEL_DIR and at least one dense cloud");
  if (out_dir.empty())
    throw Error("refine-openings", inputs[0], "no output directory given (-o OUT)");
  const std::vector<std::string> dense(inputs.begin() + 1, inputs.end());
  const nlohmann::json doc = RefineModelDir(inputs[0], dense, out_dir, options);
  if (GetLogLevel() != LogLevel::kQuiet)
    for (const auto& o : doc["openings"]) {
      char buf[256];
      std::snprintf(
          buf, sizeof buf,
          "%s: %s width %.1f height %.1f depth %.1f frame %.1f x %.1f mm, cloud-to-mesh "
          "mean %.2f rms %.2f mm\n",
          o.value("id", std::string("?")).c_str(), o["ok"].get<bool>() ? "refined" : "not refined",
          1000 * o["width_m"].get<double>(), 1000 * o["height_m"].get<double>(),
          1000 * o["reveal_depth_m"].get<double>(), 1000 * o["frame_bar_m"].get<double>(),
          1000 * o["frame_depth_m"].get<double>(), o["cloud_to_mesh_mean_mm"].get<double>(),
          o["cloud_to_mesh_rms_mm"].get<double>());
      std::cout << buf;
    }
  return 0;
}

}  // namespace scan2bim::app
