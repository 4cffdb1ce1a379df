// scan2bim convert INPUT -o OUTDIR [options]
#include <iostream>

#include "convert_flags.h"
#include "scan2bim/batch/config.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/log.h"
#include "scan2bim/pipeline/convert.h"
#include "scan2bim/pipeline/split.h"

namespace scan2bim::app {

void ApplyConfigFiles(const Args& args, ConvertOptions* options) {
  const std::string eq = "--config=";
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--config" && i + 1 < args.size()) {
      batch::LoadConvertConfig(args[++i], options);
    } else if (args[i].compare(0, eq.size(), eq) == 0) {
      batch::LoadConvertConfig(args[i].substr(eq.size()), options);
    }
  }
}

void RegisterConvertOptions(ConvertOptions* options, po::options_description* desc) {
  options->VisitSections(
      [&](const char* name, auto& section) { RegisterOptions(name, &section, desc); });
}

std::string OptionReferenceMarkdown(const ConvertOptions& options) {
  std::string s;
  const_cast<ConvertOptions&>(options).VisitSections([&](const char* name, const auto& section) {
    s += std::string(s.empty() ? "" : "\n") + "## " + name + "\n\n" +
         OptionRowsMarkdown(OptionRows(section));
  });
  return s;
}

void AddPrintOptionsFlag(po::options_description* desc) {
  desc->add_options()("print-options", po::value<std::string>()->implicit_value("json"),
                      "print the resolved convert options and exit: as JSON, or with =markdown "
                      "one table per stage (option, default, unit, range, help; the defaults "
                      "unless --config or flags change them)");
}

void PrintConvertOptions(const std::string& command, const std::string& form,
                         const ConvertOptions& options) {
  if (form == "json") {
    std::cout << options.ToJson().dump(2) << "\n";
  } else if (form == "markdown") {
    std::cout << OptionReferenceMarkdown(options);
  } else {
    throw Error(command, "", "--print-options takes json or markdown, not '" + form + "'");
  }
}

int RunConvert(const Args& args) {
  ConvertOptions options;
  ApplyConfigFiles(args, &options);
  std::string input, out_dir;
  double max_memory_gb = 0;
  po::options_description desc("convert");
  AddCommonFlags(&desc);
  desc.add_options()("input", po::value<std::string>(&input), "input point cloud")(
      "output,o", po::value<std::string>(&out_dir), "output directory")(
      "config", po::value<std::vector<std::string>>(),
      "JSON or YAML file with options (flags override it)")(
      "max-memory-gb", po::value<double>(&max_memory_gb)->default_value(0),
      "memory limit (GB; 0 = none): refused before work starts when the input's estimated need "
      "is larger (then split it)");
  AddPrintOptionsFlag(&desc);
  RegisterConvertOptions(&options, &desc);
  po::positional_options_description pos;
  pos.add("input", 1);
  po::variables_map vm;
  if (!ParseCommandLine("convert", "INPUT -o OUTDIR [options]", args, desc, pos, &vm)) return 0;
  if (vm.count("print-options")) {
    PrintConvertOptions("convert", vm["print-options"].as<std::string>(), options);
    return 0;
  }
  if (input.empty())
    throw Error("convert", "", "no input file given (see scan2bim convert --help)");
  if (out_dir.empty()) throw Error("convert", input, "no output directory given (-o OUTDIR)");
  if (max_memory_gb < 0) throw Error("convert", "", "--max-memory-gb must be >= 0 (0: no limit)");
  CheckConvertMemory(input, options.read, max_memory_gb);
  ConvertResult r = ConvertFile(input, out_dir, options);
  size_t counts[kNumPointClasses] = {};
  for (const Plane& p : r.model.planes) ++counts[static_cast<int>(p.cls)];
  double total = 0;
  for (const auto& t : r.timings) total += t.seconds;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%zu planes: %zu floor, %zu ceiling, %zu wall, %zu other (%.1f s)",
                r.model.planes.size(), counts[1], counts[2], counts[3], counts[0], total);
  LogInfo(buf);
  LogInfo("outputs in " + out_dir);
  return 0;
}

}  // namespace scan2bim::app
