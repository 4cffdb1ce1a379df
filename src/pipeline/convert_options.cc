#include <set>
#include <sstream>

#include "scan2bim/core/error.h"
#include "scan2bim/core/options.h"
#include "scan2bim/pipeline/convert.h"

namespace scan2bim {

void OutputOptions::Check() const {
  std::stringstream ss(formats);
  std::string f;
  static const std::set<std::string> known = {"obj", "glb", "gltf", "om",   "ifc",
                                              "ply", "las", "svg",  "html", "json"};
  while (std::getline(ss, f, ',')) {
    if (!known.count(f))
      throw Error("output", "", "unknown output format '" + f + "' in --formats");
  }
}

void ConvertOptions::Check() const {
  read.Check();
  frame.Check();
  origins.Check();
  preprocess.Check();
  planes.Check();
  classify.Check();
  openings.Check();
  rooms.Check();
  model.Check();
  output.Check();
}

nlohmann::json ConvertOptions::ToJson() const {
  nlohmann::json j = nlohmann::json::object();
  const_cast<ConvertOptions*>(this)->VisitSections(
      [&](const char* name, const auto& section) { j[name] = OptionsToJson(section); });
  return j;
}

void ConvertOptions::FromJson(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object()) throw Error("options", source, "options must be a JSON object");
  // Accept both {"voxel_size_m": ..} and {"preprocess": {"voxel_size_m": ..}}.
  nlohmann::json flat = nlohmann::json::object();
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it->is_object()) {
      for (auto jt = it->begin(); jt != it->end(); ++jt) flat[jt.key()] = jt.value();
    } else {
      flat[it.key()] = it.value();
    }
  }
  std::set<std::string> used;
  VisitSections([&](const char*, auto& section) {
    auto read = [&](const char* name, auto& value, const Range&, const char*) {
      auto f = flat.find(name);
      if (f == flat.end()) return;
      used.insert(name);
      try {
        value = f->template get<std::decay_t<decltype(value)>>();
      } catch (const nlohmann::json::exception&) {
        throw Error("options", source, std::string("wrong type for option '") + name + "'");
      }
    };
    VisitOptions(section, read);
  });
  for (auto it = flat.begin(); it != flat.end(); ++it)
    if (!used.count(it.key())) throw Error("options", source, "unknown option '" + it.key() + "'");
}

}  // namespace scan2bim
