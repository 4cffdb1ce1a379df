// core/options.h: one definition per option (name, field, range, help) serves
// the checks, the reference table and the JSON echo.
#include "scan2bim/core/options.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "scan2bim/core/error.h"

namespace scan2bim {
namespace {

struct DemoOptions {
  double cell_m = 0.25;
  double share = 0.5;
  int connectivity = 6;
  std::string mode = "auto";
  bool enabled = true;
  double offset_m = -1.0;
  template <class V>
  void Visit(V& v) {
    v("demo_cell_m", cell_m, Gt(0), "grid cell (metres)");
    v("demo_share", share, Gt(0).Le(1), "share of points");
    v("demo_connectivity", connectivity, OneOf({6, 18, 26}), "voxel neighbours");
    v("demo_mode", mode, OneOf({"auto", "fast"}), "mode");
    v("demo_enabled", enabled, "switch");
    v("demo_offset_m", offset_m, "any value; < 0 = auto");
  }
};

std::string CheckCause(const DemoOptions& o) {
  try {
    CheckOptionRanges("demo", o);
  } catch (const Error& e) {
    EXPECT_EQ(e.stage(), "demo");
    return e.cause();
  }
  return "";
}

TEST(OptionRange, BoundsAndSets) {
  EXPECT_TRUE(Range().Any());
  EXPECT_TRUE(Range().Contains(-1e9));
  EXPECT_FALSE(Gt(0).Contains(0));
  EXPECT_TRUE(Ge(0).Contains(0));
  EXPECT_FALSE(Gt(0).Le(90).Contains(90.5));
  EXPECT_TRUE(Gt(0).Le(90).Contains(90));
  EXPECT_FALSE(Ge(0).Lt(90).Contains(90));
  EXPECT_FALSE(Ge(0).Contains(std::nan("")));  // NaN is in no bounded range
  EXPECT_TRUE(Gt(0).Contains(INFINITY));
  EXPECT_FALSE(Gt(0).Lt(kInfinity).Contains(INFINITY));
  EXPECT_TRUE(OneOf({6, 18, 26}).Contains(18));
  EXPECT_FALSE(OneOf({6, 18, 26}).Contains(8));
  EXPECT_TRUE(OneOf({"", "open"}).Contains(std::string()));
  EXPECT_FALSE(OneOf({"auto", "x"}).Contains(std::string("y")));
}

TEST(OptionRange, TextAndRule) {
  EXPECT_EQ(Gt(0).Text(), "> 0");
  EXPECT_EQ(Ge(0.01).Le(1).Text(), "[0.01, 1]");
  EXPECT_EQ(Gt(0).Lt(90).Rule(), "in (0, 90)");
  EXPECT_EQ(Gt(0).Lt(kInfinity).Text(), "(0, inf)");
  EXPECT_EQ(Le(31).Rule(), "<= 31");
  EXPECT_EQ(OneOf({6, 18, 26}).Rule(), "one of 6, 18, 26");
  EXPECT_EQ(OneOf({"", "open"}).Text(), "\"\", open");
  EXPECT_EQ(Range().Text(), "");
}

TEST(OptionRange, UnitIsTheNameSuffix) {
  EXPECT_EQ(OptionUnit("voxel_size_m"), "m");
  EXPECT_EQ(OptionUnit("min_slab_area_m2"), "m2");
  EXPECT_EQ(OptionUnit("range_noise_per_m2"), "1/m2");
  EXPECT_EQ(OptionUnit("merge_angle_deg"), "deg");
  EXPECT_EQ(OptionUnit("timeout_s"), "s");
  EXPECT_EQ(OptionUnit("capture_fx_px"), "px");
  EXPECT_EQ(OptionUnit("plane_min_points"), "");
  EXPECT_EQ(OptionUnit("merge_band_share"), "");
}

TEST(CheckOptionRanges, NamesTheOptionTheValueAndTheRange) {
  DemoOptions o;
  EXPECT_EQ(CheckCause(o), "");
  o.share = 1.5;
  EXPECT_EQ(CheckCause(o), "demo_share = 1.5: must be in (0, 1]");
  o = DemoOptions();
  o.cell_m = 0;
  EXPECT_EQ(CheckCause(o), "demo_cell_m = 0: must be > 0");
  o = DemoOptions();
  o.connectivity = 8;
  EXPECT_EQ(CheckCause(o), "demo_connectivity = 8: must be one of 6, 18, 26");
  o = DemoOptions();
  o.mode = "slow";
  EXPECT_EQ(CheckCause(o), "demo_mode = slow: must be one of auto, fast");
  o = DemoOptions();
  o.offset_m = -123;  // no range
  EXPECT_EQ(CheckCause(o), "");
}

TEST(OptionRows, OneRowPerOptionWithDefaultUnitRangeAndHelp) {
  auto rows = OptionRows(DemoOptions());
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[0].name, "demo_cell_m");
  EXPECT_EQ(rows[0].default_value, "0.25");
  EXPECT_EQ(rows[0].unit, "m");
  EXPECT_EQ(rows[0].range, "> 0");
  EXPECT_EQ(rows[0].help, "grid cell (metres)");
  EXPECT_EQ(rows[4].default_value, "true");
  std::string md = OptionRowsMarkdown(rows);
  EXPECT_NE(md.find("| `demo_share` | `0.5` |  | (0, 1] | share of points |"), std::string::npos)
      << md;
}

TEST(OptionsToJson, EchoesEveryValue) {
  nlohmann::json j = OptionsToJson(DemoOptions());
  EXPECT_EQ(j.size(), 6u);
  EXPECT_EQ(j["demo_connectivity"], 6);
  EXPECT_EQ(j["demo_mode"], "auto");
}

}  // namespace
}  // namespace scan2bim
