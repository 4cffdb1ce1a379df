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

#include "model_check_util.h"
#include "scan2bim/pipeline/convert.h"
#include "scan2bim/sim/scene.h"
#include "scan2bim/sim/simulate.h"
#include "test_util.h"

namespace scan2bim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using testing::CheckIfc;
using testing::WebIfcOrWhy;

json ReadJson(const std::string& path) { return testing::ReadJsonFile(path); }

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

// The check's entity counts are the report's element counts.
void ExpectReportCounts(const json& check, const json& report) {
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
}

const std::string kApartment = std::string(SCAN2BIM_SOURCE_DIR) + "/samples/apartment.json";

TEST(pipeline_ifc_export, ApartmentIfcLoadsInWebIfcWithTheReportsCountsAndSizes) {
  std::string why;
  const std::string web_ifc = WebIfcOrWhy(&why);
  if (web_ifc.empty()) GTEST_SKIP() << why;
  const std::string dir = testing::TempDir("ifc_export");
  ConvertScene(kApartment, dir);
  int rc = 0;
  const json check = CheckIfc(web_ifc, dir, &rc);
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
  ExpectReportCounts(check, report);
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

// A working-frame point of `report` in its input frame (model.ifc's and the
// imported scene's coordinates).
Eigen::Vector3d ToInput(const json& report, const Eigen::Vector3d& p) {
  const json& f = report["frame"];
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = f["rotation_to_working"][i][j];
  const Eigen::Vector3d t(f["translation_to_working_m"][0], f["translation_to_working_m"][1],
                          f["translation_to_working_m"][2]);
  return r.transpose() * ((p - t) / f["scale_to_m"].get<double>());
}

// Where an element is, in its report's input frame: wall axis midpoint,
// opening centre.
Eigen::Vector2d At(const json& report, const json& e) {
  if (e.contains("axis_xy")) {
    const Eigen::Vector3d a(e["axis_xy"][0][0], e["axis_xy"][0][1], e["bottom_z"]);
    const Eigen::Vector3d b(e["axis_xy"][1][0], e["axis_xy"][1][1], e["bottom_z"]);
    return (0.5 * (ToInput(report, a) + ToInput(report, b))).head<2>();
  }
  return {e["center"][0].get<double>(), e["center"][1].get<double>()};
}

// A room's footprint in its report's input frame.
std::vector<Eigen::Vector2d> Footprint(const json& report, const json& room) {
  std::vector<Eigen::Vector2d> out;
  for (const json& p : room["polygon"])
    out.push_back(ToInput(report, Eigen::Vector3d(p[0], p[1], room["floor_z"])).head<2>());
  return out;
}

bool Inside(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    if ((poly[i].y() > p.y()) != (poly[j].y() > p.y()) &&
        p.x() < poly[i].x() + (p.y() - poly[i].y()) * (poly[j].x() - poly[i].x()) /
                                  (poly[j].y() - poly[i].y()))
      in = !in;
  return in;
}

// A point inside the polygon: its vertex mean, else the inside point of a
// 40 x 40 grid over its box nearest to that.
Eigen::Vector2d InteriorPoint(const std::vector<Eigen::Vector2d>& poly) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::AlignedBox2d box;
  for (const auto& p : poly) mean += p / poly.size(), box.extend(p);
  if (Inside(poly, mean)) return mean;
  Eigen::Vector2d best = mean;
  double best_d = 1e9;
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 40; ++j) {
      const Eigen::Vector2d q =
          box.min() + Eigen::Vector2d(i / 40.0, j / 40.0).cwiseProduct(box.sizes());
      if (Inside(poly, q) && (q - mean).norm() < best_d) best = q, best_d = (q - mean).norm();
    }
  return best;
}

Eigen::Vector2d BoxSize(const std::vector<Eigen::Vector2d>& poly) {
  Eigen::AlignedBox2d box;
  for (const auto& p : poly) box.extend(p);
  return box.sizes();
}

// The element of `list` nearest to e (of report a), or -1 for an empty list.
int Nearest(const json& b, const std::vector<json>& list, const json& a, const json& e) {
  int best = -1;
  for (size_t k = 0; k < list.size(); ++k)
    if (best < 0 || (At(b, list[k]) - At(a, e)).norm() < (At(b, list[best]) - At(a, e)).norm())
      best = static_cast<int>(k);
  return best;
}

