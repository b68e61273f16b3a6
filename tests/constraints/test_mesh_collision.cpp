// URDF collision meshes as convex hulls: box meshes (binary STL, ASCII STL, OBJ, COLLADA) against
// the box primitive over random postures, separated and penetrating; the scale attribute; a
// tessellated cylinder against the cylinder primitive; distance Jacobians of mesh pairs against
// finite differences; filename resolution (relative, file://, package://) and what is warned
// (missing, degenerate, corrupt); the far-field cull's bounding volumes. (The UR5's absent meshes:
// test_collision_model.cpp.)
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "constraints/collision_checks.hpp"
#include "constraints/mesh_fixtures.hpp"
#include "marmot/constraints/self_collision.hpp"
#include "marmot/dynamics/dynamics.hpp"
#include "support/test_models.hpp"

namespace marmot::constraints {
namespace {

using Vec3d = Vec3<double>;
using test::ArmGeometry;
using test::TempDirectory;

// Box meshes with float-exact (dyadic) coordinates are the same polytopes as the box primitive:
// GJK, EPA and the certified nearest points then agree with it to rounding.
constexpr double kSameShapeTol = 1e-9;  // m

Model modelOf(const std::string& xml) {
  UrdfOptions opt;
  opt.on_warning = [](const std::string&) {};
  return buildModelFromUrdfString(xml, opt);
}

/// The collision model of `xml`, every pair of different bodies (adjacent ones too: more pairs,
/// and penetrating ones at the joints); the warnings land in `warnings`.
CollisionModel collisionOf(const std::string& xml, std::vector<std::string>* warnings = nullptr,
                           CollisionOptions opt = {}) {
  opt.exclude_adjacent = false;
  std::vector<std::string> sink;
  opt.on_warning = [&](const std::string& w) { (warnings ? *warnings : sink).push_back(w); };
  return CollisionModel::fromUrdfString(xml, modelOf(xml), opt, "test arm");
}

/// The worst deviation of each kind of row: separated; overlapping polytopes or with a sphere
/// (exact, EPA converging on a face of the Minkowski difference, or closed form); overlapping with
/// a curved cylinder (EPA's depth is then good to about penetration_tolerance, 1e-6 m).
struct Agreement {
  double separated = 0.0, penetrating = 0.0, penetrating_curved = 0.0;
  int separated_rows = 0, penetrating_rows = 0, penetrating_curved_rows = 0;
  std::string report() const {
    std::ostringstream s;
    s << separated_rows << " separated rows, worst " << separated << " m; " << penetrating_rows
      << " overlapping (polytopes, spheres), worst " << penetrating << " m; " << penetrating_curved_rows
      << " overlapping with a cylinder (EPA), worst " << penetrating_curved << " m";
    return s.str();
  }
};

bool hasCylinder(const CollisionModel& cm, int k) {
  const CollisionPair& p = cm.pairs()[k];
  return cm.geometries()[p.first].shape.type == ShapeType::Cylinder ||
         cm.geometries()[p.second].shape.type == ShapeType::Cylinder;
}

/// Distances of two collision models of one robot (same geometries, same pairs; `a` decides the
/// kind of each row) over random postures; `deviation(k, da, db)` returns how far pair k is from
/// agreeing (0 when it does).
template <class Deviation>
Agreement compareDistances(const CollisionModel& a, const CollisionModel& b, int postures, unsigned seed,
                           Deviation deviation) {
  EXPECT_EQ(a.numPairs(), b.numPairs());
  CollisionData da(a), db(b);
  std::mt19937 rng(seed);
  Agreement out;
  for (int i = 0; i < postures; ++i) {
    const VecX<double> q = randomConfiguration(a.model(), rng);
    computeDistances(a, da, q);
    computeDistances(b, db, q);
    for (int k = 0; k < a.numPairs(); ++k) {
      const double x = da.distances[k].distance, y = db.distances[k].distance;
      const bool curved = x <= 0 && hasCylinder(a, k);
      double& worst = x > 0 ? out.separated : curved ? out.penetrating_curved : out.penetrating;
      worst = std::max(worst, deviation(k, x, y));
      ++(x > 0 ? out.separated_rows : curved ? out.penetrating_curved_rows : out.penetrating_rows);
    }
  }
  return out;
}

/// Expects the agreement of a mesh model with its primitive twin: `tol` for exact rows, twice the
/// penetration tolerance for EPA's rows with a cylinder (each of the two models is off by up to 1e-6).
void expectAgreement(const Agreement& agree, double tol, const std::string& what) {
  EXPECT_LT(agree.separated, tol) << what;
  EXPECT_LT(agree.penetrating, tol) << what;
  EXPECT_LT(agree.penetrating_curved, 2e-6) << what;
  std::cout << what << ": " << agree.report() << "\n";
}

double absoluteDifference(int, double x, double y) { return std::abs(x - y); }

// --- the same box, five ways --------------------------------------------------------------------

TEST(MeshCollision, BoxMeshesGiveTheDistancesOfTheBoxPrimitive) {
  TempDirectory dir;
  const CollisionModel primitives = collisionOf(test::armUrdf(test::primitiveArm()));
  ASSERT_EQ(primitives.numPairs(), 9);  // 4 bodies: universe (base), column, link2, link3 + tool
  for (const std::string ext : {"stl", "ascii.stl", "obj"}) {
    std::vector<std::string> warnings;
    const CollisionModel meshes = collisionOf(test::armUrdf(test::boxMeshArm(dir, ext)), &warnings);
    EXPECT_TRUE(warnings.empty()) << ext << ": " << (warnings.empty() ? "" : warnings[0]);
    for (int g : {0, 2, 3}) {
      const Shape& s = meshes.geometries()[g].shape;
      ASSERT_EQ(s.type, ShapeType::ConvexHull) << ext;
      EXPECT_EQ(s.hull->vertices.size(), 8u);
      EXPECT_EQ(s.hull->faces.size(), 6u);  // coplanar triangles merged into the box's faces
      EXPECT_EQ(s.hull->edges.size(), 12u);
      EXPECT_EQ(s.size, primitives.geometries()[g].shape.size) << ext;
    }
    const Agreement agree = compareDistances(primitives, meshes, 400, 17, absoluteDifference);
    expectAgreement(agree, kSameShapeTol, ext + " |d_mesh - d_box|");
    EXPECT_GT(agree.penetrating_rows, 200);
    EXPECT_GT(agree.separated_rows, 1000);
  }
}

TEST(MeshCollision, ScaleAttributeScalesEachAxisAndMirrors) {
  TempDirectory dir;
  test::writeBinaryStl(dir / "unit.stl", test::boxMesh({1, 1, 1}));
  // link2's box written along -x and mirrored back by a negative scale.
  test::writeObj(dir / "mirrored.obj", test::boxMesh({0.375, 0.0625, 0.0625}, {-0.1875, 0, 0}));
  ArmGeometry g = test::primitiveArm();
  g.base = test::mesh(dir / "unit.stl", "0 0 0", "0.375 0.375 0.1875");
  g.link2 = test::mesh(dir / "mirrored.obj", "0 0 0", "-1 1 1");
  g.link3 = test::mesh(dir / "unit.stl", "0.125 0 0", "0.25 0.0625 0.0625");
  std::vector<std::string> warnings;
  const CollisionModel scaled = collisionOf(test::armUrdf(g), &warnings);
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(scaled.geometries()[0].shape.size, Vec3d(0.375, 0.375, 0.1875));
  EXPECT_EQ(scaled.geometries()[3].shape.size, Vec3d(0.25, 0.0625, 0.0625));
  const CollisionModel primitives = collisionOf(test::armUrdf(test::primitiveArm()));
  expectAgreement(compareDistances(primitives, scaled, 200, 19, absoluteDifference), kSameShapeTol,
                  "scaled and mirrored meshes");

  // A scale of zero is refused (with a warning), as is a mesh it would flatten.
  g.link3 = test::mesh(dir / "unit.stl", "0.125 0 0", "0.25 0 0.0625");
  warnings.clear();
  const CollisionModel flattened = collisionOf(test::armUrdf(g), &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("scale"), std::string::npos) << warnings[0];
  EXPECT_EQ(flattened.geometries().size(), 4u);
}

TEST(MeshCollision, ColladaUnitsAreAppliedAndItsUpAxisIsNot) {
  TempDirectory dir;
  // The base box in millimetres, declared Z_UP; link2's box in metres, declared Y_UP: both are
  // read as written (URDF meshes are Z-up), each scaled by its <unit>.
  test::writeDae(dir / "base.dae", test::boxMesh({375, 375, 187.5}), 0.001, "Z_UP");
  test::writeDae(dir / "link2.dae", test::boxMesh({0.375, 0.0625, 0.0625}, {0.1875, 0, 0}), 1.0, "Y_UP");
  ArmGeometry g = test::primitiveArm();
  g.base = test::mesh(dir / "base.dae");
  g.link2 = test::mesh(dir / "link2.dae");
  std::vector<std::string> warnings;
  const CollisionModel dae = collisionOf(test::armUrdf(g), &warnings);
  ASSERT_TRUE(warnings.empty()) << warnings[0];
  // assimp applies the unit as a float matrix: 0.001f is 0.001 (1 + 4.7e-8).
  EXPECT_LT((dae.geometries()[0].shape.size - Vec3d(0.375, 0.375, 0.1875)).norm(), 1e-7);
  EXPECT_EQ(dae.geometries()[2].shape.size, Vec3d(0.375, 0.0625, 0.0625));
  const CollisionModel primitives = collisionOf(test::armUrdf(test::primitiveArm()));
  expectAgreement(compareDistances(primitives, dae, 100, 23, absoluteDifference), 1e-7, "COLLADA");
}

// --- a curved shape, tessellated ------------------------------------------------------------------

TEST(MeshCollision, TessellatedCylinderIsWithinItsTessellationErrorOfTheCylinder) {
  TempDirectory dir;
  const int sides = 64;
  const double R = 0.05;
  // The arm moves in the column's x-z plane: rim vertices off that plane (phase 1/2), so that the
  // nearest points fall on the middle of a side face, where the polygon is a sagitta inside.
  test::writeObj(dir / "column.obj", test::cylinderMesh(R, 0.7, sides, 0.5));
  ArmGeometry g = test::primitiveArm();
  g.column = test::mesh(dir / "column.obj", "0 0 0.35");
  const CollisionModel mesh = collisionOf(test::armUrdf(g));
  const Shape& hull = mesh.geometries()[1].shape;
  EXPECT_EQ(hull.hull->vertices.size(), 2u * sides);  // the cap centres are not extreme points
  EXPECT_EQ(hull.hull->faces.size(), sides + 2u);     // the side quads and two polygonal caps
  const CollisionModel primitives = collisionOf(test::armUrdf(test::primitiveArm()));
  // The inscribed polygon is inside the circle and within its sagitta R (1 - cos(pi / n)) of it:
  // d_cylinder <= d_hull <= d_cylinder + sagitta. Slack: the float vertices (~4e-9 m), and EPA's
  // depth (penetration_tolerance, 1e-6) for overlapping pairs.
  const double sagitta = R * (1 - std::cos(M_PI / sides));
  double widest = 0.0;  // d_hull - d_cylinder over the separated column rows
  auto outside = [&](int k, double d_cylinder, double d_hull) {  // how far outside those bounds
    const CollisionPair& p = mesh.pairs()[k];
    if (p.first != 1 && p.second != 1) return std::max(0.0, std::abs(d_hull - d_cylinder) - kSameShapeTol);
    if (d_cylinder > 0) widest = std::max(widest, d_hull - d_cylinder);
    const double slack = d_cylinder > 0 ? 1e-8 : 2e-6;
    return std::max(0.0, std::max(d_cylinder - d_hull, d_hull - d_cylinder - sagitta) - slack);
  };
  const Agreement agree = compareDistances(primitives, mesh, 300, 29, outside);
  EXPECT_EQ(agree.separated, 0.0);
  EXPECT_EQ(agree.penetrating, 0.0);
  EXPECT_EQ(agree.penetrating_curved, 0.0);
  // And the bound is reached: the hull is not the cylinder.
  EXPECT_GT(widest, 0.5 * sagitta);
  std::cout << "cylinder of " << sides << " sides, sagitta " << sagitta << " m: the widest d_hull - d_cylinder is "
            << widest << " m; excess over the bounds: " << agree.report() << "\n";
}

// --- Jacobians ---------------------------------------------------------------------------------------

TEST(MeshCollision, DistanceJacobiansOfMeshPairsMatchFiniteDifferences) {
  TempDirectory dir;
  // (1) meshes against every primitive: boxes as meshes, the base box, column and tool primitives
  // (link2-link3 is mesh-mesh). (2) everything but the tool a mesh, the column a 48-sided hull.
  ArmGeometry mixed = test::boxMeshArm(dir, "stl");
  mixed.base = test::primitiveArm().base;
  test::writeBinaryStl(dir / "column.stl", test::cylinderMesh(0.05, 0.7, 48));
  ArmGeometry all = test::boxMeshArm(dir, "obj");
  all.column = test::mesh(dir / "column.stl", "0 0 0.35");
  for (const auto& [label, geometry] : {std::pair{"meshes and primitives", mixed}, {"meshes only", all}}) {
    const CollisionModel cm = collisionOf(test::armUrdf(geometry));
    std::mt19937 rng(31);
    // Separated pairs and pairs with a sphere: exact distances (certified nearest points, closed
    // form), so a 1e-5 step and 1e-6 relative error. Overlapping polytope pairs: EPA converges
    // on the exact face of the Minkowski difference, so the same check holds; overlapping pairs
    // with the curved cylinder: EPA's depth is good to ~1e-6 m: a 1e-3 step and 2e-3.
    auto curved = [&](int k) {
      const CollisionPair& p = cm.pairs()[k];
      return cm.geometries()[p.first].shape.type == ShapeType::Cylinder ||
             cm.geometries()[p.second].shape.type == ShapeType::Cylinder;
    };
    auto exact = [&](int k, double d) { return d > 0.0 || test::involvesSphere(cm, k) || !curved(k); };
    auto epa = [&](int k, double d) { return d < 0.0 && !test::involvesSphere(cm, k) && curved(k); };
    double worst = 0.0, worst_epa = 0.0;
    int rows = 0, rows_epa = 0, penetrating_exact = 0;
    for (int i = 0; i < 40; ++i) {
      const VecX<double> q = randomConfiguration(cm.model(), rng);
      int r = 0, r_epa = 0, r_pen = 0;
      const double e = test::jacobianError(cm, q, 1e-3, &r, 1e-5, exact);
      test::jacobianError(cm, q, 1e-3, &r_pen, 1e-5, [&](int k, double d) { return d < 0.0 && exact(k, d); });
      const double e_epa = test::jacobianError(cm, q, 1e-3, &r_epa, 1e-3, epa);
      EXPECT_LT(e, 1e-6) << label << ", q = " << q.transpose();
      EXPECT_LT(e_epa, 2e-3) << label << ", q = " << q.transpose();
      worst = std::max(worst, e), worst_epa = std::max(worst_epa, e_epa);
      rows += r, rows_epa += r_epa, penetrating_exact += r_pen;
    }
    EXPECT_GT(penetrating_exact, 0) << label;
    std::cout << label << ": " << rows << " rows (" << penetrating_exact
              << " of them overlapping polytopes), worst relative Jacobian error " << worst << "; " << rows_epa
              << " overlapping rows with a cylinder, worst " << worst_epa << "\n";
  }
}

// --- filenames ---------------------------------------------------------------------------------------

/// The arm with link2's box as the mesh `filename` (the other geometry primitive).
std::string armWithLink2Mesh(const std::string& filename) {
  ArmGeometry g = test::primitiveArm();
  g.link2 = test::mesh(filename);
  return test::armUrdf(g);
}

TEST(MeshCollision, FilenamesResolveRelativeFileUriAndPackage) {
  TempDirectory dir;
  test::writeBinaryStl(dir / "robot/meshes/link2.stl", test::boxMesh({0.375, 0.0625, 0.0625}, {0.1875, 0, 0}));
  test::writeBinaryStl(dir / "share/arm_description/meshes/link2.stl",
                       test::boxMesh({0.375, 0.0625, 0.0625}, {0.1875, 0, 0}));
  auto loads = [](const CollisionModel& cm, const std::vector<std::string>& warnings) {
    return warnings.empty() && cm.geometries().size() == 5u && cm.geometries()[2].shape.type == ShapeType::ConvexHull;
  };
  std::vector<std::string> warnings;
  // Relative: against the URDF file's directory (fromUrdfFile), or mesh_base_directory.
  const std::string relative = armWithLink2Mesh("meshes/link2.stl");
  test::writeText(dir / "robot/arm.urdf", relative);
  CollisionOptions opt;
  opt.exclude_adjacent = false;
  opt.on_warning = [&](const std::string& w) { warnings.push_back(w); };
  EXPECT_TRUE(loads(CollisionModel::fromUrdfFile(dir / "robot/arm.urdf", modelOf(relative), opt), warnings));
  EXPECT_TRUE(loads(collisionOf(relative, &warnings, [&] {
                      CollisionOptions o;
                      o.mesh_base_directory = dir / "robot";
                      return o;
                    }()),
                    warnings));
  // ... and not against the working directory: fromUrdfString without a base directory warns.
  const CollisionModel unresolved = collisionOf(relative, &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("relative path"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("mesh_base_directory"), std::string::npos) << warnings[0];
  EXPECT_EQ(unresolved.geometries().size(), 4u);
  warnings.clear();
  // file:// URIs and absolute paths.
  EXPECT_TRUE(loads(collisionOf(armWithLink2Mesh("file://" + dir / "robot/meshes/link2.stl"), &warnings), warnings));
  EXPECT_TRUE(loads(collisionOf(armWithLink2Mesh(dir / "robot/meshes/link2.stl"), &warnings), warnings));
  // package://: <dir>/<package>/<path> for each directory in turn.
  const std::string package = armWithLink2Mesh("package://arm_description/meshes/link2.stl");
  CollisionOptions with_packages;
  with_packages.package_directories = {dir / "nowhere", dir / "share"};
  const CollisionModel from_package = collisionOf(package, &warnings, with_packages);
  EXPECT_TRUE(loads(from_package, warnings));
  // The same file twice with the same scale is one hull.
  ArmGeometry twice = test::primitiveArm();
  twice.link2 = twice.link3 = test::mesh("package://arm_description/meshes/link2.stl");
  const CollisionModel shared = collisionOf(test::armUrdf(twice), &warnings, with_packages);
  EXPECT_EQ(shared.geometries()[2].shape.hull.get(), shared.geometries()[3].shape.hull.get());
  EXPECT_TRUE(warnings.empty());
  // Unresolved packages name what was tried.
  with_packages.package_directories = {dir / "nowhere"};
  collisionOf(package, &warnings, with_packages);
  collisionOf(package, &warnings);
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find((dir / "nowhere/arm_description/meshes/link2.stl")), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[1].find("package_directories is empty"), std::string::npos) << warnings[1];
  warnings.clear();
  collisionOf(armWithLink2Mesh("http://example.org/link2.stl"), &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("not supported"), std::string::npos) << warnings[0];
}

/// The warning about link2's mesh `filename` (exactly one expected), and the strict-mode error.
std::pair<std::string, std::string> warningAndError(const std::string& filename) {
  const std::string xml = armWithLink2Mesh(filename);
  std::vector<std::string> warnings;
  const CollisionModel cm = collisionOf(xml, &warnings);
  EXPECT_EQ(cm.geometries().size(), 4u);  // skipped
  EXPECT_EQ(cm.warnings(), warnings);
  CollisionOptions strict;
  strict.strict = true;
  std::string error = "no error";
  try {
    collisionOf(xml, nullptr, strict);
  } catch (const CollisionModelError& e) {
    error = e.what();
  }
  EXPECT_EQ(warnings.size(), 1u);
  return {warnings.empty() ? "" : warnings[0], error};
}

void expectNames(const std::string& text, const std::string& file, const std::string& why) {
  for (const std::string& part : {std::string("URDF test arm"), std::string("link 'link2'"),
                                  std::string("collision 'link2/0'"), file, why})
    EXPECT_NE(text.find(part), std::string::npos) << "'" << part << "' not in: " << text;
}

TEST(MeshCollision, MissingDegenerateAndCorruptMeshesAreWarnedOrRefusedInStrictMode) {
  TempDirectory dir;
  test::writeBinaryStl(dir / "flat.stl", test::planarMesh());
  test::writeObj(dir / "three.obj", test::TriangleMesh{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}});
  // A binary STL whose header promises 12 triangles and holds 2; a file that is no mesh at all.
  std::string truncated;
  {
    test::writeBinaryStl(dir / "box.stl", test::boxMesh({1, 1, 1}));
    std::ifstream in(dir / "box.stl", std::ios::binary);
    truncated.assign(std::istreambuf_iterator<char>(in), {});
    truncated.resize(84 + 2 * 50);
  }
  test::writeText(dir / "truncated.stl", truncated);
  test::writeText(dir / "garbage.stl", "this is not a mesh\n");
  struct Case {
    std::string file, why;
  };
  const std::vector<Case> cases = {
      {dir / "absent.stl", "does not exist"},
      {dir / "flat.stl", "is degenerate: the points have no volume"},
      {dir / "three.obj", "is degenerate: fewer than 4 points"},
      {dir / "truncated.stl", "cannot be read: assimp"},
      {dir / "garbage.stl", "cannot be read: assimp"},
  };
  for (const Case& c : cases) {
    const auto [warning, error] = warningAndError(c.file);
    expectNames(warning, c.file, c.why);
    EXPECT_NE(warning.find("skipped"), std::string::npos) << warning;
    expectNames(error, c.file, c.why);
    EXPECT_NE(error.find("strict mode"), std::string::npos) << error;
    std::cout << "warned: " << warning << "\n";
  }
}

TEST(MeshCollision, ConvexHullRefusesPointsWithoutVolume) {
  auto message = [](const std::vector<Vec3d>& points) {
    try {
      Shape::convexHull(points);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, std::nan("")}}).find("not finite"), std::string::npos);
  EXPECT_NE(message({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}).find("fewer than 4"), std::string::npos);
  EXPECT_NE(message({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5, 0.2, 0}}).find("no volume"), std::string::npos);
  EXPECT_NE(message({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}}).find("no volume"), std::string::npos);
  // Interior and duplicate points are dropped; the faces are outward and hold every vertex.
  std::vector<Vec3d> points = test::boxMesh({0.5, 0.25, 0.125}).vertices;
  points.push_back({0.01, 0.02, -0.03});
  points.push_back(points.front());
  const Shape s = Shape::convexHull(points);
  EXPECT_EQ(s.hull->vertices.size(), 8u);
  for (std::size_t f = 0; f < s.hull->faces.size(); ++f) {
    EXPECT_LT(s.hull->normals[f].dot(Vec3d(0.01, 0.02, -0.03)), s.hull->offsets[f]);
    for (int i : s.hull->faces[f]) EXPECT_NEAR(s.hull->normals[f].dot(s.hull->vertices[i]), s.hull->offsets[f], 1e-15);
  }
}

