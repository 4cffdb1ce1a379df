// The human-readable and interchange outputs of convert on the simulated
// apartment: floorplan_<storey>.svg, report.html, labels.las against
// labels.ply, and (when installed) headless Chromium and CloudCompare.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include "scan2bim/core/mesh.h"
#include "scan2bim/formats/read_cloud.h"
#include "scan2bim/formats/write_las.h"
#include "scan2bim/formats/write_ply.h"
#include "scan2bim/pipeline/convert.h"
#include "scan2bim/sim/scene.h"
#include "scan2bim/sim/simulate.h"
#include "test_util.h"
#include "xml_check.h"

namespace scan2bim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Runs a shell command; returns its exit status and stdout + stderr.
int RunShell(const std::string& cmd, std::string* out) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  for (size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) out->append(buf, n);
  return pclose(p);
}

bool OnPath(const std::string& tool) {
  std::string out;
  return RunShell("command -v " + tool + " >/dev/null", &out) == 0;
}

bool Inside(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    if ((poly[i].y() > p.y()) != (poly[j].y() > p.y()) &&
        p.x() < (poly[j].x() - poly[i].x()) * (p.y() - poly[i].y()) / (poly[j].y() - poly[i].y()) +
                    poly[i].x())
      in = !in;
  return in;
}

// The apartment (TLS 0.6 degrees) converted once per build of this test:
// ctest runs every test in its own process, and they all read one result
// directory named by the executable's time, published by an atomic rename.
std::string SharedConversion(const sim::Scene& scene) {
  const auto built = fs::last_write_time("/proc/self/exe").time_since_epoch().count();
  const fs::path dir =
      fs::temp_directory_path() / ("scan2bim_plan_outputs_" + std::to_string(built));
  if (fs::exists(dir / "out" / "report.json")) return dir.string();
  const std::string tmp = testing::TempDir("plan_outputs");
  sim::SimulateOptions so;
  so.tls_step_deg = 0.6;
  WritePointCloudPly(tmp + "/scan.ply", sim::Simulate(scene, so).cloud);
  ConvertOptions o;
  o.output.plan_points = true;
  ConvertFile(tmp + "/scan.ply", tmp + "/out", o);
  std::error_code ec;
  fs::rename(tmp, dir, ec);  // fails when another test process published first
  if (ec) fs::remove_all(tmp);
  // Earlier builds' conversions (170 MB each) are stale: drop those over an
  // hour old (a younger one may be another checkout's suite, still reading).
  const auto stale = fs::file_time_type::clock::now() - std::chrono::hours(1);
  for (const auto& e : fs::directory_iterator(fs::temp_directory_path(), ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("scan2bim_plan_outputs_", 0) == 0 && e.path() != dir &&
        fs::last_write_time(e.path(), ec) < stale)
      fs::remove_all(e.path(), ec);
  }
  return dir.string();
}

class PlanOutputs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new sim::Scene(
        sim::LoadScene(std::string(SCAN2BIM_SOURCE_DIR) + "/samples/apartment.json"));
    dir_ = new std::string(SharedConversion(*scene_));
    report_ = new json(json::parse(ReadText(*dir_ + "/out/report.json")));
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete scene_;
    delete report_;
  }
  static std::string Out(const std::string& name) { return *dir_ + "/out/" + name; }
  static std::vector<json> Elements(const std::string& cls) {
    std::vector<json> out;
    for (const json& e : (*report_)["elements"])
      if (e["class"] == cls) out.push_back(e);
    return out;
  }
  // data-id values of the SVG elements with class="cls".
  static std::multiset<std::string> DataIds(const std::string& svg, const std::string& cls) {
    std::multiset<std::string> ids;
    const std::regex re("class=\"" + cls + "\" data-id=\"([^\"]+)\"");
    for (std::sregex_iterator it(svg.begin(), svg.end(), re), end; it != end; ++it)
      ids.insert((*it)[1]);
    return ids;
  }
  static std::multiset<std::string> Ids(const std::vector<json>& elements) {
    std::multiset<std::string> ids;
    for (const json& e : elements) ids.insert(e["id"].get<std::string>());
    return ids;
  }

  static std::string* dir_;
  static sim::Scene* scene_;
  static json* report_;
};
std::string* PlanOutputs::dir_ = nullptr;
sim::Scene* PlanOutputs::scene_ = nullptr;
json* PlanOutputs::report_ = nullptr;

