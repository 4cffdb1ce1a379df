// Writes small valid inputs for the config and scene fuzzers (a separate tool:
// it links the pipeline and the simulator, make_seeds only the readers):
// make_config_seeds OUTDIR SAMPLES_DIR writes OUTDIR/config/{json,yaml}/ and
// OUTDIR/scene/.
#include <filesystem>
#include <fstream>

#include "scan2bim/pipeline/convert.h"
#include "scan2bim/sim/scene.h"

namespace {

namespace fs = std::filesystem;

void Put(const std::string& path, const std::string& bytes) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
}

// The default options, flat and sectioned, as JSON and YAML.
void ConfigSeeds(const std::string& dir) {
  const nlohmann::json sections = scan2bim::ConvertOptions().ToJson();
  Put(dir + "/json/seed_sections.json", sections.dump(1));
  Put(dir + "/json/seed_flat.json", R"({"voxel_size_m": 0.03, "formats": "obj,json"})");
  std::string yaml;
  for (const auto& [name, section] : sections.items()) {
    yaml += name + ":\n";
    for (const auto& [key, value] : section.items())
      yaml += "  " + key + ": " + value.dump() + "\n";
  }
  Put(dir + "/yaml/seed_sections.yaml", yaml);
  Put(dir + "/yaml/seed_flat.yaml", "voxel_size_m: 0.03\nformats: obj,json\n");
}

// The sample scenes, re-serialised by the scene writer.
void SceneSeeds(const std::string& samples, const std::string& dir) {
  fs::create_directories(dir);
  for (const char* name : {"room", "apartment", "two_storey"}) {
    const std::string path = samples + "/" + name + ".json";
    if (fs::exists(path))
      Put(dir + "/" + name + ".json",
          scan2bim::sim::SceneToJson(scan2bim::sim::LoadScene(path)).dump(1));
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) return 2;
  ConfigSeeds(std::string(argv[1]) + "/config");
  SceneSeeds(argv[2], std::string(argv[1]) + "/scene");
  return 0;
}
