// scan2bim refine-openings MODEL_DIR CLOSE_RANGE.ply... -o OUT: window frames
// rebuilt from dense close-range clouds (paper 001), see pipeline/refine_openings.h.
#include <iostream>

#include "cli_options.h"
#include "commands.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/log.h"
#include "scan2bim/pipeline/refine_openings.h"

namespace scan2bim::app {
namespace {

const char* kUsage =
    "MODEL_DIR CLOSE_RANGE.ply... -o OUT [--correspondences FILE] [options]\n\n"
    "Each dense cloud is posed, then refined by ICP onto the TLS points of the openings it\n"
    "covers. Its pose: --correspondences FILE, lines 'FROM TO xs ys zs xd yd zd' ('#'\n"
    "comments, as scan2bim register --pairs): point (xs,ys,zs) of dense cloud FROM (1 = the\n"
    "first dense cloud, in its file's coordinates) is (xd,yd,zd) of input TO = 0, the TLS\n"
    "scan of MODEL_DIR; >= 4 non-collinear pairs per cloud, rigid fit (Umeyama), RMS at\n"
    "most --refine-pairs-max-rms-m. A cloud without pairs is searched (--refine-align auto,\n"
    "the default: wall plane + in-plane depth image against the TLS around each opening;\n"
    "its up axis within --refine-align-max-tilt-deg of the true up), keeping the given\n"
    "pose when it scores as well or nothing else matches; a cloud matching no opening is\n"
    "an error naming it. --refine-align given keeps every given pose.\n"
    "OUT/refine.json: poses (method, score, transform) and the refined openings.";

}  // namespace

int RunRefineOpenings(const Args& args) {
  std::vector<std::string> inputs;
  std::string out_dir, pairs;
  RefineOptions options;
  po::options_description desc("refine-openings options");
  AddCommonFlags(&desc);
  desc.add_options()("inputs", po::value<std::vector<std::string>>(&inputs),
                     "MODEL_DIR (a convert output) then the dense close-range clouds")(
      "output,o", po::value<std::string>(&out_dir), "output directory")(
      "correspondences", po::value<std::string>(&pairs),
      "point pairs dense -> TLS giving the coarse poses (format above)");
  RegisterOptions("refine", &options, &desc);
  po::positional_options_description pos;
  pos.add("inputs", -1);
  po::variables_map vm;
  if (!ParseCommandLine("refine-openings", kUsage, args, desc, pos, &vm)) return 0;
  if (inputs.size() < 2)
    throw Error("refine-openings", "", "give MODEL_DIR and at least one dense cloud");
  if (out_dir.empty())
    throw Error("refine-openings", inputs[0], "no output directory given (-o OUT)");
  const std::vector<std::string> dense(inputs.begin() + 1, inputs.end());
  const nlohmann::json doc = RefineModelDir(inputs[0], dense, out_dir, options, pairs);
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
