// The subcommands of the scan2bim executable. Each takes the arguments after
// its name and returns the process exit code; errors are thrown as Error.
#pragma once

#include <string>
#include <vector>

namespace scan2bim::app {

using Args = std::vector<std::string>;

int RunConvert(const Args& args);
int RunInfo(const Args& args);
int RunSimulate(const Args& args);
int RunEvaluate(const Args& args);
int RunRegister(const Args& args);
int RunRefineOpenings(const Args& args);
int RunCapture(const Args& args);
int RunBatch(const Args& args);
int RunSplit(const Args& args);
int RunMerge(const Args& args);

}  // namespace scan2bim::app
