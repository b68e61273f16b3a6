// The generated MARM URDF: it parses (strict), has the right names, counts, masses, limits, and
// primitive collision geometry on every link; bad parameters are refused naming the parameter.
#include <gtest/gtest.h>

#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <set>
#include <string>

#include "marmot/dynamics/dynamics.hpp"
#include "marmot/problems/marm/marm_posture.hpp"
#include "marmot/problems/marm/marm_urdf.hpp"

namespace marmot::marm {
namespace {

constexpr double kMassTol = 1e-9;  // kg: the URDF masses are sums of shortest round-trip decimals

class MarmVariants : public ::testing::TestWithParam<MarmVariant> {};

std::string variantName(const ::testing::TestParamInfo<MarmVariant>& info) {
  std::string name = toString(info.param);
  for (char& c : name)
    if (c == '-') c = '_';
  return "v" + name;
}

TEST_P(MarmVariants, ParsesStrictlyWithoutWarnings) {
  MarmParameters p = MarmParameters::preset(MarmPreset::Final, GetParam());
  for (std::optional<int> tile : {std::optional<int>{}, std::optional<int>{1}, std::optional<int>{3}}) {
    p.tile_on_arm = tile;
    std::vector<std::string> warnings;
    UrdfOptions options;
    options.floating_base = true;
    options.strict = true;
    options.on_warning = [&warnings](const std::string& w) { warnings.push_back(w); };
    const Model model = buildModelFromUrdfString(marmUrdf(p), options, "marm");
    EXPECT_TRUE(warnings.empty()) << warnings.front();
    EXPECT_TRUE(model.warnings.empty());
    EXPECT_TRUE(model.hasFreeFlyerRoot());
  }
}

TEST_P(MarmVariants, JointNamesAndCountPerLimb) {
  const MarmVariant variant = GetParam();
  const int n = variant == MarmVariant::SevenDofOffset ? 7 : 6;
  EXPECT_EQ(jointsPerLimb(variant), n);
  const Model model = marmModel(MarmParameters::preset(MarmPreset::Final, variant), false);
  EXPECT_EQ(model.nq, 3 * n);
  EXPECT_EQ(model.nv, 3 * n);
  EXPECT_EQ(model.njoints(), 1 + 3 * n);  // the universe and the revolute joints
  for (int arm = 1; arm <= 3; ++arm) {
    for (int k = 1; k <= n; ++k) {
      const std::string name = "arm_" + std::to_string(arm) + "_joint_" + std::to_string(k);
      ASSERT_TRUE(model.hasJoint(name)) << name;
      EXPECT_EQ(model.joints[model.jointIndex(name)].type, JointType::Revolute) << name;
    }
    EXPECT_FALSE(model.hasJoint("arm_" + std::to_string(arm) + "_joint_" + std::to_string(n + 1)));
    EXPECT_TRUE(model.hasFrame("arm_" + std::to_string(arm) + "_TCP"));
  }
  EXPECT_TRUE(model.hasFrame("pelvis"));
}

TEST_P(MarmVariants, EffortVelocityAndPositionLimits) {
  const MarmVariant variant = GetParam();
  const MarmParameters p = MarmParameters::preset(MarmPreset::Final, variant);
  const Model model = marmModel(p, true);
  const std::vector<MarmJointRole> roles = limbJointRoles(variant);
  for (int arm = 1; arm <= 3; ++arm)
    for (std::size_t k = 0; k < roles.size(); ++k) {
      const Joint& j = model.joints[model.jointIndex(marmJointName(arm, static_cast<int>(k) + 1))];
      const MarmJointRole r = roles[k];
      const bool large = r == MarmJointRole::HipYaw || r == MarmJointRole::HipPitch || r == MarmJointRole::ThighYaw ||
                         r == MarmJointRole::Knee;
      EXPECT_EQ(model.effort_limit[j.idx_v], large ? 200.0 : 100.0) << j.name << " " << toString(r);
      EXPECT_EQ(model.velocity_limit[j.idx_v], large ? 3.0 : 5.0) << j.name;
      EXPECT_TRUE(j.bounded) << j.name;
      EXPECT_LT(model.lower_position[j.idx_q], model.upper_position[j.idx_q]) << j.name;
      // The start posture and the straight limb are inside the limits.
      for (double angle : {0.0, r == MarmJointRole::HipPitch ? kStandingHipPitch
                                : r == MarmJointRole::Knee     ? kStandingKnee
                                : r == MarmJointRole::WristPitch ? kStandingWristPitch
                                                                 : 0.0}) {
        EXPECT_GE(angle, model.lower_position[j.idx_q]) << j.name;
        EXPECT_LE(angle, model.upper_position[j.idx_q]) << j.name;
      }
    }
  const Joint& wrist = model.joints[model.jointIndex(marmJointName(1, jointNumber(variant, MarmJointRole::WristPitch)))];
  EXPECT_EQ(model.upper_position[wrist.idx_q], variant == MarmVariant::SixDofInline ? 1.8 : 2.6);
}

TEST_P(MarmVariants, TotalMassFinalBreadboardAndTile) {
  const MarmVariant variant = GetParam();
  const double extra = variant == MarmVariant::SevenDofOffset ? 3 * 3.0 : 0.0;  // thigh yaw modules
  MarmParameters p = MarmParameters::preset(MarmPreset::Final, variant);
  EXPECT_NEAR(marmModel(p).totalMass(), 94.4 + extra, kMassTol);
  EXPECT_NEAR(p.totalMass(), 94.4 + extra, kMassTol);
  p.tile_on_arm = 2;
  EXPECT_NEAR(marmModel(p).totalMass(), 94.4 + 12.0 + extra, kMassTol);
  MarmParameters b = MarmParameters::preset(MarmPreset::Breadboard, variant);
  EXPECT_NEAR(marmModel(b).totalMass(), 90.0 + extra, kMassTol);
  b.tile_on_arm = 1;
  EXPECT_NEAR(marmModel(b).totalMass(), 102.0 + extra, kMassTol);
}

TEST_P(MarmVariants, PelvisAndLimbMassesOfThePrototype) {
  const MarmParameters p = MarmParameters::preset(MarmPreset::Final, GetParam());
  const Model model = marmModel(p, false);  // fixed base: the pelvis is the universe's body
  Data<double> data(model);
  // Subtree mass of each hip yaw joint = one limb.
  centerOfMass(model, data, VecX<double>(VecX<double>::Zero(model.nq)));
  for (int arm = 1; arm <= 3; ++arm)
    EXPECT_NEAR(data.subtree_mass[model.jointIndex(marmJointName(arm, 1))], p.limbTotalMass(), kMassTol);
  // Model::totalMass leaves out the universe's body, which a fixed base merges the pelvis into.
  EXPECT_NEAR(model.totalMass(), 3 * p.limbTotalMass(), kMassTol);
  EXPECT_NEAR(marmModel(p, true).totalMass() - 3 * p.limbTotalMass(), 25.1, kMassTol);
}

TEST_P(MarmVariants, EveryLinkHasPrimitiveCollisionAndVisualGeometry) {
  MarmParameters p = MarmParameters::preset(MarmPreset::Final, GetParam());
  p.tile_on_arm = 3;
  const std::string xml = marmUrdf(p);
  const urdf::ModelInterfaceSharedPtr robot = urdf::parseURDF(xml);
  ASSERT_TRUE(robot) << "urdfdom refused the generated URDF";
  const std::size_t expected_links = 1 + 3 * (jointsPerLimb(GetParam()) + 1) + 1;  // pelvis, limbs + TCPs, tile
  EXPECT_EQ(robot->links_.size(), expected_links);
  for (const auto& [name, link] : robot->links_) {
    ASSERT_FALSE(link->collision_array.empty()) << name << " has no collision geometry";
    ASSERT_FALSE(link->visual_array.empty()) << name << " has no visual geometry";
    EXPECT_EQ(link->collision_array.size(), link->visual_array.size()) << name;
    for (const auto& c : link->collision_array) {
      ASSERT_TRUE(c->geometry) << name;
      const int type = c->geometry->type;
      EXPECT_TRUE(type == urdf::Geometry::CYLINDER || type == urdf::Geometry::BOX || type == urdf::Geometry::SPHERE)
          << name << " has a non-primitive collision geometry";
    }
    ASSERT_TRUE(link->inertial) << name << " has no inertial";
    EXPECT_GT(link->inertial->mass, 0.0) << name;
  }
  EXPECT_EQ(robot->getRoot()->name, "pelvis");
  ASSERT_TRUE(robot->getJoint("tile_joint"));
  EXPECT_EQ(robot->getJoint("tile_joint")->parent_link_name, "arm_3_TCP");
  EXPECT_EQ(robot->getJoint("tile_joint")->type, urdf::Joint::FIXED);
}

INSTANTIATE_TEST_SUITE_P(Marm, MarmVariants,
                         ::testing::Values(MarmVariant::SixDofOffset, MarmVariant::SixDofInline,
                                           MarmVariant::SevenDofOffset),
                         variantName);

TEST(MarmUrdf, LinkLengthsChangeTheModel) {
  MarmParameters p;
  p.thigh_length = 0.6;
  p.shin_length = 0.5;
  const Model model = marmModel(p, false);
  const Joint& knee = model.joints[model.jointIndex(marmJointName(1, 3))];
  EXPECT_NEAR(knee.placement.p.z(), -0.6, 1e-15);  // hip pitch axis to knee axis
  const Joint& wrist_yaw = model.joints[model.jointIndex(marmJointName(1, 4))];
  const Joint& wrist_pitch = model.joints[model.jointIndex(marmJointName(1, 5))];
  EXPECT_NEAR(-(wrist_yaw.placement.p.z() + wrist_pitch.placement.p.z()), 0.5, 1e-15);  // knee to wrist pitch
}

TEST(MarmUrdf, NumbersRoundTrip) {
  MarmParameters p;
  p.thigh_length = 0.1 + 0.2;  // 0.30000000000000004: must survive the text
  const Model model = marmModel(p, false);
  EXPECT_EQ(model.joints[model.jointIndex(marmJointName(2, 3))].placement.p.z(), -(0.1 + 0.2));
}

TEST(MarmUrdf, RefusesBadParametersNamingThem) {
  const auto message = [](const MarmParameters& p) -> std::string {
    try {
      marmUrdf(p);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(accepted)";
  };
  MarmParameters p;
  p.thigh_length = -0.1;
  EXPECT_NE(message(p).find("thigh_length"), std::string::npos) << message(p);
  p = {};
  p.shin_length = std::nan("");
  EXPECT_NE(message(p).find("shin_length"), std::string::npos) << message(p);
  p = {};
  p.thigh_length = 1e300;  // finite, but its inertias overflowed to "-nan" in the URDF
  EXPECT_NE(message(p).find("thigh_length must be at most 100 m"), std::string::npos) << message(p);
  p = {};
  p.shin_length = 0.1;  // shorter than the wrist yaw module
  EXPECT_NE(message(p).find("wrist_yaw_length"), std::string::npos) << message(p);
  p = {};
  p.tile_on_arm = 4;
  EXPECT_NE(message(p).find("tile_on_arm"), std::string::npos) << message(p);
  p = {};
  p.limb_mass_shares.thigh += 0.1;
  EXPECT_NE(message(p).find("limb_mass_shares"), std::string::npos) << message(p);
  p = {};
  p.hip_pitch_lower = 2.0;
  EXPECT_NE(message(p).find("hip_pitch_lower"), std::string::npos) << message(p);
  try {
    parseMarmVariant("5dof");
    FAIL() << "accepted 5dof";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("6dof-offset"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parseMarmPreset("prototype"), std::invalid_argument);
  EXPECT_THROW(marmJointName(0, 1), std::invalid_argument);
  EXPECT_THROW(jointNumber(MarmVariant::SixDofOffset, MarmJointRole::ThighYaw), std::invalid_argument);
}

TEST(MarmUrdf, VariantNamesRoundTrip) {
  for (MarmVariant v : allMarmVariants()) EXPECT_EQ(parseMarmVariant(toString(v)), v);
  EXPECT_EQ(parseMarmPreset("breadboard"), MarmPreset::Breadboard);
  EXPECT_EQ(jointNumber(MarmVariant::SevenDofOffset, MarmJointRole::ThighYaw), 3);
  EXPECT_EQ(jointNumber(MarmVariant::SevenDofOffset, MarmJointRole::DistalYaw), 7);
  EXPECT_EQ(jointNumber(MarmVariant::SixDofInline, MarmJointRole::WristPitch), 5);
}

}  // namespace
}  // namespace marmot::marm
