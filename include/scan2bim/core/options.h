// How options are defined once and reused by the CLI, config files, the
// report and the checks.
//
// Every options struct has fields with defaults and a member
//   template <class V> void Visit(V& v) {
//     v("voxel_size_m", voxel_size_m, Gt(0), "voxel grid cell size (metres)"); ... }
// listing each option once: name, field (its initialiser is the default),
// accepted Range (optional: omit it for any value), one-line help. The unit
// is the name's suffix (OptionUnit). Names are globally unique, snake_case;
// the CLI spells them with dashes (--voxel-size-m). Visitors are called as
// f(name, field, range, help): pass them through VisitOptions(), which
// supplies the any-value Range where an entry has none.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "scan2bim/core/option_range.h"

namespace scan2bim {

// Lets Visit() entries omit the range; forwards every entry to f as
// f(name, field, range, help).
template <class F>
class OptionVisitor {
 public:
  explicit OptionVisitor(F& f) : f_(f) {}
  template <class T>
  void operator()(const char* name, T& value, const char* help) {
    f_(name, value, Range(), help);
  }
  template <class T>
  void operator()(const char* name, T& value, const Range& range, const char* help) {
    f_(name, value, range, help);
  }

 private:
  F& f_;
};

template <class Options, class F>
void VisitOptions(Options& options, F&& f) {
  OptionVisitor<std::remove_reference_t<F>> v(f);
  options.Visit(v);
}

// Visit() only reads fields through these visitors.
template <class Options, class F>
void VisitOptions(const Options& options, F&& f) {
  VisitOptions(const_cast<Options&>(options), std::forward<F>(f));
}

// The text of a value as --print-options=markdown and the range errors show it.
template <class T>
std::string OptionValueText(const T& value) {
  if constexpr (std::is_same_v<T, bool>) {
    return value ? "true" : "false";
  } else if constexpr (std::is_floating_point_v<T>) {
    return OptionNumberText(value);
  } else if constexpr (std::is_arithmetic_v<T>) {
    return std::to_string(value);
  } else {
    return value;
  }
}

// Error(stage, "", "<name> = <value>: must be <range>").
[[noreturn]] void ThrowOutOfRange(const std::string& stage, const std::string& name,
                                  const std::string& value, const Range& range);

// The range checks of Check(): throws ThrowOutOfRange for the first field
// outside its Range. Cross-field rules stay hand-written in Check().
template <class Options>
void CheckOptionRanges(const std::string& stage, const Options& options) {
  VisitOptions(options, [&](const char* name, const auto& value, const Range& range, const char*) {
    using T = std::decay_t<decltype(value)>;
    if (range.Any()) return;
    bool ok = true;
    if constexpr (std::is_same_v<T, std::string>) {
      ok = range.Contains(value);
    } else if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      ok = range.Contains(static_cast<double>(value));
    }
    if (!ok) ThrowOutOfRange(stage, name, OptionValueText(value), range);
  });
}

// One row of the option reference (--print-options=markdown, docs/).
struct OptionRow {
  std::string name, default_value, unit, range, help;
};

template <class Options>
std::vector<OptionRow> OptionRows(const Options& options) {
  std::vector<OptionRow> rows;
  VisitOptions(
      options, [&](const char* name, const auto& value, const Range& range, const char* help) {
        rows.push_back({name, OptionValueText(value), OptionUnit(name), range.Text(), help});
      });
  return rows;
}

// The rows as a Markdown table: option, default, unit, range, help.
std::string OptionRowsMarkdown(const std::vector<OptionRow>& rows);

// Writes the current values of an options struct into a JSON object.
class JsonOptionWriter {
 public:
  explicit JsonOptionWriter(nlohmann::json* out) : out_(out) {}
  template <class T>
  void operator()(const char* name, const T& value, const Range&, const char* /*help*/) {
    (*out_)[name] = value;
  }

 private:
  nlohmann::json* out_;
};

// Reads values present in a JSON object into an options struct; unknown keys
// are left for the caller to report.
class JsonOptionReader {
 public:
  explicit JsonOptionReader(const nlohmann::json& in) : in_(in) {}
  template <class T>
  void operator()(const char* name, T& value, const Range&, const char* /*help*/) {
    auto it = in_.find(name);
    if (it != in_.end()) value = it->template get<T>();
  }

 private:
  const nlohmann::json& in_;
};

template <class Options>
nlohmann::json OptionsToJson(const Options& options) {
  nlohmann::json j = nlohmann::json::object();
  VisitOptions(options, JsonOptionWriter(&j));
  return j;
}

}  // namespace scan2bim
