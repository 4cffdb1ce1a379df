// model.ifc of a converted simulated apartment, read back by an independent
// reader: scripts/check_ifc.mjs with web-ifc. Entity counts equal the
// model's, quantities, layer thicknesses and web-ifc's triangulated volumes
// equal report.json; space boundaries cover each room's floor and ceiling.
// Skipped without node or web-ifc (tools/node, scripts/install-deps.sh; or
// WEB_IFC_DIR).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "scan2bim/pipeline/convert.h"
#include "scan2bim/sim/scene.h"
#include "scan2bim/sim/simulate.h"
#include "test_util.h"

namespace scan2bim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string WebIfcDir() {
  const char* env = std::getenv("WEB_IFC_DIR");
  std::string d = env ? env : std::string(SCAN2BIM_SOURCE_DIR) + "/tools/node/node_modules/web-ifc";
  return fs::exists(d + "/web-ifc-api-node.js") ? d : std::string();
}

json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

// The web-ifc directory, or "" with *why when node or web-ifc is missing.
std::string WebIfcOrWhy(std::string* why) {
  if (std::system("node --version > /dev/null 2>&1") != 0) return *why = "node not installed", "";
  const std::string d = WebIfcDir();
  if (d.empty()) *why = "web-ifc not installed (scripts/install-deps.sh)";
  return d;
}

// Scans a scene (TLS, 0.4 degrees) and writes model.ifc and report.json of
// its conversion into dir.
void ConvertScene(const std::string& scene, const std::string& dir) {
  sim::SimulateOptions so;
  so.tls_step_deg = 0.4;
  PointCloud cloud = sim::Simulate(sim::LoadScene(scene), so).cloud;
  ConvertOptions options;
  options.output.formats = "ifc,json";
  ConvertResult r = Convert(cloud, options);
  r.input_checksum = "fnv1a64:" + scene;
  WriteOutputs(dir, cloud, r, options);
}

const std::string kApartment = std::string(SCAN2BIM_SOURCE_DIR) + "/samples/apartment.json";

