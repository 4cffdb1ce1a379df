// index.html over the results of a batch run.
#include <cstdio>
#include <sstream>

#include "scan2bim/formats/write_plan.h"

namespace scan2bim {
namespace {

using nlohmann::json;

const char* const kStyle =
    "body{font-family:sans-serif;margin:1.5em;color:#222}h1{font-size:1.4em}"
    "table{border-collapse:collapse;font-size:.9em}"
    "th,td{border:1px solid #ccc;padding:3px 8px;text-align:left;vertical-align:top}"
    "th{background:#eee}.failed{color:#a00}.converted{color:#070}.skipped{color:#555}"
    "img.thumb{width:220px;height:auto;border:1px solid #ddd;background:#fff;margin:2px}";

// A relative link: each path segment escaped for the attribute (the reader's
// file names are kept, only characters that would break the markup change).
std::string Href(const std::string& link, const std::string& file) {
  std::string path = link.empty() || link == "." ? file : link + "/" + file;
  std::string out;
  for (char c : path) {
    if (c == '%' || c == '#' || c == '?' || c == ' ') {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", static_cast<unsigned char>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  return EscapeXml(out);
}

std::string Counts(const json& counts) {
  std::string s;
  for (auto it = counts.begin(); it != counts.end(); ++it)
    s += (s.empty() ? "" : ", ") + EscapeXml(it->dump()) + " " + EscapeXml(it.key());
  return s;
}

void Row(const json& e, std::ostream& os) {
  const std::string status = e.value("status", "");
  const std::string link = e.value("link", "");
  os << "<tr><td>" << EscapeXml(e.value("input", "")) << "</td><td class=\"" << EscapeXml(status)
     << "\">" << EscapeXml(status) << "</td><td>" << EscapeXml(e.value("reason", "")) << "</td><td>"
     << Counts(e.value("element_counts", json::object())) << "</td><td>";
  if (e.value("report_html", false))
    os << "<a href=\"" << Href(link, "report.html") << "\">report</a>";
  os << "</td><td>";
  for (const json& plan : e.value("plans", json::array())) {
    const std::string f = plan.get<std::string>();
    os << "<a href=\"" << Href(link, f) << "\"><img class=\"thumb\" src=\"" << Href(link, f)
       << "\" alt=\"" << EscapeXml(f) << "\"></a>";
  }
  os << "</td></tr>\n";
}

}  // namespace

std::string BatchIndexHtml(const json& entries, const std::string& title) {
  std::ostringstream os;
  os << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>"
     << EscapeXml(title) << "</title><style>" << kStyle << "</style></head><body>\n<h1>"
     << EscapeXml(title) << "</h1>\n<table><thead><tr><th>input</th><th>status</th><th>reason"
     << "</th><th>elements</th><th>report</th><th>plans</th></tr></thead><tbody>\n";
  for (const json& e : entries) Row(e, os);
  os << "</tbody></table>\n</body></html>\n";
  return os.str();
}

}  // namespace scan2bim
