#pragma once
// The options every command that reads a robot takes (<urdf> [--floating-base] [--strict]) and
// the loading itself. Warnings go to stderr as they are found; they also stay in Model::warnings.
#include <CLI/CLI.hpp>
#include <string>

#include "marmot/dynamics/model.hpp"

namespace marmot::cli {

struct ModelSource {
  std::string urdf_path;
  bool floating_base = false;
  bool strict = false;
};

/// Adds the positional <urdf> (must be an existing file) and the --floating-base and --strict flags.
void addModelSourceOptions(CLI::App& command, ModelSource& source);

/// Builds the model; throws marmot::UrdfError (naming the file and the link or joint at fault).
Model loadModel(const ModelSource& source);

/// Prints "marmot: warning: TEXT" on stderr, on one line.
void printWarning(const std::string& text);

}  // namespace marmot::cli
