// report.html: the report.json document as one self-contained page.
#include <cstdio>
#include <sstream>

#include "scan2bim/formats/write_plan.h"

namespace scan2bim {
namespace {

using nlohmann::json;

const char* const kStyle =
    "body{font-family:sans-serif;margin:1.5em;color:#222;max-width:1300px}"
    "h1{font-size:1.5em}h2{font-size:1.2em;margin-top:1.6em;border-bottom:1px solid #ccc}"
    "table{border-collapse:collapse;font-size:.85em;margin:.4em 0}"
    "th,td{border:1px solid #ccc;padding:2px 6px;text-align:left;vertical-align:top}"
    "th{background:#eee;white-space:nowrap}th.sort{cursor:pointer}th.sort:after{content:' "
    "\\2195';color:#999}"
    "td.n{text-align:right;font-variant-numeric:tabular-nums}"
    ".plan{border:1px solid #ccc;margin:.5em 0}.plan "
    "svg{width:100%;height:auto;max-height:85vh;display:block}"
    ".warn{color:#a00}.muted{color:#777}pre{font-size:.8em}";

// Sorts a table by the clicked column: numbers by value (data-v), text
// otherwise; empty number cells last in either direction.
const char* const kScript =
    "document.querySelectorAll('table.sortable').forEach(function(t){"
    "t.querySelectorAll('th').forEach(function(th,i){th.classList.add('sort');"
    "th.addEventListener('click',function(){var b=t.tBodies[0],"
    "rows=Array.prototype.slice.call(b.rows),up=th.dataset.dir!=='up';th.dataset.dir=up?'up':'down'"
    ";"
    "function key(r){var c=r.cells[i];var v=c.getAttribute('data-v');"
    "return v===null?c.textContent:v===''?null:parseFloat(v);}"
    "rows.sort(function(x,y){var "
    "a=key(x),c=key(y);if(a===null||c===null)return(a===null)-(c===null);"
    "var r=(typeof a==='number'&&typeof c==='number')?a-c:String(a).localeCompare(String(c));"
    "return up?r:-r;});rows.forEach(function(r){b.appendChild(r);});});});});";

std::string Esc(const json& v) {
  if (v.is_null()) return "";
  return EscapeXml(v.is_string() ? v.get<std::string>() : v.dump());
}

std::string Fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// A numeric cell (sortable by value), empty when the field is absent.
std::string NumCell(const json& e, const char* key, int digits = 2) {
  auto it = e.find(key);
  if (it == e.end() || !it->is_number()) return "<td class=\"n\" data-v=\"\"></td>";
  const double v = it->get<double>();
  return "<td class=\"n\" data-v=\"" + Fixed(v, 6) + "\">" + Fixed(v, digits) + "</td>";
}

std::string Join(const json& a) {
  std::string s;
  if (!a.is_array()) return Esc(a);
  for (const auto& v : a) s += (s.empty() ? "" : ", ") + Esc(v);
  return s;
}

// Why the element is believed: its planes' fits, measured or default sizes.
std::string Evidence(const json& e, const json& planes) {
  const std::string cls = e.value("class", "");
  std::string s;
  if (cls == "wall") {
    s = "planes";
    for (const auto& p : e.value("planes", json::array())) {
      const int id = p.get<int>();
      s += " " + std::to_string(id);
      if (id >= 0 && id < static_cast<int>(planes.size()))
        s += " (rms " + Fixed(planes[id].value("rms_m", 0.0) * 100, 1) + " cm, " +
             std::to_string(planes[id].value("voxels", 0)) + " voxels)";
    }
    s += e.value("thickness_measured", false) ? "; thickness measured (both faces)"
                                              : "; thickness default (one face)";
    return EscapeXml(s);
  }
  if (cls == "door" || cls == "window")
    return EscapeXml(e.value("state", "") + ", " + std::to_string(e.value("parts", 1)) +
                     " part(s), bottom " + Fixed(e.value("bottom", 0.0), 2) + " m");
  if (cls == "floor" || cls == "ceiling") {
    const int p = e.value("plane", -1);
    return p < 0 ? "its room's outline at the room's level" : "plane " + std::to_string(p);
  }
  if (cls == "room") {
    const std::string doors = Join(e.value("doors", json::array()));
    return "doors: " + (doors.empty() ? std::string("none") : doors);
  }
  return "";
}

void ElementTable(const json& report, std::ostream& os) {
  const json planes = report.value("planes", json::array());
  os << "<h2 id=\"elements\">Elements</h2><p class=\"muted\">Click a column to sort. Sizes in "
        "metres, areas in m&#178;.</p><table class=\"sortable\" id=\"element-table\"><thead><tr>"
        "<th>id</th><th>class</th><th>storey</th><th>host</th><th>rooms</th><th>length / "
        "width</th><th>height</th><th>thickness</th><th>area</th><th>evidence</th></tr></thead>"
        "<tbody>\n";
  for (const json& e : report.value("elements", json::array())) {
    const std::string cls = e.value("class", "");
    const char* along = cls == "wall" ? "length" : "width";
    os << "<tr><td>" << Esc(e.value("id", json())) << "</td><td>" << Esc(cls) << "</td>"
       << NumCell(e, "storey", 0) << "<td>" << Esc(e.value("host", json())) << "</td><td>"
       << Join(e.value("rooms", json::array())) << "</td>" << NumCell(e, along)
       << NumCell(e, "height") << NumCell(e, "thickness", 3) << NumCell(e, "area") << "<td>"
       << Evidence(e, planes) << "</td></tr>\n";
  }
  os << "</tbody></table>\n";
}

void RoomGraph(const json& report, std::ostream& os) {
  os << "<h2 id=\"rooms\">Room graph</h2>";
  const json graph = report.value("room_graph", json::array());
  if (graph.empty()) {
    os << "<p class=\"muted\">No two rooms are connected.</p>\n";
    return;
  }
  os << "<table class=\"sortable\" id=\"room-graph\"><thead><tr><th>room</th><th>room</th>"
        "<th>through</th></tr></thead><tbody>\n";
  for (const json& l : graph)
    os << "<tr><td>" << Esc(l.value("a", json())) << "</td><td>" << Esc(l.value("b", json()))
       << "</td><td>" << (l.value("door", json()).is_null() ? "open passage" : Esc(l["door"]))
       << "</td></tr>\n";
  os << "</tbody></table>\n";
}

void PointCounts(const json& report, std::ostream& os) {
  const json counts = report.value("point_counts", json::object());
  double total = 0;
  for (const auto& c : counts) total += c.get<double>();
  os << "<h2 id=\"points\">Points per class</h2><table class=\"sortable\"><thead><tr><th>class"
        "</th><th>points</th><th>share</th></tr></thead><tbody>\n";
  for (auto it = counts.begin(); it != counts.end(); ++it) {
    const double n = it->get<double>();
    os << "<tr><td>" << Esc(it.key()) << "</td><td class=\"n\" data-v=\"" << Fixed(n, 0) << "\">"
       << Fixed(n, 0) << "</td><td class=\"n\" data-v=\"" << Fixed(n / std::max(total, 1.0), 6)
       << "\">" << Fixed(100 * n / std::max(total, 1.0), 1) << " %</td></tr>\n";
  }
  os << "</tbody></table>\n";
}

void Warnings(const json& report, std::ostream& os) {
  const json in = report.value("input", json::object());
  std::vector<std::string> w;
  for (const auto& v : in.value("warnings", json::array())) w.push_back(v.get<std::string>());
  if (in.contains("sensor_origins_reason")) w.push_back(in["sensor_origins_reason"]);
  os << "<h2 id=\"warnings\">Warnings</h2>";
  if (w.empty()) os << "<p class=\"muted\">None.</p>\n";
  for (const std::string& s : w) os << "<p class=\"warn\">" << EscapeXml(s) << "</p>\n";
}

void KeyValues(const char* title, const char* anchor, const json& obj, std::ostream& os) {
  bool sections = false;
  for (const auto& v : obj) sections |= v.is_object();
  os << "<h2 id=\"" << anchor << "\">" << title << "</h2><table class=\"sortable\"><thead><tr>"
     << (sections ? "<th>section</th>" : "") << "<th>name</th><th>value</th></tr></thead><tbody>\n";
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    if (it->is_object()) {
      for (auto jt = it->begin(); jt != it->end(); ++jt)
        os << "<tr><td>" << EscapeXml(it.key()) << "</td><td>" << EscapeXml(jt.key()) << "</td><td>"
           << Esc(*jt) << "</td></tr>\n";
    } else {
      const bool num = it->is_number();
      os << "<tr>" << (sections ? "<td></td>" : "") << "<td>" << EscapeXml(it.key()) << "</td><td"
         << (num ? " class=\"n\" data-v=\"" + Fixed(it->get<double>(), 6) + "\">" : ">")
         << (num ? Fixed(it->get<double>(), 3) : Esc(*it)) << "</td></tr>\n";
    }
  }
  os << "</tbody></table>\n";
}

void Summary(const json& report, std::ostream& os) {
  const json in = report.value("input", json::object());
  const json fr = report.value("frame", json::object());
  os << "<table><tbody><tr><th>input</th><td>" << Esc(in.value("path", json())) << " ("
     << Esc(in.value("format", json())) << ", " << Esc(in.value("points", json()))
     << " points)</td></tr><tr><th>checksum</th><td>" << Esc(in.value("checksum", json()))
     << "</td></tr><tr><th>frame</th><td>units " << Esc(fr.value("units", json())) << ", up "
     << Esc(fr.value("up_axis", json())) << " (" << Esc(fr.value("up_reason", json()))
     << ")</td></tr><tr><th>elements</th><td>";
  const json counts = report.value("element_counts", json::object());
  for (auto it = counts.begin(); it != counts.end(); ++it)
    os << (it == counts.begin() ? "" : ", ") << Esc(*it) << " " << EscapeXml(it.key());
  os << "</td></tr></tbody></table>\n";
}

// The SVG without its XML prolog, to inline in HTML.
std::string InlineSvg(const std::string& svg) {
  const size_t at = svg.find("<svg");
  return at == std::string::npos ? std::string() : svg.substr(at);
}

}  // namespace

std::string ReportHtml(const json& report,
                       const std::vector<std::pair<std::string, std::string>>& plans) {
  std::ostringstream os;
  const std::string path = report.value("input", json::object()).value("path", "");
  os << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>scan2bim report: "
     << EscapeXml(path) << "</title><style>" << kStyle << "</style></head><body>\n"
     << "<h1>scan2bim report</h1><p class=\"muted\">scan2bim "
     << Esc(report.value("scan2bim_version", json())) << "</p>\n";
  Summary(report, os);
  os << "<h2 id=\"plans\">Floor plans</h2>\n";
  if (plans.empty()) os << "<p class=\"muted\">No storey with walls or rooms.</p>\n";
  for (const auto& [label, svg] : plans)
    os << "<h3>" << EscapeXml(label) << "</h3><div class=\"plan\">" << InlineSvg(svg) << "</div>\n";
  ElementTable(report, os);
  RoomGraph(report, os);
  PointCounts(report, os);
  Warnings(report, os);
  KeyValues("Timings (s)", "timings", report.value("timings_s", json::object()), os);
  KeyValues("Options", "options", report.value("options", json::object()), os);
  os << "<script>" << kScript << "</script>\n</body></html>\n";
  return os.str();
}

}  // namespace scan2bim
