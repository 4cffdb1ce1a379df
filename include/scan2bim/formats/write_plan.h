// Human-readable outputs: SVG floor plans per storey and the self-contained
// report.html built from the report.json document.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scan2bim/core/element.h"
#include "scan2bim/core/frame.h"

namespace scan2bim {

// A labelled point for the plan background, working frame (metres, z up).
struct PlanPoint {
  float x = 0, y = 0, z = 0;
  int32_t cls = 0;  // PointClass
};

struct PlanOptions {
  // Background points drawn at most (evenly subsampled in input order).
  size_t max_points = 40000;
};

// The storeys that have walls or rooms, ascending, with their elevation (the
// lowest room floor, else the lowest wall foot; working frame, metres).
struct PlanStorey {
  int index = 0;
  double elevation_m = 0.0;
};
std::vector<PlanStorey> PlanStoreys(const std::vector<Element>& elements);

// One storey as SVG: viewBox in metres (x east, y flipped so plan north is
// up), printed at 1:50. Walls are one <path class="wall" data-id=...> each
// (their thickness, openings cut), doors <g class="door"> (leaf + swing arc),
// windows <g class="window"> (double line), rooms <g class="room"> (fill,
// name, area, height), width labels, scale bar, input-frame axes, elevation.
// `points` (may be empty) are drawn faintly behind, those of this storey only.
std::string FloorPlanSvg(const std::vector<Element>& elements, const PlanStorey& storey,
                         const std::vector<PlanStorey>& storeys, const Frame& frame,
                         const std::vector<PlanPoint>& points, const PlanOptions& options = {});

// report.html: one self-contained page (no network) with the plans inlined,
// a sortable element table, the room graph, point counts, warnings, options
// and timings, all taken from `report` (the report.json document). `plans`
// are (storey label, SVG text) pairs.
std::string ReportHtml(const nlohmann::json& report,
                       const std::vector<std::pair<std::string, std::string>>& plans);

// index.html of a batch run: one row per input with its status, reason,
// element counts and links to its report and plan thumbnails. `entries` are
// the batch summary's inputs, each with "link" (result directory relative to
// the index), "element_counts" (object), "plans" (file names) and "report_html"
// (bool) added when the result exists; `title` heads the page.
std::string BatchIndexHtml(const nlohmann::json& entries, const std::string& title);

// Escapes text for HTML / XML content and attribute values.
std::string EscapeXml(const std::string& s);

// Writes `text` to path atomically; throws Error("write", path, ...).
void WriteTextFile(const std::string& path, const std::string& text);

}  // namespace scan2bim
