#include "scan2bim/core/options.h"

#include <cstdio>

#include "scan2bim/core/error.h"

namespace scan2bim {
namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// "a, b, c" of a list of texts.
template <class T, class F>
std::string Join(const std::vector<T>& items, F text) {
  std::string s;
  for (const T& item : items) s += (s.empty() ? "" : ", ") + text(item);
  return s;
}

std::string Escaped(const std::string& cell) {
  std::string s;
  for (char c : cell) s += c == '|' ? std::string("\\|") : std::string(1, c);
  return s;
}

}  // namespace

Range Range::OneOf(std::initializer_list<double> values) {
  Range r;
  r.values_ = values;
  return r;
}

Range Range::OneOf(std::initializer_list<const char*> words) {
  Range r;
  for (const char* w : words) r.words_.push_back(w);
  return r;
}

Range Range::WithLow(double x, bool open) const {
  Range r = *this;
  r.low_ = x;
  r.low_open_ = open;
  return r;
}

Range Range::WithHigh(double x, bool open) const {
  Range r = *this;
  r.high_ = x;
  r.high_open_ = open;
  return r;
}

bool Range::Contains(double x) const {
  if (!words_.empty()) return false;
  if (!values_.empty()) {
    for (double v : values_)
      if (x == v) return true;
    return false;
  }
  if (low_ && !(low_open_ ? x > *low_ : x >= *low_)) return false;
  if (high_ && !(high_open_ ? x < *high_ : x <= *high_)) return false;
  return true;
}

bool Range::Contains(const std::string& word) const {
  if (words_.empty()) return Any();
  for (const std::string& w : words_)
    if (word == w) return true;
  return false;
}

std::string Range::Text() const {
  if (!values_.empty()) return Join(values_, OptionNumberText);
  if (!words_.empty())
    return Join(words_, [](const std::string& w) { return w.empty() ? "\"\"" : w; });
  if (low_ && high_)
    return (low_open_ ? "(" : "[") + OptionNumberText(*low_) + ", " + OptionNumberText(*high_) +
           (high_open_ ? ")" : "]");
  if (low_) return (low_open_ ? "> " : ">= ") + OptionNumberText(*low_);
  if (high_) return (high_open_ ? "< " : "<= ") + OptionNumberText(*high_);
  return "";
}

std::string OptionUnit(const std::string& name) {
  static const std::pair<const char*, const char*> kSuffixes[] = {
      {"_per_m2", "1/m2"}, {"_m2", "m2"}, {"_m", "m"}, {"_deg", "deg"}, {"_s", "s"}, {"_px", "px"}};
  for (const auto& [suffix, unit] : kSuffixes)
    if (EndsWith(name, suffix)) return unit;
  return "";
}

std::string OptionNumberText(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  return text;
}

std::string Range::Rule() const {
  std::string text = Text();
  if (!values_.empty() || !words_.empty()) return "one of " + text;
  if (low_ && high_) return "in " + text;
  return text;
}

void ThrowOutOfRange(const std::string& stage, const std::string& name, const std::string& value,
                     const Range& range) {
  throw Error(stage, "", name + " = " + value + ": must be " + range.Rule());
}

std::string OptionRowsMarkdown(const std::vector<OptionRow>& rows) {
  std::string s = "| option | default | unit | range | help |\n|---|---|---|---|---|\n";
  for (const OptionRow& r : rows) {
    std::string def = r.default_value.empty() ? "" : "`" + r.default_value + "`";
    s += "| `" + r.name + "` | " + Escaped(def) + " | " + r.unit + " | " + Escaped(r.range) +
         " | " + Escaped(r.help) + " |\n";
  }
  return s;
}

}  // namespace scan2bim
