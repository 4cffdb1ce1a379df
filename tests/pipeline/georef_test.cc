// Georeferenced input (UTM-like offset): every output names the frame it is
// written in. labels.ply keeps the input's coordinates; model.obj is in the
// input's axes shifted by `model_origin_m` (its header, report.json's frame);
// the IFC site is placed at that origin (IFC coordinates = input coordinates);
// glTF's asset extras carry the frame.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "pipeline_test_util.h"
#include "scan2bim/formats/read_cloud.h"
#include "scan2bim/pipeline/convert.h"
#include "scan2bim/pipeline/elements.h"
#include "test_util.h"

namespace scan2bim {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Eigen::Vector3d FromJson(const nlohmann::json& j) {
  return Eigen::Vector3d(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
}

// The first vertex of model.obj and the origin its header gives.
void ObjFirstVertex(const std::string& path, Eigen::Vector3d* v, Eigen::Vector3d* origin) {
  std::ifstream in(path);
  std::string line;
  bool have_origin = false;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "#" && line.find("model_origin_m") != std::string::npos) {
      s >> tag >> origin->x() >> origin->y() >> origin->z();
      have_origin = true;
    } else if (tag == "v") {
      s >> v->x() >> v->y() >> v->z();
      break;
    }
  }
  EXPECT_TRUE(have_origin) << path;
}

// The location of IfcSite's placement: #site -> IFCLOCALPLACEMENT -> axes -> point.
Eigen::Vector3d IfcSiteLocation(const std::string& step) {
  auto entity = [&](const std::string& id) {
    std::smatch m;
    const std::regex re("#" + id + "=([A-Z0-9]+)\\(([^;]*)\\);");
    EXPECT_TRUE(std::regex_search(step, m, re)) << "#" << id;
    return m.size() > 2 ? m[2].str() : std::string();
  };
  auto ref = [](const std::string& args, int k) {  // the k-th #reference in args
    static const std::regex re("#([0-9]+)");
    std::sregex_iterator it(args.begin(), args.end(), re), end;
    for (int i = 0; it != end; ++it, ++i)
      if (i == k) return (*it)[1].str();
    return std::string();
  };
  std::smatch site;
  EXPECT_TRUE(std::regex_search(step, site, std::regex("=IFCSITE\\(([^;]*)\\);")));
  // IFCSITE(GlobalId,#owner=$,...): its first reference is the placement.
  const std::string placement = entity(ref(site[1].str(), 0));
  const std::string axes = entity(ref(placement, 0));
  const std::string point = entity(ref(axes, 0));
  Eigen::Vector3d p;
  char c;
  std::istringstream s(point.substr(point.find('(') + 1));
  s >> p.x() >> c >> p.y() >> c >> p.z();
  return p;
}

// The room scan at `offset`, converted into a fresh directory with every output.
struct Converted {
  std::string dir;
  PointCloud input;
  ConvertResult result;
  nlohmann::json report;
};

Converted ConvertAt(const Eigen::Vector3d& offset, const std::string& name) {
  Converted c;
  c.dir = testing::TempDir(name);
  c.input = testing::Scan(testing::BoxRoom(), "tls", 0.5);
  c.input.offset = offset;
  c.input.source_path = c.dir + "/scan.ply";
  ConvertOptions options;
  options.output.formats = "obj,gltf,ifc,ply,json";
  c.result = Convert(c.input, options);
  WriteOutputs(c.dir + "/out", c.input, c.result, options);
  c.report = nlohmann::json::parse(Slurp(c.dir + "/out/report.json"));
  return c;
}

void ExpectFramesRecorded(const Converted& c) {
  const Frame& f = c.result.model.frame;
  const Eigen::Vector3d origin = FromJson(c.report["frame"]["model_origin_m"]);
  EXPECT_LT((origin - f.ModelOriginM()).norm(), 1e-6);

  // model.obj: the first element's first vertex plus the header's origin is
  // that vertex in the input's coordinates (OBJ prints 5 decimals).
  Eigen::Vector3d v, obj_origin;
  ObjFirstVertex(c.dir + "/out/model.obj", &v, &obj_origin);
  EXPECT_LT((obj_origin - origin).norm(), 1e-4);
  std::vector<Element> elements = ListElements(c.result.model);
  ASSERT_FALSE(elements.empty());
  ASSERT_FALSE(elements[0].mesh.empty());
  const Eigen::Vector3d expected = f.FromWorking(elements[0].mesh.vertices[0]) * f.scale;
  EXPECT_LT((v + obj_origin - expected).norm(), 2e-4) << (v + obj_origin).transpose();

  // IFC: the site sits at the origin, so IFC coordinates are input coordinates.
  EXPECT_LT((IfcSiteLocation(Slurp(c.dir + "/out/model.ifc")) - origin).norm(), 2e-3);

  // glTF: the frame in asset.extras equals the report's.
  const nlohmann::json gltf = nlohmann::json::parse(Slurp(c.dir + "/out/model.gltf"));
  const nlohmann::json& gf = gltf["asset"]["extras"]["scan2bim_frame"];
  EXPECT_LT((FromJson(gf["model_origin_m"]) - origin).norm(), 1e-6);
  EXPECT_LT((FromJson(gf["translation_to_working_m"]) -
             FromJson(c.report["frame"]["translation_to_working_m"]))
                .norm(),
            1e-6);

  // labels.ply: the input's own coordinates.
  const PointCloud labels = ReadPointCloud(c.dir + "/out/labels.ply");
  ASSERT_EQ(labels.size(), c.input.size());
  for (size_t i : {size_t(0), c.input.size() / 2, c.input.size() - 1}) {
    const Eigen::Vector3d a = labels.points[i].cast<double>() + labels.offset;
    const Eigen::Vector3d b = c.input.points[i].cast<double>() + c.input.offset;
    EXPECT_LT((a - b).norm(), 1e-3) << i;
  }
}

TEST(pipeline_georef, UtmOffsetIsRecordedInEveryOutput) {
  const Eigen::Vector3d utm(500000.0, 5000000.0, 300.0);
  const Converted c = ConvertAt(utm, "georef_utm");
  const Eigen::Vector3d origin = FromJson(c.report["frame"]["model_origin_m"]);
  // The model's origin is near the offset horizontally; heights stay absolute.
  EXPECT_LT((origin.head<2>() - utm.head<2>()).norm(), 20.0) << origin.transpose();
  EXPECT_NEAR(origin.z(), 0.0, 1e-3);
  ExpectFramesRecorded(c);
  // The report's element positions are absolute as well.
  for (const nlohmann::json& e : c.report["elements"]) {
    if (e["class"] == "wall") {
      EXPECT_NEAR(FromJson(e["start"]).x(), utm.x() + 2.5, 3.0);
    }
  }
  fs::remove_all(c.dir);
}

TEST(pipeline_georef, LocalScanHasAZeroOrigin) {
  const Converted c = ConvertAt(Eigen::Vector3d::Zero(), "georef_local");
  EXPECT_LT(FromJson(c.report["frame"]["model_origin_m"]).norm(), 1e-9);
  ExpectFramesRecorded(c);
  fs::remove_all(c.dir);
}

}  // namespace
}  // namespace scan2bim
