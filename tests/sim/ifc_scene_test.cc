// IFC buildings as simulator scenes: scripts/ifc_to_scene.mjs exports each of
// the five models in ../shared/data/ifc; the mesh scene loads, its counts
// match the IFC file, and a coarse scan has consistently labelled points.
// Skipped without node, tools/node/node_modules/web-ifc or the IFC data.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "ifc_test_util.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/point_cloud.h"
#include "scan2bim/sim/scene.h"
#include "scan2bim/sim/simulate.h"
#include "test_util.h"

namespace scan2bim::sim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using scan2bim::testing::Slurp;

struct Case {
  const char* file;
  std::set<std::string> classes;  // point classes a 2-station scan must see
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.file; }  // readable test names

// Entities of one type in the STEP text ("#12= IFCDOOR(" and "#12=IFCDOOR(").
int CountEntities(const std::string& step, const std::string& type) {
  int n = 0;
  for (size_t at = step.find(type + "("); at != std::string::npos;
       at = step.find(type + "(", at + 1)) {
    size_t k = at;
    while (k > 0 && step[k - 1] == ' ') --k;
    n += k > 0 && step[k - 1] == '=';
  }
  return n;
}

class IfcScene : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    std::string why;
    path_ = testing::ExportedIfcScene(GetParam().file, &why);
    if (path_.empty()) GTEST_SKIP() << why;
    ifc_ = Slurp(scan2bim::testing::RealData(std::string("../ifc/") + GetParam().file));
    scene_json_ = json::parse(Slurp(path_));
  }
  std::string path_, ifc_;
  json scene_json_;
};

using sim_ifc_scene = IfcScene;  // test names start with the module, as elsewhere

TEST_P(sim_ifc_scene, CountsMatchTheIfc) {
  const json& j = scene_json_;
  EXPECT_EQ(j["storeys"].size(), CountEntities(ifc_, "IFCBUILDINGSTOREY"));
  EXPECT_EQ(j["doors"].size(),
            CountEntities(ifc_, "IFCDOOR") + CountEntities(ifc_, "IFCDOORSTANDARDCASE"));
  EXPECT_EQ(j["windows"].size(),
            CountEntities(ifc_, "IFCWINDOW") + CountEntities(ifc_, "IFCWINDOWSTANDARDCASE"));
  int from_spaces = 0;
  for (const json& r : j["rooms"]) from_spaces += r["source"] == "IfcSpace";
  EXPECT_EQ(from_spaces + static_cast<int>(j["skipped_spaces"].size()),
            CountEntities(ifc_, "IFCSPACE"));
  EXPECT_GT(j["triangles"].size(), 0u);
  // Every room has a footprint and a plausible height; the scene loads with one station per room.
  for (const json& r : j["rooms"]) {
    EXPECT_GT(r["area"].get<double>(), 0.5) << r["name"];
    EXPECT_GT(r["top_z"].get<double>() - r["floor_z"].get<double>(), 1.5) << r["name"];
  }
  Scene s = LoadScene(path_);
  ASSERT_TRUE(s.mesh);
  EXPECT_EQ(s.stations.size(), j["rooms"].size());
}

// Share of the points of class `cls` with element >= 0 that lie on their truth element.
double OnTruthShare(const SimulateResult& r, PointClass cls, size_t* labelled) {
  const auto& c = r.cloud.int_fields.at("class");
  const auto& e = r.cloud.int_fields.at("element");
  const json& el = r.truth["elements"];
  size_t n = 0, on = 0;
  for (size_t i = 0; i < r.cloud.size(); ++i) {
    if (c[i] != static_cast<int>(cls) || e[i] < 0) continue;
    ++n;
    const json& x = el[e[i]];
    const Eigen::Vector3d p = r.cloud.points[i].cast<double>();
    if (cls == PointClass::kWall) {
      const Eigen::Vector2d nrm(x["normal"][0], x["normal"][1]);
      const Eigen::Vector2d a(x["start"][0], x["start"][1]), b(x["end"][0], x["end"][1]);
      const double s = (p.head<2>() - a).dot((b - a).normalized());
      on += std::abs(nrm.dot(p.head<2>()) - x["offset"].get<double>()) < 0.02 && s > -0.03 &&
            s < (b - a).norm() + 0.03 && p.z() > x["bottom_z"].get<double>() - 0.03 &&
            p.z() < x["top_z"].get<double>() + 0.03;
    } else {
      on += std::abs(p.z() - x["z"].get<double>()) < 0.03;
    }
  }
  *labelled = n;
  return n ? static_cast<double>(on) / n : 0.0;
}

