// index.html over a batch run's results (status, element counts, plans).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace scan2bim::batch {

// Writes `path` (atomically) from the batch summary (MakeSummary): every
// input with its status and, when its result exists, its element counts and
// links to its report.html and floorplan_*.svg, relative to the index.
void WriteBatchIndex(const nlohmann::json& summary, const std::string& path);

}  // namespace scan2bim::batch
