// floorplan_<storey>.svg: a storey's walls, openings and rooms as a clean
// vector plan (viewBox in metres, plan y flipped so north is up).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "internal/svg_util.h"
#include "scan2bim/core/math.h"
#include "scan2bim/core/point_cloud.h"
#include "scan2bim/formats/write_plan.h"

namespace scan2bim {
namespace {

using formats::internal::Num;
using formats::internal::SvgPoint;
using V2 = Eigen::Vector2d;

// Plan cut height above the storey elevation: walls standing there are drawn.
constexpr double kCutHeightM = 1.0;
// Storey ranges begin half a metre below their elevation (as ListElements' storeys).
constexpr double kStoreyBelowM = 0.5;
constexpr double kMarginM = 0.8;     // blank border around the drawing
constexpr double kTitleBandM = 0.9;  // space above for the title line
constexpr double kFootBandM = 1.1;   // space below for the scale bar and axes

struct PlanWall {
  const Element* e = nullptr;
  V2 a, b, u, n;  // axis ends, unit direction, unit normal (left of u)
  double length = 0, thickness = 0;
  double room_side = 1;  // +1: the observed room face is on +n
};

struct PlanOpening {
  const Element* e = nullptr;
  const PlanWall* wall = nullptr;
  double s0 = 0, s1 = 0;  // along the wall axis
};

V2 XY(const nlohmann::json& p) { return {p.at(0).get<double>(), p.at(1).get<double>()}; }

PlanWall MakeWall(const Element& e, const Frame& frame) {
  PlanWall w;
  w.e = &e;
  const auto& axis = e.props.at("axis_xy");
  w.a = XY(axis.at(0));
  w.b = XY(axis.at(1));
  w.length = (w.b - w.a).norm();
  w.u = w.length > 0 ? V2((w.b - w.a) / w.length) : V2(1, 0);
  w.n = V2(-w.u.y(), w.u.x());
  w.thickness = e.props.value("thickness", 0.1);
  const auto& nf = e.props.at("normal");
  Eigen::Vector3d nw = frame.rotation * Eigen::Vector3d(nf.at(0), nf.at(1), nf.at(2));
  w.room_side = V2(nw.x(), nw.y()).dot(w.n) >= 0 ? 1.0 : -1.0;
  return w;
}

struct StoreyRange {
  double lo = 0, hi = 0, cut = 0;
};

StoreyRange RangeOf(const PlanStorey& s, const std::vector<PlanStorey>& all) {
  StoreyRange r{s.elevation_m - kStoreyBelowM, kInf, s.elevation_m + kCutHeightM};
  for (const PlanStorey& o : all)
    if (o.elevation_m > s.elevation_m) r.hi = std::min(r.hi, o.elevation_m - kStoreyBelowM);
  return r;
}

bool WallInStorey(const Element& e, const PlanStorey& s, const StoreyRange& r) {
  if (e.storey == s.index) return true;
  // A wall through several storeys is cut in each.
  return e.props.value("bottom_z", 0.0) <= r.cut && e.props.value("top_z", 0.0) >= r.cut;
}

// Builds the storey's walls and the openings they host.
void Collect(const std::vector<Element>& elements, const PlanStorey& s, const StoreyRange& r,
             const Frame& frame, std::vector<PlanWall>* walls, std::vector<PlanOpening>* openings) {
  for (const Element& e : elements)
    if (e.cls == "wall" && WallInStorey(e, s, r)) walls->push_back(MakeWall(e, frame));
  for (const Element& e : elements) {
    if (e.cls != "door" && e.cls != "window") continue;
    const auto& c = e.props.at("center_working");
    const double bottom_z = c.at(2).get<double>() - 0.5 * e.props.value("height", 0.0);
    if (bottom_z < r.lo || bottom_z >= r.hi) continue;
    for (const PlanWall& w : *walls) {
      if (w.e->id != e.host) continue;
      const double s_mid = (XY(c) - w.a).dot(w.u), half = 0.5 * e.props.value("width", 0.0);
      PlanOpening o{&e, &w, std::max(0.0, s_mid - half), std::min(w.length, s_mid + half)};
      if (o.s1 > o.s0) openings->push_back(o);
    }
  }
}

std::string Rect(const PlanWall& w, double s0, double s1) {
  const V2 h = w.n * (0.5 * w.thickness);
  const V2 p0 = w.a + w.u * s0, p1 = w.a + w.u * s1;
  return "M" + SvgPoint(p0 - h) + "L" + SvgPoint(p1 - h) + "L" + SvgPoint(p1 + h) + "L" +
         SvgPoint(p0 + h) + "Z";
}

// One path per wall: the solid pieces between its openings.
void DrawWall(const PlanWall& w, const std::vector<PlanOpening>& openings, std::ostream& os) {
  std::vector<std::pair<double, double>> cuts;
  for (const PlanOpening& o : openings)
    if (o.wall == &w) cuts.emplace_back(o.s0, o.s1);
  std::sort(cuts.begin(), cuts.end());
  std::string d;
  double s = 0;
  for (const auto& [c0, c1] : cuts) {
    if (c0 > s) d += Rect(w, s, c0);
    s = std::max(s, c1);
  }
  if (w.length > s) d += Rect(w, s, w.length);
  os << "<path class=\"wall\" data-id=\"" << EscapeXml(w.e->id) << "\" d=\"" << d
     << "\" fill=\"#3a3a3a\" stroke=\"#3a3a3a\" stroke-width=\"0.01\"><title>" << EscapeXml(w.e->id)
     << "</title></path>\n";
}

std::string Line(const V2& p, const V2& q, const char* stroke, double width) {
  return "<line x1=\"" + Num(p.x()) + "\" y1=\"" + Num(-p.y()) + "\" x2=\"" + Num(q.x()) +
         "\" y2=\"" + Num(-q.y()) + "\" stroke=\"" + stroke + "\" stroke-width=\"" + Num(width) +
         "\"/>";
}

std::string Text(const V2& p, double size, const std::string& text, const char* extra = "",
                 const char* anchor = "middle") {
  return "<text x=\"" + Num(p.x()) + "\" y=\"" + Num(-p.y()) + "\" font-size=\"" + Num(size) +
         "\" font-family=\"sans-serif\" text-anchor=\"" + anchor + "\"" + extra + ">" +
         EscapeXml(text) + "</text>";
}

std::string WidthLabel(const PlanOpening& o) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", o.e->props.value("width", 0.0));
  return buf;
}

// Door: the leaf standing open at 90 degrees from the hinge jamb on the room
// side and the arc its edge sweeps (the swing itself is not observed).
void DrawDoor(const PlanOpening& o, std::ostream& os) {
  const PlanWall& w = *o.wall;
  const V2 side = w.n * w.room_side;
  const V2 hinge = w.a + w.u * o.s0 + side * (0.5 * w.thickness);
  const V2 jamb = w.a + w.u * o.s1 + side * (0.5 * w.thickness);
  const double r = o.s1 - o.s0;
  const V2 tip = hinge + side * r;
  // SVG's sweep flag 1 turns towards +angle in its y-down coordinates.
  const V2 v1(tip.x() - hinge.x(), hinge.y() - tip.y()),
      v2(jamb.x() - hinge.x(), hinge.y() - jamb.y());
  const int sweep = v1.x() * v2.y() - v1.y() * v2.x() > 0 ? 1 : 0;
  const V2 label = w.a + w.u * (0.5 * (o.s0 + o.s1)) - side * (0.5 * w.thickness + 0.22);
  os << "<g class=\"door\" data-id=\"" << EscapeXml(o.e->id) << "\"><title>" << EscapeXml(o.e->id)
     << "</title>" << Line(hinge, tip, "#b22222", 0.03) << "<path d=\"M" << SvgPoint(tip) << "A"
     << Num(r) << " " << Num(r) << " 0 0 " << sweep << " " << SvgPoint(jamb)
     << "\" fill=\"none\" stroke=\"#b22222\" stroke-width=\"0.012\" stroke-dasharray=\"0.05 "
        "0.03\"/>"
     << Text(label, 0.16, WidthLabel(o), " fill=\"#b22222\" class=\"width\"") << "</g>\n";
}

// Window: the wall outline across the gap and the glazing as a double line.
void DrawWindow(const PlanOpening& o, std::ostream& os) {
  const PlanWall& w = *o.wall;
  const V2 p0 = w.a + w.u * o.s0, p1 = w.a + w.u * o.s1;
  const V2 g = w.n * (w.thickness / 6.0);
  const V2 label =
      w.a + w.u * (0.5 * (o.s0 + o.s1)) - w.n * w.room_side * (0.5 * w.thickness + 0.22);
  os << "<g class=\"window\" data-id=\"" << EscapeXml(o.e->id) << "\"><title>" << EscapeXml(o.e->id)
     << "</title><path d=\"" << Rect(w, o.s0, o.s1)
     << "\" fill=\"#ffffff\" stroke=\"#1f5fa8\" stroke-width=\"0.012\"/>"
     << Line(p0 + g, p1 + g, "#1f5fa8", 0.02) << Line(p0 - g, p1 - g, "#1f5fa8", 0.02)
     << Text(label, 0.16, WidthLabel(o), " fill=\"#1f5fa8\" class=\"width\"") << "</g>\n";
}

V2 Centroid(const std::vector<V2>& poly) {
  double a = 0;
  V2 c(0, 0);
  for (size_t i = 0; i < poly.size(); ++i) {
    const V2& p = poly[i];
    const V2& q = poly[(i + 1) % poly.size()];
    const double k = p.x() * q.y() - q.x() * p.y();
    a += k;
    c += (p + q) * k;
  }
  if (std::abs(a) < 1e-12) return poly.empty() ? V2(0, 0) : poly[0];
  return c / (3.0 * a);
}

void DrawRoom(const Element& e, int k, std::ostream& os) {
  static const char* kFills[] = {"#f6e7c8", "#dcebd5", "#d8e4f2", "#f2dcdc", "#e8ddf0", "#e0efef"};
  std::vector<V2> poly;
  for (const auto& p : e.props.at("polygon")) poly.push_back(XY(p));
  if (poly.size() < 3) return;
  std::string d;
  for (size_t i = 0; i < poly.size(); ++i) d += (i ? "L" : "M") + SvgPoint(poly[i]);
  char area[48], height[48];
  std::snprintf(area, sizeof area, "%.2f m\xc2\xb2", e.props.value("area", 0.0));
  std::snprintf(height, sizeof height, "h %.2f m", e.props.value("height", 0.0));
  const V2 c = Centroid(poly);
  const std::string name = e.props.value("name", e.id);
  os << "<g class=\"room\" data-id=\"" << EscapeXml(e.id) << "\"><path d=\"" << d << "Z\" fill=\""
     << kFills[k % 6] << "\" fill-opacity=\"0.7\" stroke=\"none\"/>"
     << Text(c + V2(0, 0.22), 0.24, name, " font-weight=\"bold\" class=\"room-name\"")
     << Text(c, 0.2, area, " class=\"room-area\"") << Text(c - V2(0, 0.24), 0.18, height)
     << "</g>\n";
}

// Faint labelled points of the storey, one path of dots per class.
void DrawPoints(const std::vector<PlanPoint>& points, const StoreyRange& r, size_t max_points,
                std::ostream& os) {
  static const char* kColors[kNumPointClasses] = {"#999999", "#c8a060", "#e0a040",
                                                  "#4060c0", "#d02020", "#20a0d0"};
  size_t in_storey = 0;
  for (const PlanPoint& p : points) in_storey += p.z >= r.lo && p.z < r.hi;
  const size_t step =
      std::max<size_t>(1, (in_storey + max_points - 1) / std::max<size_t>(1, max_points));
  std::vector<std::string> paths(kNumPointClasses);
  size_t seen = 0;
  for (const PlanPoint& p : points) {
    if (p.z < r.lo || p.z >= r.hi) continue;
    if (seen++ % step != 0) continue;
    const int c = p.cls >= 0 && p.cls < kNumPointClasses ? p.cls : 0;
    paths[c] += "M" + SvgPoint(V2(p.x, p.y)) + "h0.001";
  }
  os << "<g class=\"points\" opacity=\"0.35\">\n";
  for (int c = 0; c < kNumPointClasses; ++c)
    if (!paths[c].empty())
      os << "<path class=\"pts-" << PointClassName(static_cast<PointClass>(c)) << "\" d=\""
         << paths[c] << "\" stroke=\"" << kColors[c]
         << "\" stroke-width=\"0.03\" stroke-linecap=\"round\" fill=\"none\"/>\n";
  os << "</g>\n";
}

// The drawing's extent: wall solids and room outlines, with a margin.
formats::internal::Bounds PlanBounds(const std::vector<PlanWall>& walls,
                                     const std::vector<const Element*>& rooms) {
  formats::internal::Bounds box;
  for (const PlanWall& w : walls)
    for (const V2& p : {w.a, w.b}) {
      box.Add(p + w.n * w.thickness);
      box.Add(p - w.n * w.thickness);
    }
  for (const Element* r : rooms)
    for (const auto& p : r->props.at("polygon")) box.Add(XY(p));
  if (box.empty()) box.Add(V2(0, 0)), box.Add(V2(1, 1));
  box.Grow(kMarginM);
  return box;
}

}  // namespace