TEST(MeshCollision, HullAgainstSphereIsTheClosedFormInAndOut) {
  const Shape hull = Shape::convexHull(test::boxMesh({1.0, 2.0, 3.0}).vertices), box = Shape::box(1.0, 2.0, 3.0);
  const Shape sphere = Shape::sphere(0.3);
  const SE3<double> oMb(Eigen::AngleAxisd(0.7, Vec3d(1, 2, 3).normalized()).toRotationMatrix(), Vec3d(0.2, 0.1, -0.3));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const SE3<double> oMs(Mat3<double>::Identity(), oMb.act(Vec3d(u(rng), u(rng), 1.5 * u(rng))));
    const SignedDistance h = signedDistance(hull, oMb, sphere, oMs), b = signedDistance(box, oMb, sphere, oMs);
    worst = std::max({worst, std::abs(h.distance - b.distance), (h.point_a - b.point_a).norm(), (h.normal - b.normal).norm()});
  }
  EXPECT_LT(worst, 1e-12);
}

// --- the far-field cull ----------------------------------------------------------------------------

TEST(MeshCollision, BoundingVolumesOfHullsHoldTheirVertices) {
  TempDirectory dir;
  test::writeObj(dir / "column.obj", test::cylinderMesh(0.05, 0.7, 40));
  ArmGeometry g = test::boxMeshArm(dir, "stl");
  g.column = test::mesh(dir / "column.obj", "0 0 0.35");
  const CollisionModel exact = collisionOf(test::armUrdf(g));
  for (int i = 0; i < static_cast<int>(exact.geometries().size()); ++i) {
    const Shape& s = exact.geometries()[i].shape;
    if (s.type != ShapeType::ConvexHull) continue;
    const BoundingCapsule& c = exact.boundingCapsule(i);
    for (const Vec3d& v : s.hull->vertices) {
      EXPECT_LE(v.norm(), exact.boundingRadius(i));
      // Distance to the capsule's segment.
      const Vec3d a = c.centre - c.half_axis, ab = 2 * c.half_axis;
      const double t = std::clamp((v - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      EXPECT_LE((v - a - t * ab).norm(), c.radius + 1e-15);
    }
  }
  // link2's hull sits on x in [0, 0.375] of its frame: its capsule is centred there, not on 0.
  EXPECT_TRUE(exact.boundingCapsule(2).centre.isApprox(Vec3d(0.1875, 0, 0)));
  // Capped distances are min(d, cap) of the exact ones, and some pairs are culled.
  int culled = 0;
  for (double cap : {0.05, 0.2}) {
    CollisionOptions o;
    o.activation_distance = cap;
    const CollisionModel capped = collisionOf(test::armUrdf(g), nullptr, o);
    CollisionData dc(capped), de(exact);
    std::mt19937 rng(37);
    for (int i = 0; i < 100; ++i) {
      const VecX<double> q = randomConfiguration(exact.model(), rng);
      computeDistances(capped, dc, q);
      computeDistances(exact, de, q);
      for (int k = 0; k < exact.numPairs(); ++k) {
        EXPECT_EQ(dc.distances[k].distance, std::min(de.distances[k].distance, cap)) << exact.describePair(k);
        culled += dc.distances[k].point_a != de.distances[k].point_a;
      }
    }
  }
  EXPECT_GT(culled, 0);
}

}  // namespace
}  // namespace marmot::constraints
