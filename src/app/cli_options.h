// Command-line plumbing shared by the subcommands: options structs are
// registered through their Visit() so that names, defaults, ranges and help
// live in the struct alone.
#pragma once

#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scan2bim/core/options.h"

namespace scan2bim::app {

namespace po = boost::program_options;

// "voxel_size_m" -> "voxel-size-m"
std::string FlagName(const std::string& option_name);

// Adds one --flag per field of an options struct, with its current value as
// default and its help text, followed by its range.
class ProgramOptionsRegistrar {
 public:
  explicit ProgramOptionsRegistrar(po::options_description* desc) : desc_(desc) {}
  template <class T>
  void operator()(const char* name, T& value, const Range& range, const char* help) {
    desc_->add_options()(FlagName(name).c_str(), po::value<T>(&value)->default_value(value),
                         Help(range, help).c_str());
  }
  void operator()(const char* name, double& value, const Range& range, const char* help) {
    desc_->add_options()(FlagName(name).c_str(),
                         po::value<double>(&value)->default_value(value, OptionNumberText(value)),
                         Help(range, help).c_str());
  }
  void operator()(const char* name, bool& value, const Range&, const char* help) {
    desc_->add_options()(FlagName(name).c_str(),
                         po::value<bool>(&value)->default_value(value)->implicit_value(true), help);
  }

 private:
  // "help (must be > 0)"
  static std::string Help(const Range& range, const char* help) {
    return range.Any() ? std::string(help) : std::string(help) + " (must be " + range.Rule() + ")";
  }
  po::options_description* desc_;
};

template <class Options>
void RegisterOptions(const char* caption, Options* options, po::options_description* all) {
  po::options_description group(caption);
  VisitOptions(*options, ProgramOptionsRegistrar(&group));
  all->add(group);
}

// Common flags of every command: -h/--help, -v/--verbose, -q/--quiet.
void AddCommonFlags(po::options_description* desc);

// Parses args (without program and command name). Returns false after
// printing help when --help was given. Applies -v/-q. Throws
// Error("cli", "", cause) on bad flags.
bool ParseCommandLine(const std::string& command, const std::string& usage,
                      const std::vector<std::string>& args, const po::options_description& desc,
                      const po::positional_options_description& positional, po::variables_map* vm);

}  // namespace scan2bim::app
