// CollisionModel: FCL signed distances between primitives against closed forms (separated and
// penetrating), geometry read from a URDF, pair filtering (same body, adjacent, excluded),
// unresolved meshes warned or refused (test_mesh_collision.cpp covers meshes), bad input refused
// with the culprit named, and the shared robots.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "marmot/constraints/collision_model.hpp"
#include "marmot/dynamics/dynamics.hpp"
#include "support/test_models.hpp"

namespace marmot::constraints {
namespace {

using Vec3d = Vec3<double>;

// FCL's GJK/EPA at distance_tolerance 1e-12 (the default): errors measured ~1e-12 on curved
// shapes; closed-form comparisons allow 1e-9 m.
constexpr double kTol = 1e-9;

SE3<double> pose(const Vec3d& p, const Vec3d& rpy = Vec3d::Zero()) {
  const Mat3<double> R = (Eigen::AngleAxisd(rpy.z(), Vec3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3d::UnitY()) *
                          Eigen::AngleAxisd(rpy.x(), Vec3d::UnitX()))
                             .toRotationMatrix();
  return SE3<double>(R, p);
}

// The nearest points are consistent with the distance and the normal: pB - pA = d n, |n| = 1.
void expectConsistent(const SignedDistance& d) {
  EXPECT_NEAR(d.normal.norm(), 1.0, 1e-12);
  EXPECT_LT((d.point_b - d.point_a - d.distance * d.normal).norm(), kTol);
}

// Closed form: sphere centre c (box frame) against a box of half sizes h: outside, the distance
// to the clamped point; inside, minus the distance to the nearest face.
double boxSphere(const Vec3d& h, const Vec3d& c, double r) {
  const Vec3d clamped = c.cwiseMax(-h).cwiseMin(h);
  if ((c - clamped).norm() > 0) return (c - clamped).norm() - r;
  return -((h - c.cwiseAbs()).minCoeff() + r);
}

TEST(SignedDistance, SphereSphereSeparatedAndPenetrating) {
  const Shape a = Shape::sphere(0.5), b = Shape::sphere(0.3);
  const Vec3d ca(0.1, -0.2, 0.3), dir = Vec3d(1, 2, -0.5).normalized();
  for (double gap : {0.4, 0.01, -0.05, -0.2}) {
    const Vec3d cb = ca + (0.8 + gap) * dir;
    const SignedDistance d = signedDistance(a, pose(ca, {0.3, 0.2, 0.1}), b, pose(cb, {-0.5, 1.0, 2.0}));
    EXPECT_NEAR(d.distance, gap, kTol) << "gap " << gap;
    EXPECT_LT((d.normal - dir).norm(), 1e-6) << "gap " << gap;  // A towards B in both cases
    expectConsistent(d);
    // Witness points on the spheres' surfaces: pA on A, pB on B.
    EXPECT_NEAR((d.point_a - ca).norm(), 0.5, 1e-8);
    EXPECT_NEAR((d.point_b - cb).norm(), 0.3, 1e-8);
  }
}

TEST(SignedDistance, BoxSphereAgainstClosedForm) {
  const Vec3d size(1.0, 2.0, 3.0);
  const Shape box = Shape::box(size.x(), size.y(), size.z()), sphere = Shape::sphere(0.3);
  const SE3<double> oMbox = pose({0.2, 0.1, -0.3}, {0.4, -0.3, 0.8});
  // Sphere centres in the box frame: beside a face, beyond an edge, beyond a corner, penetrating a
  // face, centre inside the box.
  const std::vector<Vec3d> centres = {{1.0, 0.2, 0.1}, {0.8, 1.3, 0.0}, {0.7, 1.2, 1.8}, {0.6, 0.2, 0.1},
                                      {0.45, 0.0, 0.3}};
  for (const Vec3d& c : centres) {
    const SE3<double> oMs = pose(oMbox.act(c), {0.1, 0.2, 0.3});
    const double expected = boxSphere(size / 2, c, 0.3);
    const SignedDistance d = signedDistance(box, oMbox, sphere, oMs);
    EXPECT_NEAR(d.distance, expected, kTol) << "centre " << c.transpose();
    expectConsistent(d);
    // The swapped pair has the same distance and the opposite normal.
    const SignedDistance s = signedDistance(sphere, oMs, box, oMbox);
    EXPECT_NEAR(s.distance, expected, kTol);
    EXPECT_LT((s.normal + d.normal).norm(), 1e-6);
  }
}

TEST(SignedDistance, CylinderSphereAgainstClosedForm) {
  const double R = 0.4, L = 1.0, r = 0.3;
  const Shape cylinder = Shape::cylinder(R, L), sphere = Shape::sphere(r);
  const SE3<double> oMc = pose({-0.1, 0.3, 0.2}, {0.7, 0.2, -0.4});
  struct Case {
    Vec3d c;
    double expected;
  };
  const double rho = std::hypot(1.0, 0.3);
  const std::vector<Case> cases = {
      {{1.0, 0.3, 0.1}, rho - R - r},                                 // beside the side
      {{0.1, -0.2, 1.2}, 1.2 - L / 2 - r},                            // above the cap
      {{0.6, 0.0, 0.9}, std::hypot(0.6 - R, 0.9 - L / 2) - r},        // beyond the rim
      {{0.6, 0.0, 0.1}, 0.6 - R - r},                                 // penetrating the side: -0.1
      {{0.0, 0.1, -0.65}, -(r - (0.65 - L / 2))},                     // penetrating the cap: -0.15
  };
  for (const Case& k : cases) {
    const SignedDistance d = signedDistance(cylinder, oMc, sphere, pose(oMc.act(k.c)));
    EXPECT_NEAR(d.distance, k.expected, kTol) << "centre " << k.c.transpose();
    expectConsistent(d);
  }
}

TEST(SignedDistance, AlignedBoxesAgainstClosedForm) {
  const Vec3d ha(0.5, 1.0, 1.5), hb(0.2, 0.3, 0.4);
  const Shape a = Shape::box(2 * ha.x(), 2 * ha.y(), 2 * ha.z()), b = Shape::box(2 * hb.x(), 2 * hb.y(), 2 * hb.z());
  const SE3<double> oMa = pose({0.3, -0.2, 0.1}, {0.2, 0.5, -0.3});
  // Centre offsets of B in A's frame, both boxes with A's orientation.
  for (const Vec3d& off : std::vector<Vec3d>{{1.0, 0.1, 0.1}, {0.9, 1.6, 0.0}, {0.8, 1.5, 2.1}, {0.6, 0.1, 0.1},
                                             {0.1, 1.2, -0.2}}) {
    const Vec3d gap = off.cwiseAbs() - ha - hb;  // per-axis gaps (negative: overlap)
    const double expected = (gap.array() > 0).any() ? gap.cwiseMax(0.0).norm() : gap.maxCoeff();
    const SE3<double> oMb(oMa.R, oMa.act(off));
    const SignedDistance d = signedDistance(a, oMa, b, oMb);
    EXPECT_NEAR(d.distance, expected, kTol) << "offset " << off.transpose();
    expectConsistent(d);
  }
}

// Box and cylinder pairs go through FCL: GJK when separated (closed-form tolerance), EPA when
// overlapping, accurate to about the penetration tolerance (1e-6): checked at 1e-5.
constexpr double kEpaTol = 1e-5;

TEST(SignedDistance, CylinderPairsAgainstClosedForm) {
  const double R1 = 0.4, L1 = 1.0, R2 = 0.2, L2 = 0.6;
  const Shape c1 = Shape::cylinder(R1, L1), c2 = Shape::cylinder(R2, L2);
  const SE3<double> oM1 = pose({0.1, 0.2, -0.1}, {0.3, -0.6, 1.1});
  // Parallel axes, B turned about its axis, axial overlap: distance rho - R1 - R2.
  for (const Vec3d& off : std::vector<Vec3d>{{0.9, 0.2, 0.1}, {0.3, -0.7, -0.2}, {0.5, 0.1, 0.05}, {0.2, 0.3, 0.0}}) {
    const double expected = std::hypot(off.x(), off.y()) - R1 - R2;
    const SE3<double> oM2(oM1.R * Eigen::AngleAxisd(0.7, Vec3d::UnitZ()).toRotationMatrix(), oM1.act(off));
    const SignedDistance d = signedDistance(c1, oM1, c2, oM2);
    EXPECT_NEAR(d.distance, expected, expected > 0 ? kTol : kEpaTol) << "offset " << off.transpose();
    EXPECT_NEAR(d.normal.norm(), 1.0, 1e-12);
    EXPECT_LT((d.point_b - d.point_a - d.distance * d.normal).norm(), expected > 0 ? kTol : kEpaTol);
  }
  // A box beside the cylinder's side, the cylinder axis parallel to a box face: gap - R1.
  const Vec3d hb(0.3, 0.5, 0.4);
  const Shape box = Shape::box(2 * hb.x(), 2 * hb.y(), 2 * hb.z());
  for (double x : {1.0, 0.8, 0.65, 0.6}) {
    const double expected = x - hb.x() - R1;
    const SignedDistance d = signedDistance(box, SE3<double>(oM1.R, oM1.act(Vec3d(x, 0.1, 0.05))), c1, oM1);
    EXPECT_NEAR(d.distance, expected, expected > 0 ? kTol : kEpaTol) << "x " << x;
  }
}

TEST(SignedDistance, ShapesRefuseBadDimensions) {
  EXPECT_THROW(Shape::sphere(0.0), std::invalid_argument);
  EXPECT_THROW(Shape::box(1.0, -1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(Shape::cylinder(0.1, std::nan("")), std::invalid_argument);
}

// --- the project's arm (tests/constraints/collision_arm.urdf) --------------------------------------

Model armModel(bool floating_base = false) {
  UrdfOptions opt;
  opt.floating_base = floating_base;
  return buildModelFromUrdfFile(MARMOT_COLLISION_ARM_URDF, opt);
}

TEST(CollisionModel, ReadsUrdfGeometryOnLinkFrames) {
  const CollisionModel cm = CollisionModel::fromUrdfFile(MARMOT_COLLISION_ARM_URDF, armModel());
  const auto& g = cm.geometries();
  ASSERT_EQ(g.size(), 5u);
  const std::vector<std::string> names = {"base_link/base_box", "link1/0", "link2/0", "link3/ball", "tool/0"};
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(g[i].name, names[i]);
  EXPECT_EQ(g[0].shape.type, ShapeType::Box);
  EXPECT_TRUE(g[0].shape.size.isApprox(Vec3d(0.4, 0.4, 0.2)));
  EXPECT_EQ(g[1].shape.type, ShapeType::Cylinder);
  EXPECT_TRUE(g[1].shape.size.isApprox(Vec3d(0.05, 0.7, 0.0)));
  EXPECT_EQ(g[4].shape.type, ShapeType::Sphere);
  EXPECT_TRUE(g[1].link_placement.p.isApprox(Vec3d(0, 0, 0.35)));
  // The tool is merged into link3's body: its placement in joint3's frame includes the fixed joint.
  const Model& m = cm.model();
  EXPECT_EQ(g[4].joint, m.jointIndex("joint3"));
  EXPECT_EQ(g[4].frame, m.frameIndex("tool"));
  EXPECT_TRUE(g[4].joint_placement.p.isApprox(Vec3d(0.35, 0, 0), 1e-14));
  const Mat3<double> R = (Eigen::AngleAxisd(0.3, Vec3d::UnitZ()) * Eigen::AngleAxisd(0.1, Vec3d::UnitY()) *
                          Eigen::AngleAxisd(0.2, Vec3d::UnitX()))
                             .toRotationMatrix();
  EXPECT_LT((g[4].joint_placement.R - R).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_TRUE(cm.warnings().empty());
}

TEST(CollisionModel, PairsSkipSameBodyAdjacentAndExcluded) {
  // Bodies: universe (base_link), joint1 (link1), joint2 (link2), joint3 (link3 + tool).
  const CollisionModel cm = CollisionModel::fromUrdfFile(MARMOT_COLLISION_ARM_URDF, armModel());
  using P = std::pair<std::string, std::string>;
  const std::vector<P> expected = {{"base_link", "link2"}, {"base_link", "link3"}, {"base_link", "tool"},
                                   {"link1", "link3"},     {"link1", "tool"}};
  EXPECT_EQ(cm.activePairLinks(), expected);
  EXPECT_EQ(cm.describePair(2), "base_link/base_box <-> tool/0");

  // Adjacent bodies allowed: four more pairs, but never link3-tool (one rigid body).
  CollisionOptions all;
  all.exclude_adjacent = false;
  const CollisionModel with_adjacent = CollisionModel::fromUrdfFile(MARMOT_COLLISION_ARM_URDF, armModel(), all);
  const std::vector<P> expected_all = {{"base_link", "link1"}, {"base_link", "link2"}, {"base_link", "link3"},
                                       {"base_link", "tool"},  {"link1", "link2"},     {"link1", "link3"},
                                       {"link1", "tool"},      {"link2", "link3"},     {"link2", "tool"}};
  EXPECT_EQ(with_adjacent.activePairLinks(), expected_all);

  // User exclusions, in either order.
  CollisionOptions excl;
  excl.excluded_link_pairs = {{"tool", "base_link"}, {"link1", "link3"}};
  const CollisionModel excluded = CollisionModel::fromUrdfFile(MARMOT_COLLISION_ARM_URDF, armModel(), excl);
  const std::vector<P> expected_excl = {{"base_link", "link2"}, {"base_link", "link3"}, {"link1", "tool"}};
  EXPECT_EQ(excluded.activePairLinks(), expected_excl);

  // Free-flyer version: base_link is on root_joint's body, adjacent to link1: the same pairs.
  const CollisionModel ff = CollisionModel::fromUrdfFile(MARMOT_COLLISION_ARM_URDF, armModel(true));
  EXPECT_EQ(ff.activePairLinks(), expected);
}

TEST(CollisionModel, UnknownExcludedLinkIsNamed) {
  CollisionOptions excl;
  excl.excluded_link_pairs = {{"link1", "elbow"}};
  try {
    CollisionModel::fromUrdfFile(MARMOT_COLLISION_ARM_URDF, armModel(), excl);
    FAIL() << "expected CollisionModelError";
  } catch (const CollisionModelError& e) {
    EXPECT_NE(std::string(e.what()).find("'elbow'"), std::string::npos) << e.what();
  }
}

std::string armWithMesh() {
  std::string xml = test::readFile(MARMOT_COLLISION_ARM_URDF);
  const std::string box = "<geometry><box size=\"0.4 0.06 0.06\"/></geometry>";
  const auto at = xml.find(box);
  EXPECT_NE(at, std::string::npos);
  xml.replace(at, box.size(), "<geometry><mesh filename=\"package://arm/link2.stl\"/></geometry>");
  return xml;
}

TEST(CollisionModel, UnresolvedMeshesAreSkippedWithAWarningOrRefusedInStrictMode) {
  const std::string xml = armWithMesh();
  const Model model = buildModelFromUrdfString(xml);
  std::vector<std::string> warnings;
  CollisionOptions opt;
  opt.on_warning = [&](const std::string& w) { warnings.push_back(w); };
  const CollisionModel cm = CollisionModel::fromUrdfString(xml, model, opt, "arm-with-mesh");
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("link 'link2'"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("link2.stl"), std::string::npos) << warnings[0];
  EXPECT_EQ(cm.warnings(), warnings);
  EXPECT_EQ(cm.geometries().size(), 4u);
  EXPECT_EQ(cm.numPairs(), 4);  // base_link-link2 is gone

  opt.strict = true;
  try {
    CollisionModel::fromUrdfString(xml, model, opt, "arm-with-mesh");
    FAIL() << "expected CollisionModelError";
  } catch (const CollisionModelError& e) {
    EXPECT_NE(std::string(e.what()).find("link 'link2'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("strict"), std::string::npos) << e.what();
  }
}

TEST(CollisionModel, BadInputIsRefusedWithTheCulpritNamed) {
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const CollisionModelError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // A model from another URDF.
  const std::string xml = test::readFile(MARMOT_COLLISION_ARM_URDF);
  std::string renamed = xml;
  for (std::size_t at; (at = renamed.find("\"link3\"")) != std::string::npos;) renamed.replace(at, 7, "\"forearm\"");
  const Model other = buildModelFromUrdfString(renamed);
  EXPECT_NE(message([&] { CollisionModel::fromUrdfString(xml, other); }).find("'forearm'"), std::string::npos);
  // A zero radius.
  std::string zero = xml;
  const std::string column = "radius=\"0.05\" length=\"0.7\"";
  zero.replace(zero.find(column), column.size(), "radius=\"0.0\" length=\"0.7\"");
  EXPECT_NE(message([&] { CollisionModel::fromUrdfString(zero, armModel()); }).find("link 'link1'"), std::string::npos);
  // A missing file, a geometry on an unknown link, duplicate names.
  EXPECT_NE(message([&] { CollisionModel::fromUrdfFile("/nonexistent/arm.urdf", armModel()); }).find("/nonexistent/arm.urdf"),
            std::string::npos);
  CollisionGeometry g;
  g.name = "g";
  g.link = "nowhere";
  g.shape = Shape::sphere(0.1);
  EXPECT_NE(message([&] { CollisionModel(armModel(), {g}); }).find("'nowhere'"), std::string::npos);
  g.link = "link1";
  EXPECT_NE(message([&] { CollisionModel(armModel(), {g, g}); }).find("named 'g'"), std::string::npos);
}

TEST(CollisionModel, DistancesAtZeroMatchHandComputation) {
  const CollisionModel cm = CollisionModel::fromUrdfFile(MARMOT_COLLISION_ARM_URDF, armModel());
  CollisionData data(cm);
  computeDistances(cm, data, VecX<double>::Zero(3));
  // base box top z = 0.1, x, y in [-0.2, 0.2]; link2 box bottom z = 0.57; ball at (0.6, 0, 0.6)
  // r 0.05; tool at (0.75, 0, 0.6) r 0.04; column axis x = y = 0, r 0.05, z in [0.1, 0.8].
  const std::vector<double> expected = {0.47, std::hypot(0.4, 0.5) - 0.05, std::hypot(0.55, 0.5) - 0.04,
                                        0.6 - 0.1, 0.75 - 0.09};
  ASSERT_EQ(data.distances.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) EXPECT_NEAR(data.distances[k].distance, expected[k], kTol) << cm.describePair(k);
  EXPECT_THROW(computeDistances(cm, data, VecX<double>::Zero(4)), std::invalid_argument);
}

// --- shared robots ------------------------------------------------------------------------------

TEST(CollisionModel, AnymalPrimitivesLoadWithoutWarnings) {
  MARMOT_REQUIRE_SHARED_ROBOT(path, "anymal.urdf");
  UrdfOptions uo;
  uo.floating_base = true;
  uo.on_warning = [](const std::string&) {};
  CollisionOptions opt;
  opt.strict = true;  // anymal has only boxes, cylinders and spheres
  const CollisionModel cm = CollisionModel::fromUrdfFile(path, buildModelFromUrdfFile(path, uo), opt);
  EXPECT_EQ(cm.geometries().size(), 41u);
  EXPECT_GT(cm.numPairs(), 0);
  for (const CollisionPair& p : cm.pairs()) EXPECT_NE(cm.geometries()[p.first].joint, cm.geometries()[p.second].joint);
  CollisionData data(cm);
  computeDistances(cm, data, neutralConfiguration(cm.model()));
  for (const SignedDistance& d : data.distances) EXPECT_TRUE(std::isfinite(d.distance));
  std::cout << "anymal: " << cm.geometries().size() << " geometries, " << cm.numPairs() << " active pairs\n";
}

TEST(CollisionModel, Ur5MeshesAreWarnedPerLink) {
  MARMOT_REQUIRE_SHARED_ROBOT(path, "ur5_robot.urdf");
  UrdfOptions uo;
  uo.on_warning = [](const std::string&) {};
  const Model model = buildModelFromUrdfFile(path, uo);
  std::vector<std::string> warnings;
  CollisionOptions opt;
  opt.on_warning = [&](const std::string& w) { warnings.push_back(w); };
  // Its meshes are package://example-robot-data/... files, absent here: each warning names one.
  opt.package_directories = {"/nonexistent/packages"};
  const CollisionModel cm = CollisionModel::fromUrdfFile(path, model, opt);
  EXPECT_EQ(warnings.size(), 7u);
  EXPECT_EQ(cm.geometries().size(), 1u);  // one box
  const std::string mesh_path = "example-robot-data/robots/ur_description/meshes/ur5/collision/";
  for (const std::string& w : warnings) {
    EXPECT_NE(w.find("link '"), std::string::npos) << w;
    EXPECT_NE(w.find("mesh 'package://" + mesh_path), std::string::npos) << w;
    EXPECT_NE(w.find("cannot be resolved"), std::string::npos) << w;
    EXPECT_NE(w.find("tried '/nonexistent/packages/" + mesh_path), std::string::npos) << w;
  }
  if (!warnings.empty()) std::cout << "ur5: " << warnings[0] << "\n";
  opt.strict = true;
  EXPECT_THROW(CollisionModel::fromUrdfFile(path, model, opt), CollisionModelError);
}

}  // namespace
}  // namespace marmot::constraints
