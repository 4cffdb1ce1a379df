// The evaluation's human-readable summary (`scan2bim evaluate` prints it).
#include <cstdio>
#include <sstream>
#include <string>

#include "scan2bim/eval/evaluate.h"

namespace scan2bim::eval {

using nlohmann::json;

namespace {

std::string Pct(const json& v) {
  if (!v.is_number()) return "  n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%5.1f%%", 100.0 * v.get<double>());
  return buf;
}

std::string Metres(const json& v) {
  if (!v.is_number()) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f m", v.get<double>());
  return buf;
}

// Points: accuracy, the confusion matrix and per-class scores.
void PointsSummary(const json& pts, std::ostringstream& os) {
  char buf[256];
  os << "points: " << pts["count"].get<int64_t>() << ", overall accuracy "
     << Pct(pts["overall_accuracy"]) << ", mean IoU " << Pct(pts["mean_iou"]) << "\n";
  os << "  confusion (rows truth, cols predicted):\n  " << std::string(9, ' ');
  for (const auto& n : pts["classes"]) {
    std::snprintf(buf, sizeof buf, "%10s", n.get<std::string>().c_str());
    os << buf;
  }
  os << "\n";
  for (size_t r = 0; r < pts["classes"].size(); ++r) {
    std::snprintf(buf, sizeof buf, "  %-9s", pts["classes"][r].get<std::string>().c_str());
    os << buf;
    for (const auto& c : pts["confusion"][r]) {
      std::snprintf(buf, sizeof buf, "%10lld", static_cast<long long>(c.get<int64_t>()));
      os << buf;
    }
    os << "\n";
  }
  os << "  class      precision  recall      F1     IoU\n";
  for (const auto& n : pts["classes"]) {
    const json& k = pts["per_class"][n.get<std::string>()];
    std::snprintf(buf, sizeof buf, "  %-9s", n.get<std::string>().c_str());
    os << buf << "    " << Pct(k["precision"]) << "  " << Pct(k["recall"]) << "  " << Pct(k["f1"])
       << "  " << Pct(k["iou"]) << "\n";
  }
}

// Doors and windows: counts, precision / recall and size errors.
void OpeningsSummary(const json& op, std::ostringstream& os) {
  char buf[256];
  for (const char* c : {"door", "window"}) {
    const json& o = op[c];
    std::snprintf(buf, sizeof buf, "%ss: truth %d, predicted %d, TP %d FP %d FN %d", c,
                  o["truth_count"].get<int>(), o["pred_count"].get<int>(), o["tp"].get<int>(),
                  o["fp"].get<int>(), o["fn"].get<int>());
    os << buf << ", P " << Pct(o["precision"]) << " R " << Pct(o["recall"]);
    if (o.value("observed_count", json()).is_number())
      os << " (R " << Pct(o["recall_observed"]) << " of the " << o["observed_count"].get<int>()
         << " observed)";
    os << " F1 " << Pct(o["f1"]) << "; width error median " << Metres(o["median_abs_width_error_m"])
       << " max " << Metres(o["max_abs_width_error_m"]) << ", height error median "
       << Metres(o["median_abs_height_error_m"]) << " max " << Metres(o["max_abs_height_error_m"])
       << "\n";
  }
}

// Walls: ISPRS completeness / correctness, accuracy and size errors.
void WallsSummary(const json& w, std::ostringstream& os) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "walls: truth %d (%.2f m), predicted %d (%.2f m), matched %d",
                w["truth_count"].get<int>(), w["truth_length_m"].get<double>(),
                w["pred_count"].get<int>(), w["pred_length_m"].get<double>(),
                w["matched"].get<int>());
  os << buf << "\n  buffer " << Metres(w["buffer_m"]) << ": completeness " << Pct(w["completeness"])
     << ", correctness " << Pct(w["correctness"]) << " (surface: " << Pct(w["completeness_area"])
     << ", " << Pct(w["correctness_area"]) << "); completeness "
     << Pct(w.value("completeness_observed", json())) << " of the observed "
     << Metres(w.value("observed_length_m", json())) << "\n  accuracy (median truth->model within "
     << Metres(w["cutoff_m"]) << ") " << Metres(w["accuracy_m"])
     << ", median model->truth distance " << Metres(w["median_distance_m"])
     << "\n  matched walls: length error median " << Metres(w["median_abs_length_error_m"])
     << ", height error median " << Metres(w["median_abs_height_error_m"])
     << ", thickness error median " << Metres(w["median_abs_thickness_error_m"]) << "\n";
}

// Rooms: counts, shares of points and the row-normalised matrix.
void RoomsSummary(const json& r, std::ostringstream& os) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "rooms: truth %d, predicted %d, found %d",
                r["truth_count"].get<int>(), r["pred_count"].get<int>(),
                r["found_count"].get<int>());
  os << buf << "; points in the right room " << Pct(r["correct_share"]) << ", over-segmentation "
     << Pct(r["over_segmentation_share"]) << ", unlabelled " << Pct(r["unlabelled_share"])
     << ", area error (median over found rooms) " << Pct(r["median_abs_area_rel_error"])
     << ", against the observed area " << Pct(r.value("median_abs_area_rel_error_observed", json()))
     << "\n  row-normalised (rows truth):\n  " << std::string(14, ' ');
  for (const auto& c : r["columns"]) {
    std::string s = c.get<std::string>();
    if (s == "over_segmentation") s = "over-seg";
    std::snprintf(buf, sizeof buf, "%11.11s", s.c_str());
    os << buf;
  }
  os << "\n";
  for (size_t t = 0; t < r["matrix"].size(); ++t) {
    std::snprintf(buf, sizeof buf, "  %-14.14s", r["columns"][t].get<std::string>().c_str());
    os << buf;
    for (const auto& v : r["matrix"][t]) {
      std::snprintf(buf, sizeof buf, "%11.2f", v.get<double>());
      os << buf;
    }
    os << "\n";
  }
}

}  // namespace

std::string FormatSummary(const json& ev) {
  std::ostringstream os;
  if (const json& pts = ev.value("points", json()); pts.is_object()) PointsSummary(pts, os);
  if (const json& op = ev.value("openings", json()); op.is_object()) OpeningsSummary(op, os);
  if (const json& w = ev.value("walls", json()); w.is_object()) WallsSummary(w, os);
  if (const json& r = ev.value("rooms", json()); r.is_object()) RoomsSummary(r, os);
  for (const auto& n : ev.value("not_evaluated", json::array()))
    os << "not evaluated: " << n.get<std::string>() << "\n";
  for (const auto& n : ev.value("warnings", json::array()))
    os << "warning: " << n.get<std::string>() << "\n";
  return os.str();
}

}  // namespace scan2bim::eval
