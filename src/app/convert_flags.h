// The convert options on the command line, shared by convert and batch.
#pragma once

#include "cli_options.h"
#include "commands.h"
#include "scan2bim/pipeline/convert.h"

namespace scan2bim::app {

// One --flag per convert option, grouped by stage.
void RegisterConvertOptions(ConvertOptions* options, po::options_description* desc);

// "## <stage>" and a Markdown table of its options (OptionRows) per stage, in
// pipeline order: `convert --print-options=markdown`, source of docs/stages/.
std::string OptionReferenceMarkdown(const ConvertOptions& options);

// The --print-options[=json|markdown] flag of convert and batch, and what it prints.
void AddPrintOptionsFlag(po::options_description* desc);
void PrintConvertOptions(const std::string& command, const std::string& form,
                         const ConvertOptions& options);

// Applies every --config FILE / --config=FILE (JSON or YAML), in order, before
// the flags are parsed, so that flags override the files.
void ApplyConfigFiles(const Args& args, ConvertOptions* options);

}  // namespace scan2bim::app
