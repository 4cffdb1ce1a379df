// model.ifc of a converted simulated apartment, read back by an independent
// reader: scripts/check_ifc.mjs with web-ifc. Entity counts equal the
// model's, quantities and web-ifc's triangulated volumes equal report.json.
// Skipped without node or web-ifc (tools/node, scripts/install-deps.sh; or
// WEB_IFC_DIR).
#include <gtest/gtest.h>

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

TEST(pipeline_ifc_export, ApartmentIfcLoadsInWebIfcWithTheReportsCountsAndSizes) {
  if (std::system("node --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "node not installed";
  const std::string web_ifc = WebIfcDir();
  if (web_ifc.empty()) GTEST_SKIP() << "web-ifc not installed (scripts/install-deps.sh)";
  const std::string dir = testing::TempDir("ifc_export");
  sim::SimulateOptions so;
  so.tls_step_deg = 0.4;
  PointCloud cloud =
      sim::Simulate(sim::LoadScene(std::string(SCAN2BIM_SOURCE_DIR) + "/samples/apartment.json"),
                    so)
          .cloud;
  ConvertOptions options;
  options.output.formats = "ifc,json";
  ConvertResult r = Convert(cloud, options);
  r.input_checksum = "fnv1a64:apartment";
  WriteOutputs(dir, cloud, r, options);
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
    } else if (type == "IFCSLAB") {
      EXPECT_NEAR(q["GrossArea"].get<double>(), e["area"].get<double>(), kMm) << name;
      expected_volume = e["area"].get<double>() * e["thickness"].get<double>();
    }
    if (expected_volume > 0) {
      EXPECT_NEAR(el["volume"].get<double>(), expected_volume, 0.01 * expected_volume) << name;
    }
  }
}

}  // namespace
}  // namespace scan2bim
