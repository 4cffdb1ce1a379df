// The values an option accepts, written beside its name in the options
// struct's Visit(): v("plane_max_angle_deg", max_angle_deg, Gt(0).Le(90), "...").
// The same Range checks the value (Check()), documents it (--help,
// --print-options=markdown, docs/) and names it in the error.
#pragma once

#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace scan2bim {

class Range {
 public:
  Range() = default;  // any value

  // Bounds; chain them for an interval: Ge(0).Lt(90) is [0, 90).
  Range Gt(double x) const { return WithLow(x, true); }
  Range Ge(double x) const { return WithLow(x, false); }
  Range Lt(double x) const { return WithHigh(x, true); }
  Range Le(double x) const { return WithHigh(x, false); }
  // A small set of allowed numbers or words.
  static Range OneOf(std::initializer_list<double> values);
  static Range OneOf(std::initializer_list<const char*> words);

  bool Any() const { return !low_ && !high_ && values_.empty() && words_.empty(); }
  // False for NaN whenever there is a bound.
  bool Contains(double x) const;
  bool Contains(const std::string& word) const;
  // "> 0", "[0, 90)", "6, 18, 26", "auto, m, cm, mm"; empty for any value.
  std::string Text() const;
  // "> 0", "in [0, 90)", "one of 6, 18, 26": what a value must be.
  std::string Rule() const;

 private:
  Range WithLow(double x, bool open) const;
  Range WithHigh(double x, bool open) const;
  std::optional<double> low_, high_;
  bool low_open_ = false, high_open_ = false;
  std::vector<double> values_;
  std::vector<std::string> words_;
};

// Upper bound of options that must be finite: Gt(0).Lt(kInfinity) is (0, inf).
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

inline Range Gt(double x) { return Range().Gt(x); }
inline Range Ge(double x) { return Range().Ge(x); }
inline Range Lt(double x) { return Range().Lt(x); }
inline Range Le(double x) { return Range().Le(x); }
inline Range OneOf(std::initializer_list<double> values) { return Range::OneOf(values); }
inline Range OneOf(std::initializer_list<const char*> words) { return Range::OneOf(words); }

// The unit an option's name ends in: "_m" -> "m", "_deg" -> "deg", "_m2" ->
// "m2", "_per_m2" -> "1/m2", "_s" -> "s", "_px" -> "px"; "" for counts,
// ratios and words.
std::string OptionUnit(const std::string& name);

// "%g" of a number, as the CLI prints defaults (0.003, not 0.0030000000000000001).
std::string OptionNumberText(double x);

}  // namespace scan2bim
