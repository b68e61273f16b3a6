// `marmot model collisions`: the geometry list, the pair count and the nearest distances agree
// with the library in-process, meshes resolve relative to the URDF and through --package-dir, and
// an unresolved mesh is a warning naming it (an error with --strict).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "constraints/mesh_fixtures.hpp"
#include "marmot/constraints/collision_model.hpp"
#include "marmot/dynamics/dynamics.hpp"

namespace marmot {
namespace {

using json = nlohmann::json;
using test::runMarmot;
namespace mesh = constraints::test;

/// The mesh test arm written into `dir`: base and link2 boxes as binary STL (base relative to the
/// URDF, link2 through package://arm_meshes/), the rest primitives.
std::string writeArm(const mesh::TempDirectory& dir) {
  std::filesystem::create_directories(dir.path() / "pkgs" / "arm_meshes");
  mesh::writeBinaryStl(dir / "base.stl", mesh::boxMesh({0.375, 0.375, 0.1875}));
  mesh::writeBinaryStl(dir.path() / "pkgs" / "arm_meshes" / "link2.stl", mesh::boxMesh({0.375, 0.0625, 0.0625}, {0.1875, 0, 0}));
  mesh::ArmGeometry g = mesh::primitiveArm();
  g.base = mesh::mesh("base.stl");
  g.link2 = mesh::mesh("package://arm_meshes/link2.stl");
  const std::string path = dir / "arm.urdf";
  mesh::writeText(path, mesh::armUrdf(g));
  return path;
}

TEST(CliModelCollisions, MeshesResolvedAndNearestPairsAsInProcess) {
  const mesh::TempDirectory dir;
  const std::string urdf = writeArm(dir);
  const test::CliResult run = runMarmot({"model", "collisions", urdf, "--package-dir", (dir.path() / "pkgs").string(),
                                         "--q", "0.3,-0.4,1.2", "--nearest", "3"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const json doc = json::parse(run.out);
  EXPECT_EQ(doc["geometries"][0]["shape"]["type"], "convex-hull");
  EXPECT_EQ(doc["geometries"][0]["shape"]["vertices"], 8);
  EXPECT_EQ(doc["geometries"][0]["shape"]["faces"], 6);
  EXPECT_EQ(doc["geometries"][2]["shape"]["type"], "convex-hull");
  EXPECT_EQ(doc["geometries"][1]["shape"]["type"], "cylinder");
  EXPECT_TRUE(doc["warnings"].empty());

  // The same model in-process, with the primitives the meshes stand for: the same distances.
  const std::string primitives = dir / "primitive_arm.urdf";
  mesh::writeText(primitives, mesh::armUrdf(mesh::primitiveArm()));
  const Model model = buildModelFromUrdfFile(primitives);
  const constraints::CollisionModel collision = constraints::CollisionModel::fromUrdfFile(primitives, model);
  constraints::CollisionData data(collision);
  computeDistances(collision, data, Eigen::Vector3d(0.3, -0.4, 1.2));
  EXPECT_EQ(doc["pairs"], collision.numPairs());
  std::vector<double> distances;
  for (const auto& d : data.distances) distances.push_back(d.distance);
  std::sort(distances.begin(), distances.end());
  ASSERT_EQ(doc["nearest"].size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(doc["nearest"][i]["distance"].get<double>(), distances[i], 1e-9) << i;
  EXPECT_LE(doc["nearest"][0]["distance"].get<double>(), doc["nearest"][1]["distance"].get<double>());
}

TEST(CliModelCollisions, AnUnresolvedMeshIsAWarningAndStrictRefusesIt) {
  const mesh::TempDirectory dir;
  const std::string urdf = writeArm(dir);
  const test::CliResult run = runMarmot({"model", "collisions", urdf});  // no --package-dir
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json doc = json::parse(run.out);
  ASSERT_EQ(doc["warnings"].size(), 1u);
  EXPECT_NE(doc["warnings"][0].get<std::string>().find("package://arm_meshes/link2.stl"), std::string::npos);
  EXPECT_NE(run.err.find("marmot: warning: "), std::string::npos);
  const test::CliResult strict = runMarmot({"model", "collisions", urdf, "--strict"});
  EXPECT_EQ(strict.exit_code, 1);
  EXPECT_EQ(strict.out, "");
  EXPECT_NE(strict.err.find("package://arm_meshes/link2.stl"), std::string::npos) << strict.err;
  EXPECT_EQ(runMarmot({"model", "collisions", urdf, "--q", "1,2"}).exit_code, 2);
  EXPECT_EQ(runMarmot({"model", "collisions", urdf, "--nearest", "-1"}).exit_code, 2);
}

}  // namespace
}  // namespace marmot
