// End-to-end through the file loader used by `scan2bim evaluate`: a tiny
// labels.ply + report.json against a truth PLY + SCAN.truth.json.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "scan2bim/core/error.h"
#include "scan2bim/eval/evaluate.h"
#include "test_util.h"

namespace scan2bim::eval {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Vertex {
  float x, y, z;
  std::vector<int32_t> ints;
};

// Binary little-endian PLY with float x,y,z and the named int properties.
void WritePly(const std::string& path, const std::vector<std::string>& int_names,
              const std::vector<Vertex>& vs) {
  std::ofstream out(path, std::ios::binary);
  out << "ply\nformat binary_little_endian 1.0\nelement vertex " << vs.size()
      << "\nproperty float x\nproperty float y\nproperty float z\n";
  for (const auto& n : int_names) out << "property int " << n << "\n";
  out << "end_header\n";
  for (const Vertex& v : vs) {
    out.write(reinterpret_cast<const char*>(&v.x), 4);
    out.write(reinterpret_cast<const char*>(&v.y), 4);
    out.write(reinterpret_cast<const char*>(&v.z), 4);
    for (int32_t i : v.ints) out.write(reinterpret_cast<const char*>(&i), 4);
  }
}

void WriteJson(const std::string& path, const json& j) { std::ofstream(path) << j.dump(1); }

const json kTruthElements = json::parse(R"([
  {"id": "w0", "index": 0, "class": "wall", "room": "a", "start": [0, 0], "end": [4, 0],
   "bottom_z": 0, "top_z": 2.5, "height": 2.5, "length": 4, "thickness": 0.15},
  {"id": "d0", "index": 1, "class": "door", "host": "w0", "center": [1, 0, 1.0],
   "width": 0.9, "height": 2.0, "bottom": 0, "state": "open"},
  {"id": "d1", "index": 2, "class": "door", "host": "w0", "center": [3, 0, 1.0],
   "width": 0.9, "height": 2.0, "bottom": 0, "state": "closed"},
  {"id": "r0", "index": 3, "class": "room", "name": "office", "polygon": [[0,0],[4,0],[4,3],[0,3]],
   "floor_z": 0, "ceiling_z": 2.5, "height": 2.5, "area": 12, "volume": 30},
  {"id": "r1", "index": 4, "class": "room", "name": "hall", "polygon": [[0,3],[4,3],[4,5],[0,5]],
   "floor_z": 0, "ceiling_z": 2.5, "height": 2.5, "area": 8, "volume": 20}
])");

// Truth: 4 floor points of room 0, 2 wall points of room 0, 2 wall points of room 1.
std::vector<Vertex> TruthVertices() {
  // class, element, room, station
  return {{0, 0, 0, {1, 9, 0, 0}}, {1, 0, 0, {1, 9, 0, 0}}, {2, 0, 0, {1, 9, 0, 0}},
          {3, 0, 0, {1, 9, 0, 0}}, {0, 0, 1, {3, 0, 0, 0}}, {1, 0, 1, {3, 0, 0, 0}},
          {0, 4, 1, {3, 0, 1, 0}}, {1, 4, 1, {3, 0, 1, 0}}};
}

class eval_files : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        scan2bim::testing::TempDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    result_ = dir_ + "/result";
    fs::create_directories(result_);
    truth_ply_ = dir_ + "/scan.ply";
    WritePly(truth_ply_, {"class", "element", "room", "station"}, TruthVertices());
    WriteJson(dir_ + "/scan.truth.json",
              {{"scene", "tiny"}, {"units", "m"}, {"up", "z"}, {"elements", kTruthElements}});
  }
  void WriteResult(const std::vector<Vertex>& labels, const json& report) {
    WritePly(result_ + "/labels.ply", {"class", "room"}, labels);
    if (!report.is_null()) WriteJson(result_ + "/report.json", report);
  }
  std::string dir_, result_, truth_ply_;
};

