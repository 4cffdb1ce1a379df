#include "cli_options.h"

#include <iostream>

#include "scan2bim/core/error.h"
#include "scan2bim/core/log.h"

namespace scan2bim::app {

std::string FlagName(const std::string& option_name) {
  std::string s = option_name;
  for (char& c : s)
    if (c == '_') c = '-';
  return s;
}

void AddCommonFlags(po::options_description* desc) {
  desc->add_options()("help,h", "show this help")("verbose,v", "more messages")("quiet,q",
                                                                                "only errors");
}

bool ParseCommandLine(const std::string& command, const std::string& usage,
                      const std::vector<std::string>& args, const po::options_description& desc,
                      const po::positional_options_description& positional, po::variables_map* vm) {
  try {
    po::store(po::command_line_parser(args).options(desc).positional(positional).run(), *vm);
    if (vm->count("help")) {
      std::cout << "usage: scan2bim " << command << " " << usage << "\n\n" << desc << "\n";
      return false;
    }
    po::notify(*vm);
  } catch (const po::error& e) {
    throw Error(command, "", std::string(e.what()) + " (see scan2bim " + command + " --help)");
  }
  if (vm->count("quiet")) SetLogLevel(LogLevel::kQuiet);
  if (vm->count("verbose")) SetLogLevel(LogLevel::kVerbose);
  return true;
}

}  // namespace scan2bim::app