std::vector<PlanStorey> PlanStoreys(const std::vector<Element>& elements) {
  std::vector<PlanStorey> out;
  auto lowest = [&](int s, double z) {
    for (PlanStorey& p : out)
      if (p.index == s) {
        p.elevation_m = std::min(p.elevation_m, z);
        return;
      }
    out.push_back({s, z});
  };
  for (const Element& e : elements)
    if (e.cls == "room") lowest(e.storey, e.props.value("floor_z", 0.0));
  for (const Element& e : elements) {
    if (e.cls != "wall") continue;
    bool known = false;
    for (const PlanStorey& p : out) known |= p.index == e.storey;
    if (!known) lowest(e.storey, e.props.value("bottom_z", 0.0));
  }
  std::sort(out.begin(), out.end(),
            [](const PlanStorey& a, const PlanStorey& b) { return a.index < b.index; });
  return out;
}

std::string FloorPlanSvg(const std::vector<Element>& elements, const PlanStorey& storey,
                         const std::vector<PlanStorey>& storeys, const Frame& frame,
                         const std::vector<PlanPoint>& points, const PlanOptions& options) {
  const StoreyRange range = RangeOf(storey, storeys);
  std::vector<PlanWall> walls;
  std::vector<PlanOpening> openings;
  walls.reserve(elements.size());
  Collect(elements, storey, range, frame, &walls, &openings);
  std::vector<const Element*> rooms;
  for (const Element& e : elements)
    if (e.cls == "room" && e.storey == storey.index) rooms.push_back(&e);

  const formats::internal::Bounds box = PlanBounds(walls, rooms);
  const double x0 = box.lo.x(), x1 = box.hi.x(), y0 = box.lo.y() - kFootBandM,
               y1 = box.hi.y() + kTitleBandM;
  std::ostringstream os;
  formats::internal::SvgHeader(x0, y0, x1, y1, os);
  os << "<rect x=\"" << Num(x0) << "\" y=\"" << Num(-y1) << "\" width=\"" << Num(x1 - x0)
     << "\" height=\"" << Num(y1 - y0) << "\" fill=\"#ffffff\"/>\n";
  if (!points.empty()) DrawPoints(points, range, options.max_points, os);
  for (size_t k = 0; k < rooms.size(); ++k) DrawRoom(*rooms[k], static_cast<int>(k), os);
  for (const PlanWall& w : walls) DrawWall(w, openings, os);
  for (const PlanOpening& o : openings) (o.e->cls == "door" ? DrawDoor : DrawWindow)(o, os);
  char title[96];
  std::snprintf(title, sizeof title, "Storey %d \xc2\xb7 elevation %+.2f m \xc2\xb7 1:50",
                storey.index, std::abs(storey.elevation_m) < 5e-3 ? 0.0 : storey.elevation_m);
  os << Text(V2(x0 + 0.3, y1 - 0.55), 0.3, title, " class=\"title\"", "start") << "\n";
  formats::internal::ScaleBar(V2(x0 + 0.3, y0 + 0.45), x1 - x0, os);
  formats::internal::FrameAxes(V2(x1 - 1.4, y0 + 0.45), frame, os);
  os << "</svg>\n";
  return os.str();
}

}  // namespace scan2bim