TEST_F(eval_files, ScoresAResultDirectoryAndWritesEvaluationJson) {
  // One floor point predicted as wall; room 1 labelled as segment 7; one door found,
  // with a 10 cm wider opening; the other door missed.
  std::vector<Vertex> labels;
  for (const Vertex& v : TruthVertices()) labels.push_back({v.x, v.y, v.z, {v.ints[0], 0}});
  labels[0].ints[0] = 3;
  labels[6].ints[1] = 7;
  labels[7].ints[1] = 7;
  json report = {{"elements", json::parse(R"([
    {"id": 0, "class": "wall", "start": [0, 0.05], "end": [4, 0.05], "bottom_z": 0,
     "top_z": 2.5, "height": 2.5, "length": 4, "thickness": 0.2},
    {"id": 1, "class": "door", "host": 0, "center": [1.0, 0.05, 1.0], "width": 1.0,
     "height": 2.0, "bottom": 0, "state": "open"}
  ])")}};
  WriteResult(labels, report);

  json ev = EvaluateFiles(result_, {truth_ply_}, {});
  ASSERT_TRUE(fs::exists(result_ + "/evaluation.json"));
  std::ifstream in(result_ + "/evaluation.json");
  json written = json::parse(in);
  EXPECT_EQ(written, ev);

  EXPECT_TRUE(ev["inputs"]["truth_model_found_beside_cloud"].get<bool>());
  EXPECT_EQ(ev["points"]["confusion"][1][3].get<int>(), 1);
  EXPECT_EQ(ev["points"]["confusion"][1][1].get<int>(), 3);
  EXPECT_DOUBLE_EQ(ev["points"]["per_class"]["floor"]["recall"].get<double>(), 0.75);
  EXPECT_DOUBLE_EQ(ev["points"]["per_class"]["wall"]["precision"].get<double>(), 0.8);
  EXPECT_DOUBLE_EQ(ev["points"]["overall_accuracy"].get<double>(), 7.0 / 8);

  const json& door = ev["openings"]["door"];
  EXPECT_EQ(door["tp"].get<int>(), 1);
  EXPECT_EQ(door["fn"].get<int>(), 1);
  EXPECT_EQ(door["fp"].get<int>(), 0);
  EXPECT_DOUBLE_EQ(door["precision"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(door["recall"].get<double>(), 0.5);
  EXPECT_NEAR(door["median_abs_width_error_m"].get<double>(), 0.1, 1e-12);
  EXPECT_EQ(door["missed"], json({"d1"}));

  EXPECT_DOUBLE_EQ(ev["walls"]["completeness"].get<double>(), 1.0);
  EXPECT_NEAR(ev["walls"]["matches"][0]["thickness_error_m"].get<double>(), 0.05, 1e-12);

  const json& rooms = ev["rooms"];
  EXPECT_EQ(rooms["columns"], json({"office", "hall", "over_segmentation", "unlabelled"}));
  EXPECT_EQ(rooms["found_count"].get<int>(), 2);
  EXPECT_DOUBLE_EQ(rooms["correct_share"].get<double>(), 1.0);
  EXPECT_TRUE(ev["warnings"].empty()) << ev["warnings"];
  EXPECT_FALSE(FormatSummary(ev).empty());

  // -o elsewhere.
  std::string out = dir_ + "/elsewhere.json";
  EvaluateFiles(result_, {truth_ply_, dir_ + "/scan.truth.json"}, {}, out);
  EXPECT_TRUE(fs::exists(out));
}

// labels.ply as convert writes it now (scalar_class, scalar_room: CloudCompare's
// names) and as older results have it (class, room) score the same.
TEST_F(eval_files, ReadsScalarPrefixedAndBareLabelNames) {
  std::vector<Vertex> labels;
  for (const Vertex& v : TruthVertices()) labels.push_back({v.x, v.y, v.z, {v.ints[0], v.ints[2]}});
  labels[0].ints[0] = 3;
  WritePly(result_ + "/labels.ply", {"scalar_class", "scalar_room"}, labels);
  json prefixed = EvaluateFiles(result_, {truth_ply_}, {});
  WritePly(result_ + "/labels.ply", {"class", "room"}, labels);
  json bare = EvaluateFiles(result_, {truth_ply_}, {});
  EXPECT_DOUBLE_EQ(prefixed["points"]["overall_accuracy"].get<double>(), 7.0 / 8);
  EXPECT_EQ(prefixed["points"], bare["points"]);
  EXPECT_EQ(prefixed["rooms"], bare["rooms"]);
  EXPECT_DOUBLE_EQ(prefixed["rooms"]["correct_share"].get<double>(), 1.0);
}

TEST_F(eval_files, MismatchedPointCountsNameTheLabelsFile) {
  std::vector<Vertex> labels;
  for (const Vertex& v : TruthVertices()) labels.push_back({v.x, v.y, v.z, {v.ints[0], 0}});
  labels.pop_back();
  WriteResult(labels, nullptr);
  try {
    EvaluateFiles(result_, {truth_ply_}, {});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), result_ + "/labels.ply");
    EXPECT_NE(std::string(e.what()).find(truth_ply_), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(result_ + "/evaluation.json"));
}

TEST_F(eval_files, PlanesOnlyReportAndNoTruthJson) {
  std::vector<Vertex> labels;
  for (const Vertex& v : TruthVertices()) labels.push_back({v.x, v.y, v.z, {v.ints[0], v.ints[2]}});
  WriteResult(labels, {{"planes", json::array()}});
  fs::remove(dir_ + "/scan.truth.json");
  json ev = EvaluateFiles(result_, {truth_ply_}, {});
  EXPECT_DOUBLE_EQ(ev["points"]["overall_accuracy"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(ev["rooms"]["correct_share"].get<double>(), 1.0);
  EXPECT_TRUE(ev["walls"].is_null());
  EXPECT_FALSE(ev["not_evaluated"].empty());
  EXPECT_FALSE(ev["warnings"].empty());  // no truth JSON beside the scan
}

TEST_F(eval_files, BadInputsNameTheirFile) {
  EXPECT_THROW(EvaluateFiles(dir_ + "/nowhere", {truth_ply_}, {}), Error);
  try {
    EvaluateFiles(result_, {truth_ply_}, {});  // empty result directory
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), result_);
  }
  try {
    EvaluateFiles(result_, {dir_ + "/missing.ply"}, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), dir_ + "/missing.ply");
  }
  std::vector<Vertex> labels;
  for (const Vertex& v : TruthVertices()) labels.push_back({v.x, v.y, v.z, {v.ints[0], 0}});
  WriteResult(labels, nullptr);
  std::ofstream(result_ + "/report.json") << "{ not json";
  try {
    EvaluateFiles(result_, {truth_ply_}, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), result_ + "/report.json");
  }
}

