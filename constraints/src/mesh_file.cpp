#include "mesh_file.hpp"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/scene.h>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <system_error>

namespace marmot::constraints::detail {

namespace {

namespace fs = std::filesystem;

bool startsWith(const std::string& s, const std::string& prefix) { return s.compare(0, prefix.size(), prefix) == 0; }

/// `path` if it names an existing regular file, else `error` set.
MeshPath existing(const fs::path& path, const std::string& what) {
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) return {path.lexically_normal().string(), ""};
  return {"", what + " '" + path.string() + "', which " + (fs::exists(path, ec) ? "is not a file" : "does not exist")};
}

}  // namespace

MeshPath resolveMeshFilename(const std::string& filename, const std::string& base_directory,
                             const std::vector<std::string>& package_directories) {
  if (filename.empty()) return {"", "is empty"};
  const std::string package = "package://";
  if (startsWith(filename, package)) {
    const std::string rest = filename.substr(package.size());
    const auto slash = rest.find('/');
    if (slash == 0 || slash == std::string::npos || slash + 1 == rest.size())
      return {"", "is not package://<package>/<path>"};
    const std::string name = rest.substr(0, slash);
    if (package_directories.empty())
      return {"", "needs package '" + name + "', but CollisionOptions::package_directories is empty"};
    std::string tried;
    for (const std::string& dir : package_directories) {
      const fs::path candidate = fs::path(dir) / rest;
      std::error_code ec;
      if (fs::is_regular_file(candidate, ec)) return {candidate.lexically_normal().string(), ""};
      tried += (tried.empty() ? "'" : ", '") + candidate.string() + "'";
    }
    return {"", "is not in any of CollisionOptions::package_directories (tried " + tried + ")"};
  }
  std::string path = filename;
  const std::string file = "file://";
  if (startsWith(filename, file)) {
    path = filename.substr(file.size());
    if (path.empty()) return {"", "is an empty file:// URI"};
  } else if (const auto colon = filename.find("://"); colon != std::string::npos) {
    return {"", "has the URI scheme '" + filename.substr(0, colon) + "://', which is not supported (file://, package://)"};
  }
  if (fs::path(path).is_absolute()) return existing(path, "is the path");
  if (base_directory.empty())
    return {"", "is a relative path and no directory is known to resolve it against "
                "(CollisionOptions::mesh_base_directory, or load the URDF with fromUrdfFile)"};
  return existing(fs::path(base_directory) / path, "resolves to");
}

std::vector<Vec3<double>> readMeshVertices(const std::string& path) {
  Assimp::Importer importer;
  // URDF meshes are in the robot's Z-up frames: keep a DAE's coordinates as written, not turned to
  // assimp's Y-up (the <unit> scale stays applied, in the root node's transform).
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFile(path, 0);  // vertices only: no post-processing needed
  if (!scene) {
    const std::string why = importer.GetErrorString();
    throw std::runtime_error(why.empty() ? "assimp could not read it" : "assimp: " + why);
  }
  // assimp stores coordinates as float (Debian builds it without ASSIMP_DOUBLE_PRECISION; a binary
  // STL is float anyway): vertices carry ~6e-8 relative rounding; the transforms compose in double.
  using Affine = Eigen::Matrix<double, 3, 4>;
  std::vector<Vec3<double>> vertices;
  std::function<void(const aiNode*, const Affine&)> walk = [&](const aiNode* node, const Affine& parent) {
    const aiMatrix4x4& m = node->mTransformation;
    Affine local;
    local << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4;
    Affine transform;
    transform.leftCols<3>() = parent.leftCols<3>() * local.leftCols<3>();
    transform.col(3) = parent.leftCols<3>() * local.col(3) + parent.col(3);
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
      const aiMesh* mesh = scene->mMeshes[node->mMeshes[i]];
      for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
        const aiVector3D& p = mesh->mVertices[v];
        vertices.emplace_back(transform.leftCols<3>() * Vec3<double>(p.x, p.y, p.z) + transform.col(3));
      }
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) walk(node->mChildren[c], transform);
  };
  if (scene->mRootNode) walk(scene->mRootNode, Affine::Identity());
  if (vertices.empty()) throw std::runtime_error("it holds no mesh vertices");
  return vertices;
}

}  // namespace marmot::constraints::detail
