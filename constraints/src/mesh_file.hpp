#pragma once
// Collision mesh files (internal to constraints/): URDF filename resolution and vertex reading.

#include <string>
#include <vector>

#include "marmot/dynamics/spatial.hpp"

namespace marmot::constraints::detail {

/// A URDF <mesh filename> resolved to a file: `path` when found, else `error` says why (the
/// candidates tried, or what is missing).
struct MeshPath {
  std::string path;
  std::string error;
};

/// An absolute path as is; file://<path> as <path>; package://<package>/<rest> as the first
/// existing <dir>/<package>/<rest> of `package_directories`; a relative path against
/// `base_directory` (none when empty). The file must exist.
MeshPath resolveMeshFilename(const std::string& filename, const std::string& base_directory,
                             const std::vector<std::string>& package_directories);

/// Every vertex of every mesh in the file (assimp), with the node transforms applied, in the
/// file's frame. Throws std::runtime_error saying why (assimp's message) when it cannot be read.
std::vector<Vec3<double>> readMeshVertices(const std::string& path);

}  // namespace marmot::constraints::detail
