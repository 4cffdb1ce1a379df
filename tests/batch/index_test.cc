// index.html of a batch run, from a summary and result directories.
#include "scan2bim/batch/index.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "test_util.h"
#include "xml_check.h"

namespace scan2bim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

TEST(batch_index, RowsWithStatusCountsReportAndPlanLinks) {
  const std::string root = testing::TempDir("batch_index");
  fs::create_directories(root + "/out/f1/lobby");
  std::ofstream(root + "/out/f1/lobby/report.json")
      << R"({"element_counts": {"wall": 4, "door": 1}})";
  std::ofstream(root + "/out/f1/lobby/report.html") << "<html></html>";
  for (const char* f : {"floorplan_1.svg", "floorplan_0.svg"})
    std::ofstream(root + "/out/f1/lobby/" + f) << "<svg/>";
  json summary = {{"counts", {{"total", 2}, {"converted", 1}, {"failed", 1}, {"skipped", 0}}},
                  {"inputs",
                   {{{"input", "site/f1/lobby.ply"},
                     {"output", root + "/out/f1/lobby"},
                     {"status", "converted"}},
                    {{"input", "site/<bad>&.pcd"},
                     {"output", root + "/out/bad"},
                     {"status", "failed"},
                     {"reason", "read: truncated <data>"}}}}};
  batch::WriteBatchIndex(summary, root + "/out/index.html");
  std::ifstream in(root + "/out/index.html");
  const std::string html((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(testing::XmlProblem(html, true), "");
  EXPECT_NE(html.find("1 converted, 0 up to date, 1 failed of 2"), std::string::npos);
  EXPECT_NE(html.find("<td>site/f1/lobby.ply</td><td class=\"converted\">converted</td>"),
            std::string::npos);
  EXPECT_NE(html.find("4 wall"), std::string::npos);
  EXPECT_NE(html.find("1 door"), std::string::npos);
  EXPECT_NE(html.find("<a href=\"f1/lobby/report.html\">report</a>"), std::string::npos);
  // Plans in storey order, as thumbnails linking to themselves.
  const size_t p0 = html.find("<img class=\"thumb\" src=\"f1/lobby/floorplan_0.svg\"");
  const size_t p1 = html.find("<img class=\"thumb\" src=\"f1/lobby/floorplan_1.svg\"");
  ASSERT_NE(p0, std::string::npos);
  EXPECT_LT(p0, p1);
  EXPECT_NE(html.find("site/&lt;bad&gt;&amp;.pcd"), std::string::npos);
  EXPECT_NE(html.find("read: truncated &lt;data&gt;"), std::string::npos);
}

}  // namespace
}  // namespace scan2bim
