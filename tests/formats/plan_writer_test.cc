// The SVG plan and HTML report writers on hand-made element lists.
#include <gtest/gtest.h>

#include <regex>

#include "scan2bim/formats/read_cloud.h"
#include "scan2bim/formats/write_las.h"
#include "scan2bim/formats/write_plan.h"
#include "test_util.h"
#include "xml_check.h"

namespace scan2bim {
namespace {

using nlohmann::json;

Element Wall(const std::string& id, double x0, double y0, double x1, double y1, double bottom,
             double top, int storey) {
  Element e;
  e.id = id;
  e.cls = "wall";
  e.storey = storey;
  e.props = {{"axis_xy", {{x0, y0}, {x1, y1}}},
             {"thickness", 0.2},
             {"normal", {0, 1, 0}},
             {"bottom_z", bottom},
             {"top_z", top},
             {"height", top - bottom}};
  return e;
}

Element Opening(const std::string& id, const std::string& cls, double x, double z, double width,
                double height) {
  Element e;
  e.id = id;
  e.cls = cls;
  e.host = "wall_000";
  e.props = {{"center_working", {x, 0.0, z}}, {"width", width}, {"height", height}};
  return e;
}

Element Room(const std::string& id, double floor_z, int storey) {
  Element e;
  e.id = id;
  e.cls = "room";
  e.storey = storey;
  e.props = {{"name", id},
             {"polygon", {{0, 0}, {5, 0}, {5, 4}, {0, 4}}},
             {"floor_z", floor_z},
             {"area", 20.0},
             {"height", 2.5}};
  return e;
}

size_t Count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

TEST(formats_plan, WallCutByItsOpeningsDoorWithArcWindowDoubleLine) {
  std::vector<Element> el = {
      Wall("wall_000", 0, 0, 5, 0, 0, 2.5, 0), Opening("door_000", "door", 1.0, 1.0, 0.9, 2.0),
      Opening("window_000", "window", 3.5, 1.5, 1.2, 1.2), Room("room_000", 0, 0)};
  const std::vector<PlanStorey> storeys = PlanStoreys(el);
  ASSERT_EQ(storeys.size(), 1u);
  const std::string svg = FloorPlanSvg(el, storeys[0], storeys, Frame(), {});
  EXPECT_EQ(testing::XmlProblem(svg), "");
  // Three solid pieces: 0-0.55, 1.45-2.9, 4.1-5.
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(svg, m, std::regex("class=\"wall\" data-id=\"wall_000\" d=\"([^\"]*)\"")));
  EXPECT_EQ(Count(m[1], "M"), 3u);
  EXPECT_NE(m[1].str().find("M0,0.1L0.55,0.1"), std::string::npos) << m[1];
  EXPECT_EQ(Count(svg, "<g class=\"door\""), 1u);
  EXPECT_EQ(Count(svg, "<g class=\"window\""), 1u);
  // The leaf stands 0.9 m into the room side (+y: plan y is flipped in SVG).
  EXPECT_NE(svg.find("x1=\"0.55\" y1=\"-0.1\" x2=\"0.55\" y2=\"-1\""), std::string::npos);
  EXPECT_NE(svg.find("A0.9 0.9 0 0 1 1.45,-0.1"), std::string::npos);
  EXPECT_NE(svg.find(">0.90<"), std::string::npos);  // door width label
  EXPECT_NE(svg.find(">1.20<"), std::string::npos);  // window width label
  EXPECT_NE(svg.find(">20.00 m\xc2\xb2<"), std::string::npos);
  EXPECT_NE(svg.find("viewBox=\"-0.8 -5.7 6.6 7.8\""), std::string::npos);
}

TEST(formats_plan, WallThroughTwoStoreysIsCutInBothOpeningsInTheirOwn) {
  std::vector<Element> el = {Wall("wall_000", 0, 0, 5, 0, 0, 5.6, 0), Room("room_000", 0, 0),
                             Room("room_001", 2.8, 1),
                             Opening("window_000", "window", 2.0, 4.3, 1.0, 1.0)};
  const std::vector<PlanStorey> storeys = PlanStoreys(el);
  ASSERT_EQ(storeys.size(), 2u);
  EXPECT_DOUBLE_EQ(storeys[1].elevation_m, 2.8);
  const std::string lower = FloorPlanSvg(el, storeys[0], storeys, Frame(), {});
  const std::string upper = FloorPlanSvg(el, storeys[1], storeys, Frame(), {});
  EXPECT_EQ(Count(lower, "class=\"wall\""), 1u);
  EXPECT_EQ(Count(upper, "class=\"wall\""), 1u);
  EXPECT_EQ(Count(lower, "class=\"window\""), 0u);
  EXPECT_EQ(Count(upper, "class=\"window\""), 1u);
  EXPECT_NE(upper.find("elevation +2.80 m"), std::string::npos);
  EXPECT_EQ(Count(upper, "data-id=\"room_000\""), 0u);
}

TEST(formats_plan, PlanPointsSubsampledPerStorey) {
  std::vector<Element> el = {Wall("wall_000", 0, 0, 5, 0, 0, 2.5, 0)};
  std::vector<PlanPoint> pts;
  for (int i = 0; i < 1000; ++i) pts.push_back({0.005f * i, 1.0f, i < 500 ? 1.0f : 9.0f, 3});
  PlanOptions o;
  o.max_points = 100;
  const std::vector<PlanStorey> storeys = PlanStoreys(el);
  const std::string svg = FloorPlanSvg(el, storeys[0], storeys, Frame(), pts, o);
  EXPECT_EQ(testing::XmlProblem(svg), "");
  EXPECT_EQ(Count(svg, "h0.001"), 100u);  // the 500 of this storey, every fifth
  EXPECT_NE(svg.find("class=\"pts-wall\""), std::string::npos);
}

TEST(formats_plan, HtmlEscapesEveryText) {
  json report = {
      {"input",
       {{"path", "/scans/<b>&\"x\".ply"}, {"warnings", {"<script>alert('x')</script> & more"}}}},
      {"elements",
       {{{"id", "wall_000"}, {"class", "wall"}, {"length", 4.0}, {"planes", {0}}},
        {{"id", "door_<1>"}, {"class", "door"}, {"host", "wall_000"}}}},
      {"room_graph", {{{"a", "room_000"}, {"b", "room_001"}, {"door", nullptr}}}},
      {"point_counts", {{"wall", 10}, {"other", 30}}},
      {"planes", {{{"rms_m", 0.004}, {"voxels", 12}}}},
      {"options", {{"output", {{"formats", "svg,html"}}}}},
      {"timings_s", {{"read", 0.5}, {"total", 1.5}}}};
  const std::string svg =
      "<?xml version=\"1.0\"?>\n<svg viewBox=\"0 0 1 1\"><text>a &amp; b</text></svg>\n";
  const std::string html = ReportHtml(report, {{"Storey <0>", svg}});
  EXPECT_EQ(testing::XmlProblem(html, true), "");
  EXPECT_EQ(html.find("<script>alert"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt; &amp; more"),
            std::string::npos);
  EXPECT_NE(html.find("/scans/&lt;b&gt;&amp;&quot;x&quot;.ply"), std::string::npos);
  EXPECT_NE(html.find("<td>door_&lt;1&gt;</td>"), std::string::npos);
  EXPECT_NE(html.find("<h3>Storey &lt;0&gt;</h3>"), std::string::npos);
  EXPECT_EQ(html.find("<?xml"), std::string::npos);  // the prolog is not inlined
  EXPECT_NE(html.find("open passage"), std::string::npos);
  EXPECT_NE(html.find("75.0 %"), std::string::npos);  // other: 30 of 40 points
  EXPECT_NE(html.find("rms 0.4 cm"), std::string::npos);
}

TEST(formats_las, LabelsLasRoundTripsThroughTheReader) {
  const std::string path = testing::TempDir("las_labels") + "/labels.las";
  std::vector<Eigen::Vector3d> pts = {{512010.5, 5400020.25, 315.0},
                                      {512000.123, 5400000.456, 312.789}};
  std::vector<int32_t> cls = {0, 3}, room = {-1, 7}, element = {12, -1};
  WriteLabelsLas(path, pts, cls, {{"room", &room}, {"element", &element}});
  PointCloud c = ReadPointCloud(path);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.format, "las");
  EXPECT_EQ(c.int_fields.at("classification"), (std::vector<int32_t>{1, 66}));
  EXPECT_EQ(c.int_fields.at("room"), room);
  EXPECT_EQ(c.int_fields.at("element"), element);
  for (size_t i = 0; i < 2; ++i)
    EXPECT_LT(((c.points[i].cast<double>() + c.offset) - pts[i]).cwiseAbs().maxCoeff(), 2e-4);
  for (int k = 0; k <= 6; ++k) EXPECT_EQ(LasClassCode(k), k == 0 || k == 6 ? 1 : 63 + k);
}

}  // namespace
}  // namespace scan2bim
