// Convert options: each option's one definition (Visit entry with a Range)
// drives Check(), the JSON echo and the config keys.
#include "scan2bim/core/options.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "scan2bim/core/error.h"
#include "scan2bim/pipeline/convert.h"

namespace scan2bim {
namespace {

struct Option {
  std::string section, name;
  Range range;
};

std::vector<Option> AllOptions() {
  std::vector<Option> all;
  ConvertOptions o;
  o.VisitSections([&](const char* section, auto& options) {
    VisitOptions(options, [&](const char* name, auto&, const Range& range, const char*) {
      all.push_back({section, name, range});
    });
  });
  return all;
}

// Sets option `name` of a default ConvertOptions to `x` (numbers) or `word`.
ConvertOptions With(const std::string& name, double x, const std::string& word) {
  ConvertOptions o;
  o.VisitSections([&](const char*, auto& options) {
    VisitOptions(options, [&](const char* n, auto& value, const Range&, const char*) {
      using T = std::decay_t<decltype(value)>;
      if (name != n) return;
      if constexpr (std::is_same_v<T, std::string>) {
        value = word;
      } else if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
        value = static_cast<T>(x);
      }
    });
  });
  return o;
}

TEST(ConvertOptions, DefaultsPassAndNamesAreUnique) {
  EXPECT_NO_THROW(ConvertOptions().Check());
  std::set<std::string> names;
  for (const Option& o : AllOptions()) EXPECT_TRUE(names.insert(o.name).second) << o.name;
  EXPECT_GT(names.size(), 100u);
}

TEST(ConvertOptions, EveryRangeIsCheckedAndTheErrorNamesOptionValueAndRange) {
  int bounded = 0;
  for (const Option& opt : AllOptions()) {
    if (opt.range.Any()) continue;
    ++bounded;
    int rejected = 0;
    for (double x : {-1e6, -1.0, 0.0, 1e6}) {
      if (opt.range.Contains(x)) continue;
      ConvertOptions o = With(opt.name, x, "no-such-value");
      try {
        o.Check();
        ADD_FAILURE() << opt.name << " = " << x << " passed Check()";
      } catch (const Error& e) {
        EXPECT_EQ(e.cause().rfind(opt.name + " = ", 0), 0u) << e.what();
        EXPECT_NE(e.cause().find(opt.range.Text()), std::string::npos) << e.what();
        ++rejected;
      }
    }
    EXPECT_GT(rejected, 0) << opt.name << " " << opt.range.Text();
  }
  EXPECT_GT(bounded, 100);
}

TEST(ConvertOptions, JsonEchoReadsBack) {
  ConvertOptions o = With("voxel_size_m", 0.03, "");
  ConvertOptions back;
  back.FromJson(o.ToJson(), "test");
  EXPECT_EQ(back.preprocess.voxel_size_m, 0.03);
  EXPECT_EQ(back.ToJson(), o.ToJson());
}

}  // namespace
}  // namespace scan2bim