TEST(pipeline_ifc_export, ApartmentIfcLoadsInWebIfcWithTheReportsCountsAndSizes) {
  std::string why;
  const std::string web_ifc = WebIfcOrWhy(&why);
  if (web_ifc.empty()) GTEST_SKIP() << why;
  const std::string dir = testing::TempDir("ifc_export");
  ConvertScene(kApartment, dir);
  const std::string cmd = "WEB_IFC_DIR=" + web_ifc + " node " + SCAN2BIM_SOURCE_DIR +
                          "/scripts/check_ifc.mjs " + dir + "/model.ifc > " + dir +
                          "/check.json 2> " + dir + "/check.log";
  const int rc = std::system(cmd.c_str());
  const json check = ReadJson(dir + "/check.json");
  EXPECT_EQ(rc, 0) << check["errors"].dump(1);
  EXPECT_TRUE(check["errors"].empty()) << check["errors"].dump(1);

  const json report = ReadJson(dir + "/report.json");
  std::map<std::string, const json*> by_id;
  int storeys = 1;
  for (const json& e : report["elements"]) {
    by_id[e["id"].get<std::string>()] = &e;
    storeys = std::max(storeys, e["storey"].get<int>() + 1);
  }
  const json& counts = report["element_counts"];
  auto count = [&](const char* cls) { return counts.value(cls, 0); };
  const json& c = check["counts"];
  EXPECT_EQ(c["IFCWALL"], count("wall"));
  EXPECT_EQ(c["IFCDOOR"], count("door"));
  EXPECT_EQ(c["IFCWINDOW"], count("window"));
  EXPECT_EQ(c["IFCSPACE"], count("room"));
  EXPECT_EQ(c["IFCSLAB"], count("floor"));
  EXPECT_EQ(c["IFCCOVERING"], count("ceiling"));
  EXPECT_EQ(c["IFCOPENINGELEMENT"], count("door") + count("window"));
  EXPECT_EQ(c["IFCBUILDINGSTOREY"], storeys);
  EXPECT_GE(count("wall"), 10);  // the apartment: a real model, not an empty one
  EXPECT_GE(count("door"), 3);
  EXPECT_GE(count("room"), 4);

  // Every product: its quantities are the report's dimensions (1 mm), and
  // web-ifc's triangulated volume is the report's within 1 %.
  const double kMm = 1e-3;
  int walls_joined = 0;
  for (const json& el : check["elements"]) {
    const std::string name = el["name"], type = el["type"];
    ASSERT_TRUE(by_id.count(name)) << name;
    const json& e = *by_id[name];
    const json& q = el["qto"];
    EXPECT_GT(el["triangles"].get<int>(), 0) << name;
    double expected_volume = -1;
    if (type == "IFCWALL") {
      const double L = e["length"], H = e["height"], T = e["thickness"];
      EXPECT_NEAR(q["Length"].get<double>(), L, kMm) << name;
      EXPECT_NEAR(q["Height"].get<double>(), H, kMm) << name;
      EXPECT_NEAR(q["Width"].get<double>(), T, kMm) << name;
      EXPECT_NEAR(el["layer_thickness"].get<double>(), T, kMm) << name;
      walls_joined += el["joins"].get<int>() > 0;
      expected_volume = (L * H - e["opening_area"].get<double>()) * T;
    } else if (type == "IFCDOOR" || type == "IFCWINDOW") {
      EXPECT_NEAR(el["overall_width"].get<double>(), e["width"].get<double>(), kMm) << name;
      EXPECT_NEAR(el["overall_height"].get<double>(), e["height"].get<double>(), kMm) << name;
      EXPECT_NEAR(q["Width"].get<double>(), e["width"].get<double>(), kMm) << name;
      EXPECT_EQ(el["pset"]["State"], e["state"]) << name;
    } else if (type == "IFCSPACE") {
      EXPECT_NEAR(q["GrossFloorArea"].get<double>(), e["area"].get<double>(), kMm) << name;
      EXPECT_NEAR(q["Height"].get<double>(), e["height"].get<double>(), kMm) << name;
      expected_volume = e["volume"];
      // Space boundaries: floor and ceiling faces are the footprint, at
      // least three walls, and every door the report gives the room.
      const json& b = el["boundaries"]["by_class"];
      EXPECT_NEAR(b["IFCSLAB"]["area"].get<double>(), e["area"].get<double>(), kMm) << name;
      EXPECT_NEAR(b["IFCCOVERING"]["area"].get<double>(), e["area"].get<double>(), kMm) << name;
      EXPECT_GE(b["IFCWALL"]["count"].get<int>(), 3) << name;
      const json& bounded_by = el["boundaries"]["elements"];
      for (const json& d : e["doors"])
        EXPECT_NE(std::find(bounded_by.begin(), bounded_by.end(), d), bounded_by.end())
            << name << " " << d;
      std::printf("%s: %.2f m2, boundaries:", name.c_str(), e["area"].get<double>());
      for (const auto& [cls, v] : b.items())
        std::printf(" %s %d (%.2f m2)", cls.c_str(), v["count"].get<int>(),
                    v["area"].get<double>());
      std::printf("\n");
    } else if (type == "IFCSLAB") {
      EXPECT_NEAR(q["GrossArea"].get<double>(), e["area"].get<double>(), kMm) << name;
      expected_volume = e["area"].get<double>() * e["thickness"].get<double>();
    }
    if (expected_volume > 0) {
      EXPECT_NEAR(el["volume"].get<double>(), expected_volume, 0.01 * expected_volume) << name;
    }
  }
  // Every wall of the apartment's closed rooms meets another at an end.
  EXPECT_EQ(walls_joined, count("wall"));
  EXPECT_GE(c["IFCRELSPACEBOUNDARY"].get<int>(), 5 * count("room"));
}

std::vector<json> OfClass(const json& report, const std::string& cls) {
  std::vector<json> out;
  for (const json& e : report["elements"])
    if (e["class"] == cls) out.push_back(e);
  return out;
}

// Where an element is, in the working frame: wall axis midpoint, opening centre.
Eigen::Vector2d At(const json& e) {
  if (e.contains("axis_xy"))
    return 0.5 * (Eigen::Vector2d(e["axis_xy"][0][0], e["axis_xy"][0][1]) +
                  Eigen::Vector2d(e["axis_xy"][1][0], e["axis_xy"][1][1]));
  return {e["center_working"][0].get<double>(), e["center_working"][1].get<double>()};
}

// The element of `list` nearest to e.
const json& Nearest(const std::vector<json>& list, const json& e) {
  size_t best = 0;
  for (size_t k = 1; k < list.size(); ++k)
    if ((At(list[k]) - At(e)).norm() < (At(list[best]) - At(e)).norm()) best = k;
  return list[best];
}

