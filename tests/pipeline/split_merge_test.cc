// split -> convert per part -> merge on the simulated two-storey building
// gives the model of one convert of the whole scan: the same doors, windows,
// slabs and rooms, and the same wall lines, dimensions within 2 cm.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "../test_util.h"
#include "scan2bim/formats/write_ply.h"
#include "scan2bim/pipeline/convert.h"
#include "scan2bim/pipeline/merge.h"
#include "scan2bim/pipeline/split.h"
#include "scan2bim/sim/scene.h"
#include "scan2bim/sim/simulate.h"

namespace scan2bim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kTolM = 0.02;  // the "within 2 cm"

json Report(const std::string& dir) {
  std::ifstream in(dir + "/report.json");
  return json::parse(in);
}

std::vector<json> Of(const json& report, const std::string& cls) {
  std::vector<json> out;
  for (const json& e : report["elements"])
    if (e["class"] == cls) out.push_back(e);
  return out;
}

Eigen::Vector3d At(const json& e) {
  if (e.contains("center_working"))
    return Eigen::Vector3d(e["center_working"][0].get<double>(),
                           e["center_working"][1].get<double>(),
                           e["center_working"][2].get<double>());
  // The footprint's box centre (a bulge through a window adds vertices, not extent).
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const json& q : e["polygon"]) {
    const Eigen::Vector2d v(q[0].get<double>(), q[1].get<double>());
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  Eigen::Vector3d c;
  c.head<2>() = 0.5 * (lo + hi);
  c.z() = e.contains("z") ? e["z"].get<double>() : e["floor_z"].get<double>();
  return c;
}

// The element of `b` nearest to e (same class), or nullptr beyond 1 m.
const json* Nearest(const json& e, const std::vector<json>& b) {
  const json* best = nullptr;
  double d = 1.0;
  for (const json& f : b)
    if ((At(e) - At(f)).norm() < d) d = (At(e) - At(f)).norm(), best = &f;
  return best;
}

// Wall lines: collinear walls of one storey touching end to end. One convert
// of the whole building also cuts a storey's facade where the other storey's
// walls meet it, so walls are compared as lines (count, length, height, thickness).
struct Line {
  Eigen::Vector2d a, b;
  double bottom, height, thickness;
};
std::vector<Line> WallLines(const json& report) {
  std::vector<Line> lines;
  for (const json& e : Of(report, "wall")) {
    const json& ax = e["axis_xy"];
    lines.push_back({Eigen::Vector2d(ax[0][0].get<double>(), ax[0][1].get<double>()),
                     Eigen::Vector2d(ax[1][0].get<double>(), ax[1][1].get<double>()),
                     e["bottom_z"].get<double>(), e["height"].get<double>(),
                     e["thickness"].get<double>()});
  }
  for (bool joined = true; joined;) {
    joined = false;
    for (size_t i = 0; i < lines.size() && !joined; ++i)
      for (size_t j = i + 1; j < lines.size() && !joined; ++j) {
        Line &p = lines[i], &q = lines[j];
        const Eigen::Vector2d u = (p.b - p.a).normalized();
        const Eigen::Vector2d v = (q.b - q.a).normalized();
        if (std::abs(u.x() * v.y() - u.y() * v.x()) > 0.02 ||
            std::abs(Eigen::Vector2d(-u.y(), u.x()).dot(q.a - p.a)) > 0.05 ||
            std::abs(p.bottom - q.bottom) > 0.3 || std::abs(p.thickness - q.thickness) > 0.01)
          continue;
        const double s0 = u.dot(q.a - p.a), s1 = u.dot(q.b - p.a), len = (p.b - p.a).norm();
        if (std::min(s0, s1) > len + 0.05 || std::max(s0, s1) < -0.05) continue;  // apart
        const double lo = std::min({0.0, s0, s1}), hi = std::max({len, s0, s1});
        const Eigen::Vector2d a = p.a + lo * u, b = p.a + hi * u;
        p.a = a;
        p.b = b;
        lines.erase(lines.begin() + j);
        joined = true;
      }
  }
  return lines;
}

