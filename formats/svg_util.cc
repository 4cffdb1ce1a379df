#include "internal/svg_util.h"

#include <cmath>
#include <cstdio>
#include <fstream>

#include "scan2bim/core/atomic_file.h"
#include "scan2bim/formats/write_plan.h"

namespace scan2bim {

std::string EscapeXml(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

void WriteTextFile(const std::string& path, const std::string& text) {
  WriteFileAtomically(path, "write", [&](std::ostream& os) { os << text; });
}

namespace formats::internal {

// The plan's print scale: 1 m of the viewBox is 20 mm on paper (1:50).
constexpr double kMillimetresPerMetre = 20.0;

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", std::abs(v) < 5e-4 ? 0.0 : v);
  std::string s = buf;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s;
}

std::string SvgPoint(const Eigen::Vector2d& p) { return Num(p.x()) + "," + Num(-p.y()); }

void SvgHeader(double x0, double y0, double x1, double y1, std::ostream& os) {
  const double w = x1 - x0, h = y1 - y0;
  os << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
     << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\""
     << Num(w * kMillimetresPerMetre) << "mm\" height=\"" << Num(h * kMillimetresPerMetre)
     << "mm\" viewBox=\"" << Num(x0) << " " << Num(-y1) << " " << Num(w) << " " << Num(h)
     << "\">\n";
}

void ScaleBar(const Eigen::Vector2d& at, double width_m, std::ostream& os) {
  double len = 1;
  for (double c : {2.0, 5.0, 10.0, 20.0, 50.0, 100.0})
    if (c <= width_m / 3) len = c;
  const int parts = len <= 5 ? static_cast<int>(len) : 5;
  const double step = len / parts, bar = 0.12;
  os << "<g class=\"scale-bar\">";
  for (int i = 0; i < parts; ++i)
    os << "<rect x=\"" << Num(at.x() + i * step) << "\" y=\"" << Num(-at.y() - bar) << "\" width=\""
       << Num(step) << "\" height=\"" << Num(bar) << "\" fill=\"" << (i % 2 ? "#ffffff" : "#000000")
       << "\" stroke=\"#000\" stroke-width=\"0.01\"/>";
  auto label = [&](double x, const std::string& t) {
    os << "<text x=\"" << Num(x) << "\" y=\"" << Num(-at.y() + 0.25)
       << "\" font-size=\"0.18\" font-family=\"sans-serif\" text-anchor=\"middle\">" << t
       << "</text>";
  };
  label(at.x(), "0");
  label(at.x() + len, Num(len) + " m");
  os << "</g>\n";
}

void FrameAxes(const Eigen::Vector2d& at, const Frame& frame, std::ostream& os) {
  static const char* kNames[3] = {"x", "y", "z"};
  static const char* kColors[3] = {"#c00000", "#008000", "#0000c0"};
  os << "<g class=\"axes\">";
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d d = frame.rotation.col(i);  // file axis i in the working frame
    Eigen::Vector2d v(d.x(), d.y());
    if (v.norm() < 0.3) continue;  // along the up axis: not a plan direction
    v *= 0.6;
    const Eigen::Vector2d tip = at + v, side(-v.y() * 0.15, v.x() * 0.15);
    os << "<line x1=\"" << Num(at.x()) << "\" y1=\"" << Num(-at.y()) << "\" x2=\"" << Num(tip.x())
       << "\" y2=\"" << Num(-tip.y()) << "\" stroke=\"" << kColors[i]
       << "\" stroke-width=\"0.025\"/><path d=\"M" << SvgPoint(tip + v * 0.25) << "L"
       << SvgPoint(tip + side) << "L" << SvgPoint(tip - side) << "Z\" fill=\"" << kColors[i]
       << "\"/><text x=\"" << Num(tip.x() + v.x() * 0.5) << "\" y=\""
       << Num(-(tip.y() + v.y() * 0.5) + 0.06)
       << "\" font-size=\"0.16\" font-family=\"sans-serif\" "
       << "text-anchor=\"middle\" fill=\"" << kColors[i] << "\">" << kNames[i] << "</text>";
  }
  os << "<text x=\"" << Num(at.x()) << "\" y=\"" << Num(-at.y() + 0.3)
     << "\" font-size=\"0.14\" font-family=\"sans-serif\" text-anchor=\"middle\">input axes</text>";
  os << "</g>\n";
}

}  // namespace formats::internal
}  // namespace scan2bim
