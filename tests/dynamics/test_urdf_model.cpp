// Building a Model from URDF, checked against numbers computed by hand: fixed-joint merging (mass,
// centre of mass, inertia by the parallel-axis theorem), joint kinds and axes, origins with rpy,
// free-flyers (URDF floating joint and UrdfOptions::floating_base), limits, joint order, lookup,
// coordinate names, neutral and random configurations, and warnings / strict mode.
// Models: tests/models/fixed_merge.urdf, tests/models/branched_arm.urdf and URDF strings below.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "marmot/dynamics/dynamics.hpp"
#include "support/test_models.hpp"

namespace marmot {
namespace {

constexpr double kTol = 1e-12;
constexpr double kInf = std::numeric_limits<double>::infinity();

Model loadProjectModel(const std::string& file, bool floating = false) {
  UrdfOptions opt;
  opt.floating_base = floating;
  opt.on_warning = [](const std::string&) {};
  return buildModelFromUrdfFile(test::projectModel(file), opt);
}

/// URDF origin: R = Rz(yaw) Ry(pitch) Rx(roll), then translation.
Eigen::Isometry3d urdfOrigin(double x, double y, double z, double roll, double pitch, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}
Eigen::Isometry3d rotation(const Eigen::Vector3d& axis, double angle) {
  return Eigen::Isometry3d(Eigen::AngleAxisd(angle, axis.normalized()));
}
Eigen::Isometry3d translation(const Eigen::Vector3d& axis, double d) {
  return Eigen::Isometry3d(Eigen::Translation3d(axis.normalized() * d));
}

void expectPlacement(const SE3<double>& M, const Eigen::Isometry3d& T, const std::string& what) {
  EXPECT_LT((M.R - T.linear()).cwiseAbs().maxCoeff(), kTol) << what << "\nR =\n" << M.R << "\nexpected\n" << T.linear();
  EXPECT_LT((M.p - T.translation()).cwiseAbs().maxCoeff(), kTol) << what << "\np = " << M.p.transpose()
                                                                  << "\nexpected " << T.translation().transpose();
}

/// Inertia about the combined centre of a set of bodies (mass, com, inertia about own com, all in
/// one frame), by the parallel-axis theorem: sum I_k + m_k (|d_k|^2 1 - d_k d_k^T), d_k = c_k - c.
Mat3<double> parallelAxisSum(const std::vector<double>& m, const std::vector<Vec3<double>>& c,
                             const std::vector<Mat3<double>>& I, const Vec3<double>& com) {
  Mat3<double> out = Mat3<double>::Zero();
  for (std::size_t k = 0; k < m.size(); ++k) {
    const Vec3<double> d = c[k] - com;
    out += I[k] + m[k] * (d.squaredNorm() * Mat3<double>::Identity() - d * d.transpose());
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Fixed joints

TEST(UrdfModel, FixedJointMergesChildInertiaIntoParentBody) {
  const Model model = loadProjectModel("fixed_merge.urdf");
  ASSERT_EQ(model.njoints(), 3);  // universe, hinge, after
  EXPECT_FALSE(model.hasJoint("mount"));
  const Inertia<double>& body = model.bodies[model.jointIndex("hinge")];
  // By hand: C's com in P is Rz(90°)(0.2, 0, 0) + (0, 0, 0.5) = (0, 0.2, 0.5); its inertia in P's
  // axes is diag(0.005, 0.004, 0.006) (x and y swap). Mass 2 + 1; com (2 (0.1,0,0) + (0,0.2,0.5)) / 3.
  EXPECT_NEAR(body.mass, 3.0, kTol);
  const Vec3<double> com(1.0 / 15.0, 1.0 / 15.0, 1.0 / 6.0);
  EXPECT_LT((body.com - com).cwiseAbs().maxCoeff(), kTol) << body.com.transpose();
  const Mat3<double> expected =
      parallelAxisSum({2.0, 1.0}, {Vec3<double>(0.1, 0, 0), Vec3<double>(0, 0.2, 0.5)},
                      {Vec3<double>(0.01, 0.02, 0.03).asDiagonal(), Vec3<double>(0.005, 0.004, 0.006).asDiagonal()}, com);
  EXPECT_LT((body.I - expected).cwiseAbs().maxCoeff(), kTol) << body.I << "\nexpected\n" << expected;
  // Two entries written out: Ixx = 0.015 + 2 (1/225 + 1/36) + (4/225 + 1/9) = 5/24,
  // Ixy = -(2 (1/30)(-1/15) + (-1/15)(2/15)) = 1/75.
  EXPECT_NEAR(body.I(0, 0), 5.0 / 24.0, kTol);
  EXPECT_NEAR(body.I(0, 1), 1.0 / 75.0, kTol);
  EXPECT_NEAR(model.totalMass(), 3.5, kTol);
}

TEST(UrdfModel, FixedJointKeepsFramesAndChildJointPlacement) {
  const Model model = loadProjectModel("fixed_merge.urdf");
  const JointIndex hinge = model.jointIndex("hinge");
  const Eigen::Isometry3d mount = urdfOrigin(0, 0, 0.5, 0, 0, std::numbers::pi / 2);
  for (const char* name : {"mount", "C"}) {
    ASSERT_TRUE(model.hasFrame(name)) << name;
    const Frame& f = model.frames[model.frameIndex(name)];
    EXPECT_EQ(f.parent_joint, hinge) << name;
    expectPlacement(f.placement, mount, name);
  }
  EXPECT_EQ(model.frames[model.frameIndex("mount")].type, FrameType::FixedJoint);
  EXPECT_EQ(model.frames[model.frameIndex("C")].type, FrameType::Body);
  // "after" hangs below the merged body: its placement in the hinge frame is mount * (0.3, 0, 0).
  const Joint& after = model.joints[model.jointIndex("after")];
  EXPECT_EQ(after.parent, hinge);
  expectPlacement(after.placement, mount * urdfOrigin(0.3, 0, 0, 0, 0, 0), "after");
  EXPECT_LT((after.placement.p - Vec3<double>(0, 0.3, 0.5)).cwiseAbs().maxCoeff(), kTol);
  // The root link of a fixed-base model is welded to the universe.
  EXPECT_EQ(model.frames[model.frameIndex("base")].parent_joint, 0);
}

// ---------------------------------------------------------------------------------------------
// Joint kinds, axes, origins

TEST(UrdfModel, JointKindsAndNormalisedAxes) {
  const Model model = loadProjectModel("branched_arm.urdf");
  EXPECT_EQ(model.nq, 5);
  EXPECT_EQ(model.nv, 5);
  const Joint& shoulder = model.joints[model.jointIndex("shoulder_yaw")];
  const Joint& elbow = model.joints[model.jointIndex("elbow")];
  const Joint& slider = model.joints[model.jointIndex("slider")];
  const Joint& aux = model.joints[model.jointIndex("aux_yaw")];
  EXPECT_EQ(shoulder.type, JointType::Revolute);
  EXPECT_TRUE(shoulder.bounded);
  EXPECT_EQ(elbow.type, JointType::Revolute);  // continuous
  EXPECT_FALSE(elbow.bounded);
  EXPECT_EQ(slider.type, JointType::Prismatic);
  EXPECT_LT((elbow.axis - Vec3<double>(2.0, 2.0, 1.0) / 3.0).cwiseAbs().maxCoeff(), kTol);
  EXPECT_LT((slider.axis - Vec3<double>(0, 2, 1) / std::sqrt(5.0)).cwiseAbs().maxCoeff(), kTol);
  EXPECT_LT((aux.axis - Vec3<double>(0.3, -0.5, 0.8) / std::sqrt(0.98)).cwiseAbs().maxCoeff(), kTol);
  EXPECT_NEAR(aux.axis.norm(), 1.0, 1e-15);
  for (const Joint& j : model.joints) EXPECT_EQ(j.nq, j.type == JointType::Universe ? 0 : 1) << j.name;
}

TEST(UrdfModel, JointAndInertialOriginsWithRpy) {
  const Model model = loadProjectModel("branched_arm.urdf");
  // Inertial origin with rpy: com at the origin's xyz, inertia rotated into the link frame.
  const Inertia<double>& upper = model.bodies[model.jointIndex("shoulder_yaw")];
  EXPECT_NEAR(upper.mass, 2.0, kTol);
  EXPECT_LT((upper.com - Vec3<double>(0.05, 0.01, 0.15)).cwiseAbs().maxCoeff(), kTol);
  Mat3<double> I_urdf;
  I_urdf << 0.03, 0.001, -0.002, 0.001, 0.025, 0.0015, -0.002, 0.0015, 0.012;
  const Mat3<double> R = urdfOrigin(0, 0, 0, 0.1, 0.2, -0.3).linear();
  EXPECT_LT((upper.I - R * I_urdf * R.transpose()).cwiseAbs().maxCoeff(), kTol);

  // Frame placements at a random q, by chaining the URDF origins and joint motions by hand.
  Data<double> data(model);
  VecX<double> q(model.nq);
  const auto at = [&](const char* joint) -> double& { return q[model.joints[model.jointIndex(joint)].idx_q]; };
  at("shoulder_yaw") = 0.7;
  at("elbow") = -2.1;
  at("slider") = 0.13;
  at("wrist") = 0.9;
  at("aux_yaw") = -0.4;
  forwardKinematics<double>(model, data, q);
  const Eigen::Isometry3d upper_arm = urdfOrigin(0.1, 0.02, 0.3, 0.2, -0.3, 0.5) * rotation({0, 0, 1}, 0.7);
  const Eigen::Isometry3d forearm = upper_arm * urdfOrigin(0, 0.05, 0.3, -0.4, 0.1, 0.7) * rotation({1, 1, 0.5}, -2.1);
  const Eigen::Isometry3d carriage = forearm * urdfOrigin(0.25, 0, 0.02, 0, 0.4, 0) * translation({0, 2, 1}, 0.13);
  const Eigen::Isometry3d tool = carriage * urdfOrigin(0.02, -0.03, 0.1, 0.3, 0.2, 0.1);
  const Eigen::Isometry3d finger = tool * urdfOrigin(0, 0, 0.08, 0, 0, -0.6) * rotation({0, 1, 0}, 0.9);
  const Eigen::Isometry3d side = upper_arm * urdfOrigin(0.04, -0.06, 0.2, 0.8, 0, -0.2) * rotation({0.3, -0.5, 0.8}, -0.4);
  const std::pair<const char*, Eigen::Isometry3d> expected[] = {
      {"upper_arm", upper_arm}, {"forearm", forearm},   {"carriage", carriage}, {"tool_mount", tool},
      {"tool", tool},           {"finger", finger},     {"wrist", finger},      {"side_arm", side}};
  for (const auto& [name, T] : expected) expectPlacement(framePlacement<double>(model, data, model.frameIndex(name)), T, name);
}

// ---------------------------------------------------------------------------------------------
// Free-flyers

constexpr const char* kFloatingJointUrdf = R"(<?xml version="1.0"?>
<robot name="floater">
  <link name="world"/>
  <joint name="float" type="floating">
    <parent link="world"/><child link="torso"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
  </joint>
  <link name="torso">
    <inertial><origin xyz="0 0 0.1"/><mass value="5"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <joint name="neck" type="revolute">
    <parent link="torso"/><child link="head"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="5" velocity="2"/>
  </joint>
  <link name="head">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
</robot>)";

TEST(UrdfModel, FreeFlyerFromUrdfFloatingJoint) {
  std::vector<std::string> warnings;
  UrdfOptions opt;
  opt.on_warning = [&](const std::string& w) { warnings.push_back(w); };
  const Model model = buildModelFromUrdfString(kFloatingJointUrdf, opt);
  EXPECT_TRUE(warnings.empty()) << warnings.front();  // the massless "world" root is welded, not moved
  ASSERT_EQ(model.njoints(), 3);
  EXPECT_TRUE(model.hasFreeFlyerRoot());
  const Joint& ff = model.joints[1];
  EXPECT_EQ(ff.name, "float");
  EXPECT_EQ(ff.type, JointType::FreeFlyer);
  EXPECT_EQ(model.nq, 8);
  EXPECT_EQ(model.nv, 7);
  const std::vector<std::string> q_names = {"float/x",  "float/y",  "float/z",  "float/qx",
                                            "float/qy", "float/qz", "float/qw", "neck"};
  const std::vector<std::string> v_names = {"float/vx", "float/vy", "float/vz", "float/wx",
                                            "float/wy", "float/wz", "neck"};
  EXPECT_EQ(model.q_names, q_names);
  EXPECT_EQ(model.v_names, v_names);
  // The joint origin is the placement at q = neutral; q moves the torso relative to it.
  const VecX<double> q0 = neutralConfiguration(model);
  EXPECT_EQ(q0, (VecX<double>(8) << 0, 0, 0, 0, 0, 0, 1, 0).finished());
  Data<double> data(model);
  VecX<double> q = q0;
  q.head<3>() << 1.0, 2.0, 3.0;
  q.segment<4>(3) << 0, 0, std::sin(0.25), std::cos(0.25);  // 0.5 rad about z
  forwardKinematics<double>(model, data, q);
  const Eigen::Isometry3d torso = urdfOrigin(0, 0, 0.5, 0, 0, 0) * urdfOrigin(1, 2, 3, 0, 0, 0.5);
  expectPlacement(framePlacement<double>(model, data, model.frameIndex("torso")), torso, "torso");
  EXPECT_NEAR(model.bodies[1].mass, 5.0, kTol);
  EXPECT_TRUE(std::isinf(model.effort_limit[0]));
}

TEST(UrdfModel, FreeFlyerFromFloatingBaseOption) {
  const Model model = loadProjectModel("branched_arm.urdf", true);
  EXPECT_TRUE(model.hasFreeFlyerRoot());
  EXPECT_EQ(model.joints[1].name, "root_joint");
  EXPECT_EQ(model.joints[1].type, JointType::FreeFlyer);
  EXPECT_EQ(model.nq, 12);
  EXPECT_EQ(model.nv, 11);
  // The root link's inertia is the free-flyer's body (it is dropped on a fixed base).
  EXPECT_NEAR(model.bodies[1].mass, 3.0, kTol);
  EXPECT_LT((model.bodies[1].com - Vec3<double>(0, 0, 0.05)).cwiseAbs().maxCoeff(), kTol);
  EXPECT_EQ(model.frames[model.frameIndex("base_link")].parent_joint, 1);
  EXPECT_EQ(model.q_names[0], "root_joint/x");
  EXPECT_EQ(model.q_names[6], "root_joint/qw");
  EXPECT_EQ(model.v_names[5], "root_joint/wz");
  EXPECT_NEAR(model.totalMass(), 3.0 + 2.0 + 1.2 + 0.5 + 0.3 + 0.1 + 0.8, kTol);
  const Model fixed = loadProjectModel("branched_arm.urdf", false);
  EXPECT_NEAR(fixed.totalMass(), 2.0 + 1.2 + 0.5 + 0.3 + 0.1 + 0.8, kTol);
  for (int k = 0; k < 6; ++k) {
    EXPECT_TRUE(std::isinf(model.velocity_limit[k]));
    EXPECT_TRUE(std::isinf(model.effort_limit[k]));
  }
}

// ---------------------------------------------------------------------------------------------
// Limits, order, lookup, names

TEST(UrdfModel, PositionVelocityAndEffortLimits) {
  const Model model = loadProjectModel("branched_arm.urdf");
  struct Expected {
    const char* joint;
    double lower, upper, velocity, effort;
  };
  const Expected expected[] = {{"shoulder_yaw", -2.5, 2.5, 3, 50},
                               {"elbow", -kInf, kInf, 4, 30},  // continuous: unbounded position
                               {"slider", -0.1, 0.2, 0.5, 100},
                               {"wrist", 0.2, 1.4, 6, 5},
                               {"aux_yaw", -1.0, 1.0, 2, 20}};
  for (const Expected& e : expected) {
    const Joint& j = model.joints[model.jointIndex(e.joint)];
    EXPECT_EQ(model.lower_position[j.idx_q], e.lower) << e.joint;
    EXPECT_EQ(model.upper_position[j.idx_q], e.upper) << e.joint;
    EXPECT_EQ(model.velocity_limit[j.idx_v], e.velocity) << e.joint;
    EXPECT_EQ(model.effort_limit[j.idx_v], e.effort) << e.joint;
  }
}

// Depth-first from the root; siblings in urdfdom's order, alphabetical by joint name, which is
// Pinocchio's order too (urdf.hpp). upper_arm has two child joints: "elbow" (first in the
// document, subtree elbow, slider, wrist) and "aux_yaw" (later in the document, alphabetically
// first), so aux_yaw comes first.
TEST(UrdfModel, JointOrderIsDepthFirstWithSiblingsInPinocchioOrder) {
  const Model model = loadProjectModel("branched_arm.urdf");
  std::vector<std::string> names;
  for (const Joint& j : model.joints) names.push_back(j.name);
  const std::vector<std::string> expected = {"universe", "shoulder_yaw", "aux_yaw", "elbow", "slider", "wrist"};
  EXPECT_EQ(names, expected);
  EXPECT_EQ(model.q_names, std::vector<std::string>(expected.begin() + 1, expected.end()));
  EXPECT_EQ(model.v_names, model.q_names);
}

TEST(UrdfModel, TreeStructureIsIndependentOfOrder) {
  const Model model = loadProjectModel("branched_arm.urdf");
  const auto idx = [&](const char* n) { return model.jointIndex(n); };
  EXPECT_EQ(model.joints[idx("shoulder_yaw")].parent, 0);
  EXPECT_EQ(model.joints[idx("elbow")].parent, idx("shoulder_yaw"));
  EXPECT_EQ(model.joints[idx("aux_yaw")].parent, idx("shoulder_yaw"));
  EXPECT_EQ(model.joints[idx("slider")].parent, idx("elbow"));
  EXPECT_EQ(model.joints[idx("wrist")].parent, idx("slider"));  // through the fixed tool_mount
  for (JointIndex i = 1; i < model.njoints(); ++i) {
    EXPECT_LT(model.joints[i].parent, i);
    EXPECT_EQ(model.joints[i].idx_q, i - 1);
    EXPECT_EQ(model.q_names[model.joints[i].idx_q], model.joints[i].name);
  }
  const std::vector<JointIndex> wrist_support = {idx("shoulder_yaw"), idx("elbow"), idx("slider"), idx("wrist")};
  EXPECT_EQ(model.supports[idx("wrist")], wrist_support);
  EXPECT_EQ(model.parent_dof[model.joints[idx("aux_yaw")].idx_v], model.joints[idx("shoulder_yaw")].idx_v);
}

TEST(UrdfModel, LookupByName) {
  const Model model = loadProjectModel("branched_arm.urdf");
  EXPECT_EQ(model.name, "branched_arm");
  EXPECT_EQ(model.joints[model.jointIndex("wrist")].name, "wrist");
  EXPECT_TRUE(model.hasJoint("slider"));
  EXPECT_FALSE(model.hasJoint("tool_mount"));  // fixed joints are frames
  EXPECT_TRUE(model.hasFrame("tool_mount"));
  EXPECT_FALSE(model.hasFrame("no_such_frame"));
  const Frame& tool = model.frames[model.frameIndex("tool")];
  EXPECT_EQ(tool.type, FrameType::Body);
  EXPECT_EQ(tool.parent_joint, model.jointIndex("slider"));
  const Frame& wrist = model.frames[model.frameIndex("wrist")];
  EXPECT_EQ(wrist.type, FrameType::Joint);
  EXPECT_EQ(wrist.parent_joint, model.jointIndex("wrist"));
  // Every link and every joint has a frame.
  for (const char* link : {"base_link", "upper_arm", "forearm", "carriage", "tool", "finger", "side_arm"})
    EXPECT_TRUE(model.hasFrame(link)) << link;
  for (const Joint& j : model.joints) EXPECT_TRUE(model.hasFrame(j.name)) << j.name;
}

TEST(UrdfModel, NeutralAndRandomConfigurationsWithinLimits) {
  const Model model = loadProjectModel("branched_arm.urdf", true);
  const VecX<double> q0 = neutralConfiguration(model);
  // Free-flyer at the identity; wrist's range [0.2, 1.4] excludes 0, so its neutral is the middle.
  EXPECT_EQ(q0.head<7>(), (VecX<double>(7) << 0, 0, 0, 0, 0, 0, 1).finished());
  EXPECT_NEAR(q0[model.joints[model.jointIndex("wrist")].idx_q], 0.8, kTol);
  EXPECT_EQ(q0[model.joints[model.jointIndex("elbow")].idx_q], 0.0);
  EXPECT_EQ(q0[model.joints[model.jointIndex("slider")].idx_q], 0.0);
  std::mt19937 rng(1);
  const int elbow = model.joints[model.jointIndex("elbow")].idx_q;
  for (int trial = 0; trial < 1000; ++trial) {
    const VecX<double> q = randomConfiguration(model, rng);
    for (int i = 0; i < model.nq; ++i) {
      ASSERT_GE(q[i], model.lower_position[i]) << model.q_names[i];
      ASSERT_LE(q[i], model.upper_position[i]) << model.q_names[i];
    }
    ASSERT_NEAR(q.segment<4>(3).norm(), 1.0, 1e-15);
    ASSERT_LE(q.head<3>().cwiseAbs().maxCoeff(), 1.0);  // unbounded translation in [-1, 1]
    ASSERT_LE(std::abs(q[elbow]), std::numbers::pi);   // continuous joint in [-pi, pi]
  }
}

// ---------------------------------------------------------------------------------------------
// Warnings and strict mode

constexpr const char* kMasslessMiddleLinkUrdf = R"(<?xml version="1.0"?>
<robot name="massless_middle">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="empty_link"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="empty_link"/>
  <joint name="j2" type="revolute">
    <parent link="empty_link"/><child link="heavy"/>
    <origin xyz="0.5 0 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="heavy">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
</robot>)";

constexpr const char* kTriangleInequalityUrdf = R"(<?xml version="1.0"?>
<robot name="flat_body">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="flat"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="flat">
    <inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.5"/></inertial>
  </link>
</robot>)";

void expectOneWarningNaming(const char* urdf, const std::string& culprit) {
  std::vector<std::string> seen;
  UrdfOptions opt;
  opt.on_warning = [&](const std::string& w) { seen.push_back(w); };
  const Model model = buildModelFromUrdfString(urdf, opt);
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_NE(seen[0].find("'" + culprit + "'"), std::string::npos) << seen[0];
  EXPECT_EQ(model.warnings, seen);
  // Strict mode turns the same warning into an error that names the link.
  opt.strict = true;
  try {
    buildModelFromUrdfString(urdf, opt);
    ADD_FAILURE() << "strict mode accepted a URDF that warns about " << culprit;
  } catch (const UrdfError& e) {
    EXPECT_NE(std::string(e.what()).find("'" + culprit + "'"), std::string::npos) << e.what();
  }
}

TEST(UrdfModel, MasslessLinkWarnsNamingTheLinkAndStrictModeThrows) {
  expectOneWarningNaming(kMasslessMiddleLinkUrdf, "empty_link");
}

TEST(UrdfModel, TriangleInequalityWarnsNamingTheLinkAndStrictModeThrows) {
  expectOneWarningNaming(kTriangleInequalityUrdf, "flat");
}

TEST(UrdfModel, WarningsGoToStderrWithoutHandler) {
  ::testing::internal::CaptureStderr();
  const Model model = buildModelFromUrdfString(kMasslessMiddleLinkUrdf);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("empty_link"), std::string::npos) << err;
  ASSERT_EQ(model.warnings.size(), 1u);
}

TEST(UrdfModel, PhysicalProjectModelsLoadWithoutWarnings) {
  for (const char* file : {"branched_arm.urdf", "fixed_merge.urdf"}) {
    UrdfOptions opt;
    opt.strict = true;
    EXPECT_NO_THROW(buildModelFromUrdfFile(test::projectModel(file), opt)) << file;
  }
}

}  // namespace
}  // namespace marmot