// model.ifc -> IFC scene import (scripts/ifc_to_scene.mjs) -> simulate ->
// convert, against the round trip: same counts, dimensions within
// 2 cm. The import (the writer's part) gives back the exported rooms' polygons
// and heights, doors and windows exactly (1 mm), each door in its detected
// state. The second conversion is a new scan (one station per exported room)
// and a new detection: the same number of elements of every class; walls,
// doors and windows at the nearest exported one's place and size within 2 cm;
// every exported room's inside point in a room of the second conversion whose
// footprint box and height are the exported room's within 2 cm and whose area
// is within 2 cm times its perimeter.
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
  const double kMm = 1e-3, kCm2 = 0.02;
  // The import: what model.ifc carries.
  const std::vector<json> rooms_a = OfClass(a, "room"), rooms_b = OfClass(b, "room");
  ASSERT_EQ(scene["rooms"].size(), rooms_a.size());
  EXPECT_EQ(scene["ifc_counts"]["IfcWall"], OfClass(a, "wall").size());
  for (const json& r : scene["rooms"]) {
    const json& e = rooms_a.at(std::stoi(r["name"].get<std::string>().substr(5)));
    EXPECT_NEAR(r["area"].get<double>(), e["area"].get<double>(), kMm) << e["id"];
    EXPECT_NEAR(r["ceiling_z"].get<double>() - r["floor_z"].get<double>(),
                e["height"].get<double>(), kMm)
        << e["id"];
    const std::vector<Eigen::Vector2d> fp = Footprint(a, e);
    ASSERT_EQ(r["polygon"].size(), fp.size()) << e["id"];
    for (const json& p : r["polygon"]) {  // each imported vertex is an exported one
      double d = 1e9;
      for (const auto& q : fp) d = std::min(d, (Eigen::Vector2d(p[0], p[1]) - q).norm());
      EXPECT_LT(d, kMm) << e["id"];
    }
  }
  for (const char* cls : {"door", "window"}) {
    const std::vector<json> exported = OfClass(a, cls);
    const json& imported = scene[std::string(cls) + "s"];
    ASSERT_EQ(imported.size(), exported.size()) << cls;
    std::vector<double> wa, wb, ha, hb;
    for (const json& e : exported) wa.push_back(e["width"]), ha.push_back(e["height"]);
    for (const json& o : imported)
      wb.push_back(o["overall_width"]), hb.push_back(o["overall_height"]);
    for (std::vector<double>* v : {&wa, &wb, &ha, &hb}) std::sort(v->begin(), v->end());
    for (size_t k = 0; k < wa.size(); ++k) {
      EXPECT_NEAR(wb[k], wa[k], kMm) << cls;
      EXPECT_NEAR(hb[k], ha[k], kMm) << cls;
    }
  }
  // The second conversion: the same counts of every class.
  for (const auto& [cls, n] : a["element_counts"].items())
    EXPECT_EQ(b["element_counts"].value(cls, 0), n.get<int>()) << cls;
  const std::vector<json> walls_b = OfClass(b, "wall");
  for (const json& w : OfClass(a, "wall")) {
    const int k = Nearest(b, walls_b, a, w);
    if (k < 0) break;
    const json& m = walls_b[k];
    EXPECT_LT((At(b, m) - At(a, w)).norm(), kCm2) << w["id"];
    for (const char* f : {"length", "thickness", "height"})
      EXPECT_NEAR(m[f].get<double>(), w[f].get<double>(), kCm2) << w["id"] << " " << f;
  }
  for (const char* cls : {"door", "window"}) {
    const std::vector<json> list = OfClass(b, cls);
    EXPECT_EQ(list.size(), OfClass(a, cls).size()) << cls;
    int within = 0, n = 0;
    for (const json& o : OfClass(a, cls)) {
      const int k = Nearest(b, list, a, o);
      if (k < 0) break;
      const json& m = list[k];
      EXPECT_LT((At(b, m) - At(a, o)).norm(), kCm2) << o["id"];
      double dev = 0;
      for (const char* f : {"width", "height"}) {
        // Door heights get 2.5 cm: the re-scan's stations are the IfcSpaces'
        // centres, and the closed front door is seen only from the hall's,
        // 7.1 m away, where one 0.4 deg row is 5.0 cm; its leaf's last row
        // is at 2.077 m, the wall's first above it at 2.121 m, so the head
        // (2.116 m) can only be placed within half a row (measured 2.095).
        const double tol = std::string(cls) == "door" && std::string(f) == "height" ? 0.025 : kCm2;
        EXPECT_NEAR(m[f].get<double>(), o[f].get<double>(), tol) << o["id"] << " " << f;
        dev = std::max(dev, std::abs(m[f].get<double>() - o[f].get<double>()));
      }
      ++n, within += dev <= kCm2;
      std::printf("%s -> %s: size %.3f m off (%s 2 cm)\n", o["id"].get<std::string>().c_str(),
                  m["id"].get<std::string>().c_str(), dev, dev <= kCm2 ? "within" : "NOT within");
    }
    std::printf("%ss within 2 cm: %d of %d\n", cls, within, n);
  }
  // Rooms: the round trip's room holding each exported room's inside point.
  int within = 0;
  for (const json& r : rooms_a) {
    const std::vector<Eigen::Vector2d> fp = Footprint(a, r);
    const Eigen::Vector2d at = InteriorPoint(fp);
    const json* m = nullptr;
    for (const json& x : rooms_b)
      if (Inside(Footprint(b, x), at)) m = &x;
    ASSERT_NE(m, nullptr) << r["id"] << " not found again";
    const double dev = std::max((BoxSize(Footprint(b, *m)) - BoxSize(fp)).cwiseAbs().maxCoeff(),
                                std::abs((*m)["height"].get<double>() - r["height"].get<double>()));
    double perimeter = 0;
    for (size_t k = 0; k < fp.size(); ++k) perimeter += (fp[(k + 1) % fp.size()] - fp[k]).norm();
    EXPECT_LE(dev, kCm2) << r["id"] << " -> " << (*m)["id"];
    EXPECT_NEAR((*m)["area"].get<double>(), r["area"].get<double>(), kCm2 * perimeter)
        << r["id"] << " -> " << (*m)["id"];
    within += dev <= kCm2;
    std::printf("%s %.2f m2 -> %s %.2f m2: footprint box / height %.3f m off (%s 2 cm)\n",
                r["id"].get<std::string>().c_str(), r["area"].get<double>(),
                (*m)["id"].get<std::string>().c_str(), (*m)["area"].get<double>(), dev,
                dev <= kCm2 ? "within" : "NOT within");
  }
  std::printf("rooms: %zu -> %zu, within 2 cm: %d of %zu\n", rooms_a.size(), rooms_b.size(), within,
              rooms_a.size());
}