TEST_F(PlanOutputs, SvgHasOneSymbolPerWallDoorAndWindow) {
  ASSERT_TRUE(fs::exists(Out("floorplan_0.svg")));
  EXPECT_FALSE(fs::exists(Out("floorplan_1.svg")));  // one storey
  const std::string svg = ReadText(Out("floorplan_0.svg"));
  EXPECT_EQ(testing::XmlProblem(svg), "");
  EXPECT_NE(svg.find("viewBox=\""), std::string::npos);
  EXPECT_EQ(DataIds(svg, "wall"), Ids(Elements("wall")));
  EXPECT_EQ(DataIds(svg, "door"), Ids(Elements("door")));
  EXPECT_EQ(DataIds(svg, "window"), Ids(Elements("window")));
  EXPECT_EQ(Elements("door").size(), 5u);
  EXPECT_EQ(Elements("window").size(), 7u);
  // Every door has a leaf and a swing arc, every window its double line.
  const std::regex door(
      "<g class=\"door\"[^>]*>(<title>[^<]*</title>)?<line [^>]*/><path d=\"M[^\"]*A");
  EXPECT_EQ(std::distance(std::sregex_iterator(svg.begin(), svg.end(), door), {}), 5);
  EXPECT_NE(svg.find("class=\"scale-bar\""), std::string::npos);
  EXPECT_NE(svg.find("class=\"axes\""), std::string::npos);
  EXPECT_NE(svg.find("elevation +0.00 m"), std::string::npos);
  EXPECT_NE(svg.find("class=\"points\""), std::string::npos);  // --plan-points
  EXPECT_EQ(svg.find("<image"), std::string::npos);            // no raster
}

TEST_F(PlanOutputs, SvgRoomLabelsCarryTheRoomAreas) {
  const std::string svg = ReadText(Out("floorplan_0.svg"));
  const std::vector<json> rooms = Elements("room");
  ASSERT_EQ(rooms.size(), scene_->rooms.size());
  std::set<std::string> truth_matched;
  for (const json& r : rooms) {
    // The room's group holds its name and area label.
    const std::string id = r["id"];
    const size_t at = svg.find("class=\"room\" data-id=\"" + id + "\"");
    ASSERT_NE(at, std::string::npos) << id;
    const std::string group = svg.substr(at, svg.find("</g>", at) - at);
    char area[32];
    std::snprintf(area, sizeof area, "%.2f m\xc2\xb2", r["area"].get<double>());
    EXPECT_NE(group.find(std::string(">") + area + "<"), std::string::npos) << id << " " << area;
    EXPECT_NE(group.find(">h 2.60 m<"), std::string::npos) << id;
    // Against the scene: the truth room holding this room's centroid.
    std::vector<Eigen::Vector2d> poly;
    for (const json& p : r["polygon"]) poly.emplace_back(p[0].get<double>(), p[1].get<double>());
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (const auto& p : poly) c += p / static_cast<double>(poly.size());
    for (const sim::SceneRoom& t : scene_->rooms) {
      if (!Inside(t.polygon, c)) continue;
      truth_matched.insert(t.name);
      // Clutter against a wall can cut a corner off a room (living: 13.8 of 15 m2).
      EXPECT_NEAR(r["area"].get<double>(), std::abs(PolygonArea(t.polygon)),
                  0.1 * std::abs(PolygonArea(t.polygon)))
          << id << " in " << t.name;
    }
  }
  EXPECT_EQ(truth_matched.size(), scene_->rooms.size());
}

TEST_F(PlanOutputs, HtmlIsSelfContainedAndListsEveryElement) {
  const std::string html = ReadText(Out("report.html"));
  ASSERT_FALSE(html.empty());
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_EQ(testing::XmlProblem(html, /*html=*/true), "");
  for (const json& e : (*report_)["elements"])
    EXPECT_NE(html.find("<td>" + e["id"].get<std::string>() + "</td>"), std::string::npos)
        << e["id"];
  for (const json& link : (*report_)["room_graph"])
    EXPECT_NE(html.find("<td>" + link["a"].get<std::string>() + "</td><td>" +
                        link["b"].get<std::string>() + "</td>"),
              std::string::npos);
  // No network: no external source, link, stylesheet or font.
  const std::regex external(
      R"((src|href)\s*=\s*["']?\s*(https?:)?//|url\(\s*["']?(https?:)?//|@import)",
      std::regex::icase);
  EXPECT_FALSE(std::regex_search(html, external));
  EXPECT_NE(html.find("<svg"), std::string::npos);  // the plan inlined
  EXPECT_NE(html.find("<script>"), std::string::npos);
}

