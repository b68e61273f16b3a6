#pragma once
// `marmot list`: the named problems `marmot solve` knows, and the solvers and integrators of this build.
#include <CLI/CLI.hpp>

namespace marmot::cli {

void addListCommand(CLI::App& app);

}  // namespace marmot::cli
