#pragma once
// Building a Model from a URDF (parsed by urdfdom).

#include <functional>
#include <stdexcept>
#include <string>

#include "marmot/dynamics/model.hpp"

namespace marmot {

struct UrdfOptions {
  /// Put a free-flyer joint named "root_joint" between the world and the URDF root link.
  bool floating_base = false;
  /// Turn warnings (massless moving links, inertias breaking the triangle inequality) into errors.
  bool strict = false;
  /// Receives each warning (also stored in Model::warnings). Default: print to stderr.
  std::function<void(const std::string&)> on_warning;
};

/// Thrown for every URDF the builder refuses; what() names the file and the link or joint at fault.
struct UrdfError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Joint order is depth-first from the root link; the child joints of a link are visited in the
/// order urdfdom lists them, alphabetical by joint name, which is Pinocchio's order, so that q and v
/// vectors are interchangeable with Pinocchio's (docs/notation.md).
Model buildModelFromUrdfFile(const std::string& path, const UrdfOptions& options = {});
Model buildModelFromUrdfString(const std::string& xml, const UrdfOptions& options = {},
                               const std::string& source_name = "<string>");

}  // namespace marmot
