// makeOracleUrdf and MujocoModel on small inline URDFs: each correction is needed (MuJoCo refuses
// the raw URDF) and sufficient (both load it and agree), and bad input gets a clear error.
#include <gtest/gtest.h>

#include <stdexcept>

#include "marmot/dynamics/dynamics.hpp"
#include "support/mujoco_model.hpp"

namespace marmot {
namespace {

// A base with one revolute joint to `tip`; `tip_inertial` is the tip's <inertial> (may be empty)
// and `tip_extra` more children of the tip link (visuals, collisions).
std::string twoLinkUrdf(const std::string& tip_inertial, const std::string& tip_extra = "") {
  return R"(<robot name="two_link">
  <link name="base"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="hinge" type="revolute"><parent link="base"/><child link="tip"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <link name="tip">)" + tip_inertial + tip_extra + R"(</link>
</robot>)";
}

const char* kRegularInertial =
    R"(<inertial><origin xyz="0.1 0 0"/><mass value="0.5"/><inertia ixx="0.01" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial>)";

Model quietModel(const std::string& xml) {
  UrdfOptions options;
  options.on_warning = [](const std::string&) {};
  return buildModelFromUrdfString(xml, options);
}

/// MuJoCo's refusal of the uncorrected URDF, which makes the correction necessary.
void expectMujocoRefuses(const std::string& raw, const std::string& why) {
  try {
    test::MujocoModel mujoco(raw, quietModel(raw));
    ADD_FAILURE() << "MuJoCo accepted the raw URDF";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("MuJoCo refused the model"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
  }
}

bool mentions(const std::vector<std::string>& fixes, const std::string& word) {
  for (const std::string& f : fixes)
    if (f.find(word) != std::string::npos) return true;
  return false;
}

TEST(MakeOracleUrdf, GivesAMasslessMovingLinkATinyMassThatMujocoAccepts) {
  const std::string raw = twoLinkUrdf("");
  expectMujocoRefuses(raw, "mass and inertia of moving bodies");
  const test::OracleUrdf fixed = test::makeOracleUrdf(raw, false);
  EXPECT_TRUE(mentions(fixed.fixes, "'tip' moves but has no mass"));
  UrdfOptions strict;
  strict.strict = true;  // no more massless-link warning
  const Model model = buildModelFromUrdfString(fixed.xml, strict);
  EXPECT_DOUBLE_EQ(model.bodies[1].mass, 1e-6);
  const test::MujocoModel mujoco(fixed.xml, model);
  Data<double> data(model);
  const VecX<double> q = VecX<double>::Constant(1, 0.3), v = VecX<double>::Constant(1, -0.7);
  const VecX<double> tau = VecX<double>::Constant(1, 1e-9);
  const VecX<double> ddq = aba(model, data, q, v, tau);
  EXPECT_NEAR(ddq[0], mujoco.forwardDynamics(q, v, tau)[0], 1e-9 * std::abs(ddq[0]));
}

TEST(MakeOracleUrdf, AddsTheSmallestDiagonalShiftToAnInertiaBreakingTheTriangleInequality) {
  // Principal moments (0.01, 0.01, 0.05): C - A - B = 0.03.
  const std::string raw = twoLinkUrdf(
      R"(<inertial><mass value="0.5"/><inertia ixx="0.01" iyy="0.01" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial>)");
  expectMujocoRefuses(raw, "A + B >= C");
  const test::OracleUrdf fixed = test::makeOracleUrdf(raw, false);
  ASSERT_TRUE(mentions(fixed.fixes, "break A + B >= C"));
  UrdfOptions strict;
  strict.strict = true;
  const Model model = buildModelFromUrdfString(fixed.xml, strict);
  const double delta = 0.03 + 1e-10 * 0.05;
  EXPECT_NEAR(model.bodies[1].I(0, 0), 0.01 + delta, 1e-15);
  EXPECT_NEAR(model.bodies[1].I(2, 2), 0.05 + delta, 1e-15);
  EXPECT_NO_THROW(test::MujocoModel(fixed.xml, model));
}

TEST(MakeOracleUrdf, StripsVisualAndCollisionMeshesMujocoWouldOpen) {
  const std::string mesh = R"(<geometry><mesh filename="package://absent/tip.stl"/></geometry>)";
  const std::string raw =
      twoLinkUrdf(kRegularInertial, "<visual>" + mesh + "</visual><collision>" + mesh + "</collision>");
  expectMujocoRefuses(raw, "tip.stl");
  const test::OracleUrdf fixed = test::makeOracleUrdf(raw, false);
  EXPECT_TRUE(mentions(fixed.fixes, "removed 1 <visual> and 1 <collision>"));
  EXPECT_EQ(fixed.xml.find("tip.stl"), std::string::npos);
  EXPECT_NO_THROW(test::MujocoModel(fixed.xml, quietModel(fixed.xml)));
}

TEST(MakeOracleUrdf, FloatingBaseBecomesAMarmotFreeFlyerAndAMujocoFreeJoint) {
  const test::OracleUrdf fixed = test::makeOracleUrdf(twoLinkUrdf(kRegularInertial), true);
  const Model model = quietModel(fixed.xml);  // floating_base = false: the joint is in the URDF
  ASSERT_TRUE(model.hasFreeFlyerRoot());
  EXPECT_EQ(model.joints[1].name, test::kOracleRootJoint);
  EXPECT_EQ(model.nq, 8);
  const test::MujocoModel mujoco(fixed.xml, model);
  EXPECT_EQ(mujoco.dofOfVelocity().size(), 7u);
}

TEST(MakeOracleUrdf, RejectsWhatIsNotAUrdfWithAClearMessage) {
  try {
    test::makeOracleUrdf("<mujoco model='x'/>", false);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not <robot>"), std::string::npos) << e.what();
  }
  EXPECT_THROW(test::makeOracleUrdf("<robot name='x'><link name='a'>", false), std::runtime_error);
  EXPECT_THROW(test::makeOracleUrdf("<robot name='x'><link name='a'/><link name='b'/></robot>", false),
               std::runtime_error);  // two roots
}

TEST(MujocoModel, RefusesAMarmotModelBuiltFromAnotherUrdf) {
  const test::OracleUrdf fixed = test::makeOracleUrdf(twoLinkUrdf(kRegularInertial), false);
  UrdfOptions floating;
  floating.floating_base = true;  // marmot's own free-flyer: not in the string MuJoCo loads
  floating.on_warning = [](const std::string&) {};
  const Model model = buildModelFromUrdfString(fixed.xml, floating);
  try {
    test::MujocoModel mujoco(fixed.xml, model);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("nq"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace marmot
