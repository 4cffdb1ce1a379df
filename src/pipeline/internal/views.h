// The human-readable outputs of convert: SVG floor plans and report.html
// (internal to the pipeline; the formats module draws them).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "scan2bim/core/element.h"
#include "scan2bim/pipeline/convert.h"

namespace scan2bim::pipeline::internal {

// (storey label, file name, SVG text) of every storey's plan.
struct PlanFile {
  std::string label, file_name, svg;
};
std::vector<PlanFile> MakePlans(const PointCloud& input, const ConvertResult& result,
                                const std::vector<Element>& elements, bool with_points);

// The plans as (label, SVG) pairs for ReportHtml.
std::vector<std::pair<std::string, std::string>> PlanPairs(const std::vector<PlanFile>& plans);

}  // namespace scan2bim::pipeline::internal
