// libFuzzer harness for batch config files (SCAN2BIM_FUZZ_FORMAT: json or yaml)
// and, with SCAN2BIM_FUZZ_SCENE, for the simulator's scene JSON: a loader may
// only throw scan2bim::Error; anything else is a finding.
#include <cstdint>
#include <string>

#include "fuzz/fuzz_input.h"
#include "scan2bim/core/error.h"
#ifdef SCAN2BIM_FUZZ_SCENE
#include "scan2bim/sim/scene.h"
#else
#include "scan2bim/batch/config.h"
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = scan2bim::fuzz::InputPath(SCAN2BIM_FUZZ_FORMAT);
  if (!scan2bim::fuzz::WriteInput(path, data, size)) return 0;
  try {
#ifdef SCAN2BIM_FUZZ_SCENE
    scan2bim::sim::LoadScene(path);
#else
    scan2bim::ConvertOptions options;
    scan2bim::batch::LoadConvertConfig(path, &options);
    options.Check();
#endif
  } catch (const scan2bim::Error&) {
    // The documented failure: a clear error naming the file.
  }
  return 0;
}