TEST_P(sim_ifc_scene, CoarseScanIsConsistent) {
  Scene s = LoadScene(path_);
  SimulateOptions o;
  o.tls_step_deg = 1.0;
  o.max_stations = 2;
  o.door_state = "closed";  // open doors leave only their reveals, a few points at 1 deg
  SimulateResult r = Simulate(s, o);
  ASSERT_GT(r.cloud.size(), 10000u);
  const auto& cls = r.cloud.int_fields.at("class");
  std::map<std::string, size_t> per_class;
  for (int32_t c : cls) ++per_class[PointClassName(static_cast<PointClass>(c))];
  for (const std::string& c : GetParam().classes) EXPECT_GT(per_class[c], 50u) << c;

  for (PointClass c : {PointClass::kWall, PointClass::kFloor}) {
    size_t labelled = 0;
    const double share = OnTruthShare(r, c, &labelled);
    if (GetParam().classes.count(PointClassName(c)) == 0) continue;
    EXPECT_GT(labelled, 50u) << PointClassName(c);
    EXPECT_GT(share, 0.98) << PointClassName(c) << " points on their truth element";
  }
  // Most points of a station are labelled with the room it stands in.
  const auto& room = r.cloud.int_fields.at("room");
  for (size_t st = 0; st < r.truth["stations"].size(); ++st) {
    const int want = r.truth["stations"][st]["room"];
    ASSERT_GE(want, 0) << "station " << st;
    size_t n = 0, same = 0;
    for (size_t i = 0; i < r.cloud.size(); ++i)
      if (r.cloud.origin_index[i] == static_cast<int>(st)) {
        ++n;
        same += room[i] == want;
      }
    EXPECT_GT(static_cast<double>(same) / n, 0.5) << "station " << st;
  }
  // Openings sit on their host wall face.
  const json& el = r.truth["elements"];
  for (const json& e : el) {
    if (e["class"] != "door" && e["class"] != "window") continue;
    const json& h = el[e["host"].get<int>()];
    ASSERT_EQ(h["class"], "wall");
    const double d = h["normal"][0].get<double>() * e["center"][0].get<double>() +
                     h["normal"][1].get<double>() * e["center"][1].get<double>() -
                     h["offset"].get<double>();
    EXPECT_NEAR(d, 0.0, 1e-6) << e["id"];
    EXPECT_GT(e["width"].get<double>(), 0.3) << e["id"];
  }
}

const std::set<std::string> kAll = {"other", "floor", "ceiling", "wall", "door", "window"};

INSTANTIATE_TEST_SUITE_P(
    models, sim_ifc_scene,
    ::testing::Values(Case{"Office_A_20110811.ifc", kAll}, Case{"Ifc4_SampleHouse.ifc", kAll},
                      Case{"tested_sample_project.ifc", kAll},
                      Case{"example.ifc", {"other", "floor", "ceiling", "wall"}},
                      Case{"IfcOpenHouse_IFC4.ifc", kAll}),
    [](const ::testing::TestParamInfo<Case>& info) {
      std::string n = fs::path(info.param.file).stem().string();
      for (char& ch : n)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return n;
    });

// Storey selection: only that storey's rooms are in the truth and scanned.
TEST(sim_ifc_scene_select, StoreyAndDoorState) {
  std::string why;
  const std::string path = testing::ExportedIfcScene("Office_A_20110811.ifc", &why);
  if (path.empty()) GTEST_SKIP() << why;
  Scene s = LoadScene(path);
  SimulateOptions o;
  o.tls_step_deg = 2.0;
  o.storey = "Level 2";
  o.max_stations = 1;
  SimulateResult open = Simulate(s, o);
  for (const json& e : open.truth["elements"])
    if (e["class"] == "room") {
      EXPECT_EQ(e["storey"], "Level 2");
    }
  EXPECT_EQ(open.truth["mesh_scene"]["storey"], "Level 2");
  o.door_state = "closed";
  SimulateResult closed = Simulate(s, o);
  size_t doors_open = 0, doors_closed = 0;
  for (int32_t c : open.cloud.int_fields.at("class"))
    doors_open += c == static_cast<int>(PointClass::kDoor);
  for (int32_t c : closed.cloud.int_fields.at("class"))
    doors_closed += c == static_cast<int>(PointClass::kDoor);
  EXPECT_GT(doors_closed, doors_open);
  for (const json& e : closed.truth["elements"])
    if (e["class"] == "door") {
      EXPECT_EQ(e["state"], "closed");
    }
  o.storey = "no such storey";
  EXPECT_THROW(Simulate(s, o), Error);
}

// The Kinect sweep works on mesh scenes too.
TEST(sim_ifc_scene_select, KinectSweep) {
  std::string why;
  const std::string path = testing::ExportedIfcScene("Ifc4_SampleHouse.ifc", &why);
  if (path.empty()) GTEST_SKIP() << why;
  SimulateOptions o;
  o.sensor = "kinect";
  o.kinect_pixel_stride = 8;
  o.stations = "0";
  SimulateResult r = Simulate(LoadScene(path), o);
  ASSERT_GT(r.cloud.size(), 10000u);
  std::set<int32_t> classes(r.cloud.int_fields.at("class").begin(),
                            r.cloud.int_fields.at("class").end());
  for (PointClass c : {PointClass::kFloor, PointClass::kCeiling, PointClass::kWall})
    EXPECT_TRUE(classes.count(static_cast<int>(c))) << PointClassName(c);
}

}  // namespace
}  // namespace scan2bim::sim