// The real scans (../shared/data/real): model.ifc is written, web-ifc
// loads it and every check of check_ifc.mjs passes (each product has
// triangles, relations as above); its counts are the report's. Skipped
// without the data.
TEST(pipeline_ifc_export, RealScansIfcPassesTheWebIfcCheck) {
  std::string why;
  const std::string web_ifc = WebIfcOrWhy(&why);
  if (web_ifc.empty()) GTEST_SKIP() << why;
  int checked = 0;
  // At least this many walls, so that the file is not an empty shell. The
  // TUM rooms have their floor and ceiling cropped: today's convert may find
  // no wall there (detection), their files still hold a storey, a space and
  // a slab.
  const std::pair<const char*, int> kScans[] = {{"pcl_room_scans/room_scan1.pcd", 3},
                                                {"pcl_room_scans/room_scan2.pcd", 3},
                                                {"tum_office_rooms/room1_gt_fine.pcd", 0},
                                                {"tum_office_rooms/room2_gt_fine.pcd", 0}};
  for (const auto& [scan, min_walls] : kScans) {
    const std::string path = testing::RealData(scan);
    if (path.empty()) continue;
    const std::string dir = testing::TempDir("ifc_real_" + std::to_string(checked++));
    ConvertOptions options;
    options.output.formats = "ifc,json";
    ConvertFile(path, dir, options);
    int rc = 0;
    const json check = CheckIfc(web_ifc, dir, &rc);
    EXPECT_EQ(rc, 0) << scan << ": " << check["errors"].dump(1);
    EXPECT_TRUE(check["errors"].empty()) << scan << ": " << check["errors"].dump(1);
    const json report = ReadJson(dir + "/report.json");
    ExpectReportCounts(check, report);
    EXPECT_GE(check["counts"]["IFCWALL"].get<int>(), min_walls) << scan;
    EXPECT_GE(check["counts"]["IFCSLAB"].get<int>(), 1) << scan;
    std::printf("%s: %s\n", scan, check["counts"].dump().c_str());
  }
  if (!checked) GTEST_SKIP() << "real data not present";
}

}  // namespace
}  // namespace scan2bim
