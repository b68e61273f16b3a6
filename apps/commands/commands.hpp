#pragma once
// Every command group of the marmot command line. main.cpp calls each add*Command once; a new
// group (solve, report, ...) is one more file in commands/ and one more line here and in main.cpp.
#include <CLI/CLI.hpp>

namespace marmot::cli {

/// `marmot model info|eval`: what a URDF becomes, and its dynamics at one state.
void addModelCommand(CLI::App& app);

}  // namespace marmot::cli
