// Converts one point cloud with the scan2bim library: read, run the pipeline,
// write the outputs, print the element counts.
// Usage: convert_cloud INPUT OUTDIR
#include <cstdio>
#include <map>
#include <string>

#include "scan2bim/core/error.h"
#include "scan2bim/formats/read_cloud.h"
#include "scan2bim/pipeline/convert.h"
#include "scan2bim/pipeline/elements.h"
#include "scan2bim/version.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s INPUT OUTDIR\n", argv[0]);
    return 2;
  }
  try {
    scan2bim::ConvertOptions options;
    options.output.formats = "obj,glb,ply,json";
    options.Check();
    const scan2bim::PointCloud cloud = scan2bim::ReadPointCloud(argv[1], options.read);
    const scan2bim::ConvertResult result = scan2bim::Convert(cloud, options);
    scan2bim::WriteOutputs(argv[2], cloud, result, options);

    std::map<std::string, int> counts;
    for (const scan2bim::Element& e : scan2bim::ListElements(result.model)) ++counts[e.cls];
    std::printf("scan2bim %s: %zu points, %zu working points, up axis %s\n", SCAN2BIM_VERSION,
                cloud.size(), result.working_points, result.frame.frame.up_axis.c_str());
    for (const auto& [cls, n] : counts) std::printf("%s %d\n", cls.c_str(), n);
  } catch (const scan2bim::Error& e) {
    std::fprintf(stderr, "convert_cloud: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
