#pragma once
// `marmot marm-urdf`: writes the URDF of the MARM robot (problems/marm, docs/marm-model.md) for a
// limb variant, link lengths, mass preset and optional tile, to stdout or atomically to a file.
#include <CLI/CLI.hpp>

namespace marmot::cli {

void addMarmUrdfCommand(CLI::App& app);

}  // namespace marmot::cli
