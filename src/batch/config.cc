#include "scan2bim/batch/config.h"

#include <cctype>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <type_traits>

#include "scan2bim/core/error.h"
#include "scan2bim/core/options.h"

#ifdef SCAN2BIM_WITH_YAML
#include <yaml-cpp/yaml.h>
#endif

namespace scan2bim::batch {
namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool IsYamlName(const std::string& path) {
  std::string lower = path;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return EndsWith(lower, ".yaml") || EndsWith(lower, ".yml");
}

std::string FlagName(const char* name) {
  std::string s = name;
  for (char& c : s)
    if (c == '_') c = '-';
  return s;
}

#ifdef SCAN2BIM_WITH_YAML
enum class Kind { kBool, kSigned, kUnsigned, kFloat, kString };

// Kind of every option by name: YAML scalars are untyped text, so each is
// converted by the type of the field it names.
std::map<std::string, Kind> OptionKinds(ConvertOptions* options) {
  std::map<std::string, Kind> kinds;
  options->VisitSections([&](const char*, auto& section) {
    auto collect = [&](const char* name, auto& value, const Range&, const char*) {
      using T = std::decay_t<decltype(value)>;
      if constexpr (std::is_same_v<T, bool>) {
        kinds[name] = Kind::kBool;
      } else if constexpr (std::is_integral_v<T> && std::is_signed_v<T>) {
        kinds[name] = Kind::kSigned;
      } else if constexpr (std::is_integral_v<T>) {
        kinds[name] = Kind::kUnsigned;
      } else if constexpr (std::is_floating_point_v<T>) {
        kinds[name] = Kind::kFloat;
      } else {
        kinds[name] = Kind::kString;
      }
    };
    VisitOptions(section, collect);
  });
  return kinds;
}

nlohmann::json Scalar(const YAML::Node& node, const std::string& name,
                      const std::map<std::string, Kind>& kinds, const std::string& source) {
  auto it = kinds.find(name);
  if (!node.IsScalar()) throw Error("options", source, "wrong type for option '" + name + "'");
  // Unknown names are passed on as text so that FromJson reports them.
  if (it == kinds.end()) return node.as<std::string>();
  try {
    switch (it->second) {
      case Kind::kBool:
        return node.as<bool>();
      case Kind::kSigned:
        return node.as<int64_t>();
      case Kind::kUnsigned:
        return node.as<uint64_t>();
      case Kind::kFloat:
        return node.as<double>();
      case Kind::kString:
        return node.as<std::string>();
    }
  } catch (const YAML::Exception&) {
  }
  throw Error("options", source, "wrong type for option '" + name + "'");
}

// An option or section name: YAML allows sequences and maps as keys ("? [a]"),
// whose as<std::string>() throws YAML::BadConversion (found by fuzz_config_yaml).
std::string KeyName(const YAML::Node& key, const std::string& source) {
  if (!key.IsScalar()) throw Error("options", source, "option names must be plain words");
  return key.as<std::string>();
}

nlohmann::json YamlToJson(const std::string& text, const std::string& source,
                          ConvertOptions* options) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error("options", source, std::string("invalid YAML: ") + e.what());
  }
  if (root.IsNull()) return nlohmann::json::object();  // an empty file sets nothing
  if (!root.IsMap()) throw Error("options", source, "options must be a YAML mapping");
  auto kinds = OptionKinds(options);
  nlohmann::json j = nlohmann::json::object();
  for (const auto& kv : root) {
    std::string key = KeyName(kv.first, source);
    if (kv.second.IsMap()) {  // a stage section
      nlohmann::json& section = j[key] = nlohmann::json::object();
      for (const auto& inner : kv.second) {
        std::string name = KeyName(inner.first, source);
        section[name] = Scalar(inner.second, name, kinds, source);
      }
    } else {
      j[key] = Scalar(kv.second, key, kinds, source);
    }
  }
  return j;
}
#endif

}  // namespace

bool YamlConfigSupported() {
#ifdef SCAN2BIM_WITH_YAML
  return true;
#else
  return false;
#endif
}

void LoadConvertConfig(const std::string& path, ConvertOptions* options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("options", path, "cannot open config file");
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j;
  if (IsYamlName(path)) {
#ifdef SCAN2BIM_WITH_YAML
    j = YamlToJson(text.str(), path, options);
#else
    throw Error("options", path, "YAML config files need a build with yaml-cpp; use JSON");
#endif
  } else {
    try {
      j = nlohmann::json::parse(text.str());
    } catch (const nlohmann::json::exception& e) {
      throw Error("options", path,
                  std::string("invalid JSON (YAML files must end in .yaml or .yml): ") + e.what());
    }
  }
  options->FromJson(j, path);
}

std::vector<std::string> OptionFlags(const ConvertOptions& options) {
  std::vector<std::string> flags;
  const_cast<ConvertOptions&>(options).VisitSections([&](const char*, auto& section) {
    auto write = [&](const char* name, const auto& value, const Range&, const char*) {
      using T = std::decay_t<decltype(value)>;
      std::string text;
      if constexpr (std::is_same_v<T, bool>) {
        text = value ? "true" : "false";
      } else if constexpr (std::is_floating_point_v<T>) {
        char buf[40];
        std::snprintf(buf, sizeof buf, "%.17g", static_cast<double>(value));  // round-trips
        text = buf;
      } else if constexpr (std::is_integral_v<T>) {
        text = std::to_string(value);
      } else {
        text = value;
      }
      flags.push_back("--" + FlagName(name) + "=" + text);
    };
    VisitOptions(section, write);
  });
  return flags;
}

}  // namespace scan2bim::batch