// The command itself, when the executable has been built.
TEST_F(eval_files, CommandLine) {
  if (!fs::exists(SCAN2BIM_BINARY)) GTEST_SKIP() << "scan2bim not built: " << SCAN2BIM_BINARY;
  std::vector<Vertex> labels;
  for (const Vertex& v : TruthVertices()) labels.push_back({v.x, v.y, v.z, {v.ints[0], v.ints[2]}});
  WriteResult(labels, nullptr);
  const std::string out = dir_ + "/cli.json";
  std::string cmd = std::string("'") + SCAN2BIM_BINARY + "' evaluate '" + result_ + "' --truth '" +
                    truth_ply_ + "' -o '" + out + "' --wall-buffer-m 0.05 > '" + dir_ +
                    "/stdout.txt' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(out);
  json ev = json::parse(in);
  EXPECT_DOUBLE_EQ(ev["points"]["overall_accuracy"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(ev["options"]["wall_buffer_m"].get<double>(), 0.05);
  std::ifstream so(dir_ + "/stdout.txt");
  std::string text((std::istreambuf_iterator<char>(so)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("overall accuracy 100.0%"), std::string::npos) << text;

  labels.pop_back();
  WriteResult(labels, nullptr);
  cmd = std::string("'") + SCAN2BIM_BINARY + "' evaluate '" + result_ + "' --truth '" + truth_ply_ +
        "' > '" + dir_ + "/stderr.txt' 2>&1";
  EXPECT_NE(std::system(cmd.c_str()), 0);
  std::ifstream se(dir_ + "/stderr.txt");
  std::string err((std::istreambuf_iterator<char>(se)), std::istreambuf_iterator<char>());
  EXPECT_NE(err.find("labels.ply"), std::string::npos) << err;
}

}  // namespace
}  // namespace scan2bim::eval