TEST(SplitMerge, TwoStoreysAsOneConvert) {
  const std::string dir = testing::TempDir("split_merge");
  sim::SimulateOptions so;
  so.tls_step_deg = 0.6;  // 0.7M points: the test converts three clouds
  const PointCloud scan =
      sim::Simulate(sim::LoadScene(std::string(SCAN2BIM_SOURCE_DIR) + "/samples/two_storey.json"),
                    so)
          .cloud;
  const std::string input = dir + "/scan.ply";
  WritePointCloudPly(input, scan);
  ConvertOptions options;
  options.output.formats = "json";
  ConvertFile(input, dir + "/whole", options);

  const json manifest =
      SplitFile(input, dir + "/parts", SplitOptions(), ReadOptions(), FrameOptions());
  ASSERT_EQ(manifest["parts"].size(), 2u);
  EXPECT_NEAR(manifest["storey_elevations_working_z"][0].get<double>(), 0.0, 0.05);
  EXPECT_NEAR(manifest["storey_elevations_working_z"][1].get<double>(), 3.0, 0.05);
  size_t points = 0;
  std::vector<std::string> outs;
  ConvertOptions part_options = options;
  part_options.frame.up = manifest["frame"]["up_axis"];
  part_options.frame.units = manifest["frame"]["units"];
  for (const json& p : manifest["parts"]) {
    points += p["points"].get<size_t>();
    outs.push_back(dir + "/out_" + p["name"].get<std::string>());
    ConvertFile(dir + "/parts/" + p["file"].get<std::string>(), outs.back(), part_options);
  }
  // The cut lies in the empty slab: only stray points there (rays past the
  // slab's edge) go to both parts.
  EXPECT_GE(points, scan.size());
  EXPECT_LT(points - scan.size(), scan.size() / 1000);
  const json summary = MergeParts(outs, dir + "/merged", MergeOptions());
  EXPECT_EQ(summary["walls_rejoined"], 0);  // storey parts share no wall
  for (const char* f : {"report.json", "model.obj", "model.glb", "model.ifc", "model.om"})
    EXPECT_TRUE(fs::exists(dir + "/merged/" + f)) << f;

  const json whole = Report(dir + "/whole"), merged = Report(dir + "/merged");
  for (const char* cls : {"door", "window", "floor", "ceiling", "room"}) {
    const std::vector<json> a = Of(whole, cls), b = Of(merged, cls);
    EXPECT_EQ(a.size(), b.size()) << cls;
    for (const json& e : a) {
      const json* f = Nearest(e, b);
      ASSERT_NE(f, nullptr) << cls << " " << e["id"];
      EXPECT_EQ(e["storey"], (*f)["storey"]) << e["id"];
      for (const char* k : {"width", "height", "bottom", "z", "floor_z", "ceiling_z"})
        if (e.contains(k)) {
          EXPECT_NEAR(e[k].get<double>(), (*f)[k].get<double>(), kTolM) << e["id"] << " " << k;
        }
      // Room footprints bulge through windows by a few cm: compare areas within 1%.
      if (e.contains("area")) {
        EXPECT_NEAR(e["area"].get<double>(), (*f)["area"].get<double>(),
                    0.01 * e["area"].get<double>())
            << e["id"];
      }
      if (e.contains("doors")) {
        EXPECT_EQ(e["doors"].size(), (*f)["doors"].size()) << e["id"];
      }
    }
  }
  EXPECT_EQ(whole["room_graph"].size(), merged["room_graph"].size());
  const std::vector<Line> a = WallLines(whole), b = WallLines(merged);
  EXPECT_EQ(a.size(), b.size());
  for (const Line& l : a) {
    const Line* best = nullptr;
    for (const Line& m : b)
      if ((l.a - m.a).norm() + (l.b - m.b).norm() < 0.1 && std::abs(l.bottom - m.bottom) < 0.1)
        best = &m;
    for (const Line& m : b)
      if ((l.a - m.b).norm() + (l.b - m.a).norm() < 0.1 && std::abs(l.bottom - m.bottom) < 0.1)
        best = &m;
    ASSERT_NE(best, nullptr) << "wall line at " << l.a.transpose() << " - " << l.b.transpose();
    EXPECT_NEAR((l.b - l.a).norm(), (best->b - best->a).norm(), kTolM);
    EXPECT_NEAR(l.height, best->height, kTolM);
    EXPECT_NEAR(l.thickness, best->thickness, kTolM);
  }
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace scan2bim