// model.ifc -> IFC scene import (scripts/ifc_to_scene.mjs) -> simulate ->
// convert. The import gives back the exported rooms, doors and windows
// exactly (1 mm); the second conversion finds the same walls (2 cm) and as
// many doors and windows, their sizes within 3 cm (two scans, two
// detections). Rooms are segmented again from the new scan and are only
// printed: at this scan density two of them may merge. The IFC scenes'
// simulator adds an outside world (far walls 12 m around) that can show
// through the windows: only walls within the original's extent count.
TEST(pipeline_ifc_export, ApartmentIfcRoundTripsThroughTheIfcSceneImport) {
  std::string why;
  const std::string web_ifc = WebIfcOrWhy(&why);
  if (web_ifc.empty()) GTEST_SKIP() << why;
  const std::string dir = testing::TempDir("ifc_round_trip");
  fs::create_directories(dir + "/a");
  fs::create_directories(dir + "/b");
  ConvertScene(kApartment, dir + "/a");
  const std::string cmd = "WEB_IFC_DIR=" + web_ifc + " node " + SCAN2BIM_SOURCE_DIR +
                          "/scripts/ifc_to_scene.mjs " + dir + "/a/model.ifc -o " + dir +
                          "/scene.json > " + dir + "/import.log 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "see " << dir << "/import.log";
  ConvertScene(dir + "/scene.json", dir + "/b");
  const json a = ReadJson(dir + "/a/report.json"), b = ReadJson(dir + "/b/report.json");
  const json scene = ReadJson(dir + "/scene.json");
  // The import: what model.ifc carries.
  const double kMm = 1e-3, kCm2 = 0.02, kCm3 = 0.03;
  const std::vector<json> rooms_a = OfClass(a, "room"), rooms_b = OfClass(b, "room");
  ASSERT_EQ(scene["rooms"].size(), rooms_a.size());
  for (const json& r : scene["rooms"]) {
    const json& e = rooms_a.at(std::stoi(r["name"].get<std::string>().substr(5)));
    EXPECT_NEAR(r["area"].get<double>(), e["area"].get<double>(), kMm) << e["id"];
    EXPECT_NEAR(r["ceiling_z"].get<double>() - r["floor_z"].get<double>(),
                e["height"].get<double>(), kMm)
        << e["id"];
  }
  for (const char* cls : {"door", "window"}) {
    const std::vector<json> exported = OfClass(a, cls);
    const json& imported = scene[std::string(cls) + "s"];
    ASSERT_EQ(imported.size(), exported.size()) << cls;
    std::vector<double> wa, wb;
    for (const json& e : exported) wa.push_back(e["width"]);
    for (const json& o : imported) wb.push_back(o["overall_width"]);
    std::sort(wa.begin(), wa.end());
    std::sort(wb.begin(), wb.end());
    for (size_t k = 0; k < wa.size(); ++k) EXPECT_NEAR(wb[k], wa[k], kMm) << cls;
  }
  // The second conversion.
  for (const char* cls : {"door", "window"})
    EXPECT_EQ(OfClass(b, cls).size(), OfClass(a, cls).size()) << cls;
  // Walls: the round trip's inside the original walls' extent, one per original wall.
  Eigen::AlignedBox2d extent;
  for (const json& w : OfClass(a, "wall"))
    for (const json& p : w["axis_xy"]) extent.extend(Eigen::Vector2d(p[0], p[1]));
  extent.extend(extent.min() - Eigen::Vector2d(0.5, 0.5))
      .extend(extent.max() + Eigen::Vector2d(0.5, 0.5));
  std::vector<json> walls_b;
  for (const json& w : OfClass(b, "wall"))
    if (extent.contains(At(w))) walls_b.push_back(w);
  EXPECT_EQ(walls_b.size(), OfClass(a, "wall").size());
  for (const json& w : OfClass(a, "wall")) {
    if (walls_b.empty()) break;
    const json& m = Nearest(walls_b, w);
    EXPECT_LT((At(m) - At(w)).norm(), kCm2) << w["id"];
    for (const char* f : {"length", "thickness", "height"})
      EXPECT_NEAR(m[f].get<double>(), w[f].get<double>(), kCm2) << w["id"] << " " << f;
  }
  for (const char* cls : {"door", "window"}) {
    const std::vector<json> list = OfClass(b, cls);
    for (const json& o : OfClass(a, cls)) {
      if (list.empty()) break;
      const json& m = Nearest(list, o);
      EXPECT_LT((At(m) - At(o)).norm(), kCm2) << o["id"];
      for (const char* f : {"width", "height"})
        EXPECT_NEAR(m[f].get<double>(), o[f].get<double>(), kCm3) << o["id"] << " " << f;
    }
  }
  std::printf("rooms: %zu -> %zu; areas (m2):", rooms_a.size(), rooms_b.size());
  for (const auto* list : {&rooms_a, &rooms_b}) {
    std::printf(list == &rooms_a ? "" : " ->");
    for (const json& r : *list) std::printf(" %.2f", r["area"].get<double>());
  }
  std::printf("\n");
}

}  // namespace
}  // namespace scan2bim
