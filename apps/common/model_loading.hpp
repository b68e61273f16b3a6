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

/// Free-flyer quaternions in `q` (parsed from option `option`) must be unit: within 1e-6 (hand-typed
/// decimals) they are normalised, further off a UsageError names the joint and the norm (a far-off
/// norm usually means the coordinates are in the wrong order).
void checkQuaternions(const Model& model, VecX<double>& q, const std::string& option = "--q");

/// Prints "marmot: warning: TEXT" on stderr, on one line.
void printWarning(const std::string& text);

}  // namespace marmot::cli