TEST_F(PlanOutputs, HtmlOpensInHeadlessChromiumWithoutConsoleMessages) {
  if (!OnPath("chromium")) GTEST_SKIP() << "chromium is not installed";
  std::string out;
  const int rc = RunShell(
      "timeout 120 chromium --headless --no-sandbox --disable-gpu "
      "--enable-logging=stderr --dump-dom 'file://" +
          fs::absolute(Out("report.html")).string() + "'",
      &out);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("element-table"), std::string::npos);  // the DOM was dumped
  EXPECT_EQ(out.find(":CONSOLE"), std::string::npos) << out;
}

TEST_F(PlanOutputs, LasReadsBackWithTheLabelsOfThePly) {
  const PointCloud ply = ReadPointCloud(Out("labels.ply"));
  const PointCloud las = ReadPointCloud(Out("labels.las"));
  ASSERT_EQ(las.size(), ply.size());
  const auto& cls = ply.int_fields.at("class");
  const auto& code = las.int_fields.at("classification");
  EXPECT_EQ(las.int_fields.at("room"), ply.int_fields.at("room"));
  EXPECT_EQ(las.int_fields.at("element"), ply.int_fields.at("element"));
  size_t mismatched = 0, far = 0;
  std::vector<size_t> per_code(256, 0);
  for (size_t i = 0; i < ply.size(); ++i) {
    mismatched += code[i] != LasClassCode(cls[i]);
    ++per_code[code[i]];
    const Eigen::Vector3d a = ply.points[i].cast<double>() + ply.offset;
    const Eigen::Vector3d b = las.points[i].cast<double>() + las.offset;
    far += (a - b).cwiseAbs().maxCoeff() > 1e-4;
  }
  EXPECT_EQ(mismatched, 0u);
  EXPECT_EQ(far, 0u);
  // The documented codes: 1 other, 64 floor, 65 ceiling, 66 wall, 67 door, 68 window.
  const json& counts = (*report_)["point_counts"];
  EXPECT_EQ(per_code[1], counts["other"].get<size_t>());
  EXPECT_EQ(per_code[64], counts["floor"].get<size_t>());
  EXPECT_EQ(per_code[65], counts["ceiling"].get<size_t>());
  EXPECT_EQ(per_code[66], counts["wall"].get<size_t>());
  EXPECT_EQ(per_code[67], counts["door"].get<size_t>());
  EXPECT_EQ(per_code[68], counts["window"].get<size_t>());
}

TEST_F(PlanOutputs, LabelsPlyNamesItsFieldsForCloudCompare) {
  const std::string head = ReadText(Out("labels.ply")).substr(0, 400);
  EXPECT_NE(head.find("property int scalar_class\nproperty int scalar_room\n"
                      "property int scalar_element\nend_header\n"),
            std::string::npos)
      << head;
}

// CloudCompare (Debian 2.11) loads labels.ply with class, room and element as
// scalar fields. Its Debian build has no LAS plugin, so labels.las is not tried.
TEST_F(PlanOutputs, CloudCompareExportsTheLabelsAsScalarFields) {
  if (!OnPath("CloudCompare") || !OnPath("xvfb-run"))
    GTEST_SKIP() << "CloudCompare or xvfb-run is not installed";
  const std::string cc = testing::TempDir("plan_outputs_cc");
  fs::copy_file(Out("labels.ply"), cc + "/labels.ply", fs::copy_options::overwrite_existing);
  std::string out;
  const int rc = RunShell("cd '" + cc +
                              "' && timeout 300 xvfb-run -a CloudCompare -SILENT -O labels.ply "
                              "-C_EXPORT_FMT ASC -ADD_HEADER -SAVE_CLOUDS",
                          &out);
  ASSERT_EQ(rc, 0) << out;
  std::string asc;
  for (const auto& f : fs::directory_iterator(cc))
    if (f.path().extension() == ".asc") asc = f.path().string();
  ASSERT_FALSE(asc.empty()) << out;
  std::ifstream in(asc);
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(header, "//X Y Z class room element");
  // The first point's labels are the file's.
  const PointCloud ply = ReadPointCloud(Out("labels.ply"));
  double x, y, z, c, r, e;
  ASSERT_EQ(std::sscanf(first.c_str(), "%lf %lf %lf %lf %lf %lf", &x, &y, &z, &c, &r, &e), 6);
  EXPECT_EQ(static_cast<int>(c), ply.int_fields.at("class")[0]);
  EXPECT_EQ(static_cast<int>(r), ply.int_fields.at("room")[0]);
  EXPECT_EQ(static_cast<int>(e), ply.int_fields.at("element")[0]);
}

}  // namespace
}  // namespace scan2bim
