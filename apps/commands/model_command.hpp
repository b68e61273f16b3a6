#pragma once
// The subcommands of `marmot model`, one file each.
#include <CLI/CLI.hpp>

namespace marmot::cli {

void addModelInfoCommand(CLI::App& model);
void addModelEvalCommand(CLI::App& model);
void addModelCollisionsCommand(CLI::App& model);

}  // namespace marmot::cli
