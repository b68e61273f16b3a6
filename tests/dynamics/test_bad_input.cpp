// Bad input gets an exception of a documented type whose message names the culprit: one test per
// case. URDFs are small strings (or temporary files) below; the dynamics cases use
// tests/models/branched_arm.urdf, fixed and floating.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <unistd.h>

#include "marmot/dynamics/dynamics.hpp"
#include "support/test_models.hpp"

namespace marmot {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Runs f, expecting an exception of type E whose what() contains every one of `parts`.
template <class E, class F>
void expectThrowNaming(F&& f, std::initializer_list<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "no exception thrown";
  } catch (const E& e) {
    const std::string what = e.what();
    for (const std::string& p : parts) EXPECT_NE(what.find(p), std::string::npos) << "'" << p << "' not in: " << what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
}

Model quietModel(bool floating) {
  UrdfOptions opt;
  opt.floating_base = floating;
  opt.on_warning = [](const std::string&) {};
  return buildModelFromUrdfFile(test::projectModel("branched_arm.urdf"), opt);
}

Model quietModelFromString(const std::string& xml) {
  UrdfOptions opt;
  opt.on_warning = [](const std::string&) {};
  return buildModelFromUrdfString(xml, opt);
}

/// One-link robot whose link inertial and joint are spliced in.
std::string oneJointUrdf(const std::string& inertial, const std::string& joint_extra,
                         const std::string& type = "revolute") {
  return R"(<?xml version="1.0"?>
<robot name="one_joint">
  <link name="base"/>
  <joint name="hinge" type=")" +
         type + R"(">
    <parent link="base"/><child link="arm"/>
    <axis xyz="0 0 1"/>)" +
         joint_extra + R"(
  </joint>
  <link name="arm">)" +
         inertial + R"(</link>
</robot>)";
}
const std::string kGoodInertial =
    R"(<inertial><origin xyz="0.1 0 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>)";
const std::string kGoodLimit = R"(<limit lower="-1" upper="1" effort="1" velocity="1"/>)";

/// A file in the temporary directory, removed at the end of the test.
class TempFile {
 public:
  TempFile(const std::string& name, const std::string& contents)
      : path_((std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_" + name)).string()) {
    std::ofstream(path_) << contents;
  }
  ~TempFile() { std::filesystem::remove(path_); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// ---------------------------------------------------------------------------------------------
// URDF

TEST(BadInput, MissingFileNamesThePath) {
  const std::string path = "/nonexistent/marmot/robot_that_is_not_there.urdf";
  expectThrowNaming<UrdfError>([&] { buildModelFromUrdfFile(path); }, {path});
}

TEST(BadInput, MalformedXmlNamesTheFile) {
  const TempFile file("malformed.urdf", "<robot name=\"broken\"><link name=\"a\"></robot");
  expectThrowNaming<UrdfError>([&] { buildModelFromUrdfFile(file.path()); }, {file.path(), "could not be parsed"});
}

TEST(BadInput, MalformedXmlStringNamesTheSource) {
  expectThrowNaming<UrdfError>([] { buildModelFromUrdfString("<robot><link", {}, "my_robot.xml"); },
                               {"my_robot.xml"});
}

TEST(BadInput, NegativeMassNamesTheLink) {
  const std::string urdf = oneJointUrdf(
      R"(<inertial><mass value="-2"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>)",
      kGoodLimit);
  expectThrowNaming<UrdfError>([&] { buildModelFromUrdfString(urdf); }, {"'arm'", "negative mass"});
}

// urdfdom returns a model after an unreadable number, with that element dropped (the link then had
// no inertia, or zero mass): refused, with urdfdom's own message.
TEST(BadInput, UnreadableNumbersAreErrorsNotMissingInertias) {
  for (const std::string& inertial :
       {std::string(R"(<inertial><mass value="1"/><inertia ixx="nan" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>)"),
        std::string(R"(<inertial><mass value="abc"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>)")}) {
    expectThrowNaming<UrdfError>([&] { buildModelFromUrdfString(oneJointUrdf(inertial, kGoodLimit), {}, "spliced.urdf"); },
                                 {"spliced.urdf", "urdfdom reported errors"});
  }
}

// Joint damping and friction are kept in the model but the rigid-body algorithms leave them out:
// a warning names the joints (a simulator that applies them differs by that torque).
TEST(BadInput, JointDampingTheDynamicsLeaveOutIsAWarningNamingTheJoint) {
  std::vector<std::string> warnings;
  UrdfOptions opt;
  opt.on_warning = [&](const std::string& w) { warnings.push_back(w); };
  const Model model =
      buildModelFromUrdfString(oneJointUrdf(kGoodInertial, kGoodLimit + R"(<dynamics damping="0.5" friction="0"/>)"), opt);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("'hinge'"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("damping"), std::string::npos) << warnings[0];
  EXPECT_EQ(model.joints[model.jointIndex("hinge")].damping, 0.5);
  warnings.clear();
  buildModelFromUrdfString(oneJointUrdf(kGoodInertial, kGoodLimit + R"(<dynamics damping="0" friction="0"/>)"), opt);
  EXPECT_TRUE(warnings.empty());
}

TEST(BadInput, InertiaNotPositiveSemiDefiniteNamesTheLink) {
  // Eigenvalues of [[1, 2, 0], [2, 1, 0], [0, 0, 1]] are -1, 1, 3.
  const std::string urdf = oneJointUrdf(
      R"(<inertial><mass value="1"/><inertia ixx="1" ixy="2" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>)",
      kGoodLimit);
  expectThrowNaming<UrdfError>([&] { buildModelFromUrdfString(urdf); }, {"'arm'", "positive semi-definite"});
}

TEST(BadInput, LowerAboveUpperLimitNamesTheJoint) {
  const std::string urdf = oneJointUrdf(kGoodInertial, R"(<limit lower="1" upper="-1" effort="1" velocity="1"/>)");
  expectThrowNaming<UrdfError>([&] { buildModelFromUrdfString(urdf); }, {"'hinge'", "lower limit"});
}

// Joints and links share marmot's frame names (URDF keeps them apart): a clash was
// "Model::addFrame: duplicate frame name" without the file or what clashed.
TEST(BadInput, AJointNamedLikeALinkNamesBothAndTheFile) {
  std::string urdf = oneJointUrdf(kGoodInertial, kGoodLimit);
  urdf.replace(urdf.find("name=\"hinge\""), 12, "name=\"arm\"");
  const TempFile file("joint_named_like_link.urdf", urdf);
  expectThrowNaming<UrdfError>([&] { buildModelFromUrdfFile(file.path()); },
                               {file.path(), "link 'arm' has the name of a joint"});
  std::string world = oneJointUrdf(kGoodInertial, kGoodLimit);
  world.replace(world.find("name=\"base\""), 11, "name=\"universe\"");
  world.replace(world.find("link=\"base\""), 11, "link=\"universe\"");
  expectThrowNaming<UrdfError>([&] { buildModelFromUrdfString(world, {}, "w.urdf"); },
                               {"w.urdf", "link 'universe' has the name of marmot's world frame"});
  std::string root = oneJointUrdf(kGoodInertial, kGoodLimit);
  root.replace(root.find("name=\"hinge\""), 12, "name=\"root_joint\"");
  UrdfOptions floating;
  floating.floating_base = true;
  expectThrowNaming<UrdfError>([&] { buildModelFromUrdfString(root, floating, "r.urdf"); },
                               {"r.urdf", "joint 'root_joint' has the name of marmot's floating-base joint"});
  EXPECT_NO_THROW(buildModelFromUrdfString(root, {}, "r.urdf"));  // without a floating base it is free
}

TEST(BadInput, ZeroAxisNamesTheJoint) {
  std::string urdf = oneJointUrdf(kGoodInertial, kGoodLimit);
  urdf.replace(urdf.find("0 0 1"), 5, "0 0 0");
  expectThrowNaming<UrdfError>([&] { buildModelFromUrdfString(urdf); }, {"'hinge'", "axis"});
}

TEST(BadInput, UnsupportedJointTypeNamesTheJoint) {
  const std::string urdf = oneJointUrdf(kGoodInertial, kGoodLimit, "planar");
  expectThrowNaming<UrdfError>([&] { buildModelFromUrdfString(urdf); }, {"'hinge'"});
}

TEST(BadInput, NonFiniteJointOriginNamesTheJoint) {
  // A NaN in an origin would make every placement below it NaN without a word. (urdfdom refuses
  // it and names the joint as "joint [hinge]".)
  const std::string urdf = oneJointUrdf(kGoodInertial, R"(<origin xyz="nan 0 0"/>)" + kGoodLimit);
  expectThrowNaming<UrdfError>([&] { buildModelFromUrdfString(urdf); }, {"hinge", "nan"});
}

// A negative velocity or effort limit is meaningless: refused, naming the joint (0 means "none").
TEST(BadInput, NegativeVelocityLimitNamesTheJoint) {
  const std::string urdf = oneJointUrdf(kGoodInertial, R"(<limit lower="-1" upper="1" effort="1" velocity="-3"/>)");
  expectThrowNaming<UrdfError>([&] { buildModelFromUrdfString(urdf); }, {"'hinge'", "velocity"});
}

TEST(BadInput, NegativeEffortLimitNamesTheJoint) {
  const std::string urdf = oneJointUrdf(kGoodInertial, R"(<limit lower="-1" upper="1" effort="-5" velocity="1"/>)");
  expectThrowNaming<UrdfError>([&] { buildModelFromUrdfString(urdf); }, {"'hinge'", "effort"});
}

// ---------------------------------------------------------------------------------------------
// Names and indices

TEST(BadInput, UnknownJointNameIsNamed) {
  const Model model = quietModel(false);
  expectThrowNaming<std::out_of_range>([&] { model.jointIndex("knee_of_nobody"); }, {"'knee_of_nobody'"});
}

TEST(BadInput, UnknownFrameNameIsNamed) {
  const Model model = quietModel(false);
  expectThrowNaming<std::out_of_range>([&] { model.frameIndex("gripper_tip_x"); }, {"'gripper_tip_x'"});
}

TEST(BadInput, FrameIndexOutOfRangeIsNamed) {
  const Model model = quietModel(false);
  Data<double> data(model);
  const VecX<double> q = neutralConfiguration(model), v = VecX<double>::Zero(model.nv);
  forwardKinematics<double>(model, data, q, v, v);
  computeJointJacobians<double>(model, data, q);
  Mat6X<double> J(6, model.nv);
  const std::string n = std::to_string(model.nframes());
  for (FrameIndex bad : {model.nframes(), -1}) {
    const std::string idx = "frame index " + std::to_string(bad);
    expectThrowNaming<std::out_of_range>([&] { frameJacobian<double>(model, data, bad, ReferenceFrame::Local, J); },
                                         {"frameJacobian", idx, n});
    expectThrowNaming<std::out_of_range>([&] { framePlacement<double>(model, data, bad); }, {"framePlacement", idx});
    expectThrowNaming<std::out_of_range>([&] { frameVelocity<double>(model, data, bad, ReferenceFrame::World); },
                                         {"frameVelocity", idx});
    expectThrowNaming<std::out_of_range>([&] { frameAcceleration<double>(model, data, bad, ReferenceFrame::World); },
                                         {"frameAcceleration", idx});
    expectThrowNaming<std::out_of_range>(
        [&] { frameClassicalAcceleration<double>(model, data, bad, ReferenceFrame::World); },
        {"frameClassicalAcceleration", idx});
    expectThrowNaming<std::out_of_range>([&] { frameJdotV<double>(model, data, bad, ReferenceFrame::World); },
                                         {"frameJdotV", idx});
    const FrameWrench<double> w{bad, Force<double>::Zero(), ReferenceFrame::Local};
    expectThrowNaming<std::out_of_range>(
        [&] { rnea<double>(model, data, q, v, v, std::span<const FrameWrench<double>>(&w, 1)); }, {"rnea", idx});
  }
}

TEST(BadInput, FrameJacobianWithWrongColumnCount) {
  const Model model = quietModel(false);
  Data<double> data(model);
  computeJointJacobians<double>(model, data, neutralConfiguration(model));
  Mat6X<double> J(6, model.nv + 1);
  expectThrowNaming<std::invalid_argument>(
      [&] { frameJacobian<double>(model, data, 0, ReferenceFrame::Local, J); },
      {"frameJacobian", "size " + std::to_string(model.nv + 1), "expected " + std::to_string(model.nv)});
}

// ---------------------------------------------------------------------------------------------
// Vector arguments: sizes, NaN, quaternions

TEST(BadInput, WrongSizeQVATauSayExpectedAndGot) {
  const Model model = quietModel(true);  // nq = 12, nv = 11
  Data<double> data(model);
  const VecX<double> q = neutralConfiguration(model), v = VecX<double>::Zero(model.nv);
  const VecX<double> q_short = q.head(model.nq - 1), v_long = VecX<double>::Zero(model.nv + 2);
  const std::string nq = "expected " + std::to_string(model.nq), nv = "expected " + std::to_string(model.nv);
  const std::string got_q = "size " + std::to_string(model.nq - 1), got_v = "size " + std::to_string(model.nv + 2);
  expectThrowNaming<std::invalid_argument>([&] { rnea<double>(model, data, q_short, v, v); }, {"rnea", "q", got_q, nq});
  expectThrowNaming<std::invalid_argument>([&] { rnea<double>(model, data, q, v_long, v); }, {"rnea", "v", got_v, nv});
  expectThrowNaming<std::invalid_argument>([&] { rnea<double>(model, data, q, v, v_long); }, {"rnea", "a", got_v, nv});
  expectThrowNaming<std::invalid_argument>([&] { aba<double>(model, data, q, v, v_long); }, {"aba", "tau", got_v, nv});
  expectThrowNaming<std::invalid_argument>([&] { crba<double>(model, data, q_short); }, {"crba", got_q, nq});
  expectThrowNaming<std::invalid_argument>([&] { forwardKinematics<double>(model, data, q_short); },
                                           {"forwardKinematics", got_q, nq});
  expectThrowNaming<std::invalid_argument>([&] { integrate(model, q, v_long); }, {"integrate", got_v, nv});
  expectThrowNaming<std::invalid_argument>([&] { difference(model, q, q_short); }, {"difference", got_q, nq});
  expectThrowNaming<std::invalid_argument>([&] { centerOfMass<double>(model, data, q_short); }, {got_q, nq});
  expectThrowNaming<std::invalid_argument>([&] { nonLinearEffects<double>(model, data, q, v_long); }, {got_v, nv});
}

TEST(BadInput, NaNInQNamesArgumentAndCoordinate) {
  const Model model = quietModel(true);
  Data<double> data(model);
  VecX<double> q = neutralConfiguration(model);
  const VecX<double> v = VecX<double>::Zero(model.nv);
  const int i = model.joints[model.jointIndex("elbow")].idx_q;
  q[i] = kNaN;
  expectThrowNaming<std::invalid_argument>([&] { rnea<double>(model, data, q, v, v); },
                                           {"rnea", "q[" + std::to_string(i) + "]", "elbow", "not finite"});
  q = neutralConfiguration(model);
  q[1] = kNaN;  // root_joint/y
  expectThrowNaming<std::invalid_argument>([&] { aba<double>(model, data, q, v, v); }, {"aba", "q[1]", "root_joint/y"});
}

TEST(BadInput, NaNInVNamesArgumentAndCoordinate) {
  const Model model = quietModel(true);
  Data<double> data(model);
  const VecX<double> q = neutralConfiguration(model);
  VecX<double> v = VecX<double>::Zero(model.nv);
  const int i = model.joints[model.jointIndex("slider")].idx_v;
  v[i] = kNaN;
  const VecX<double> zero = VecX<double>::Zero(model.nv);
  expectThrowNaming<std::invalid_argument>([&] { rnea<double>(model, data, q, v, zero); },
                                           {"rnea", "v[" + std::to_string(i) + "]", "slider"});
  expectThrowNaming<std::invalid_argument>([&] { forwardKinematics<double>(model, data, q, v); },
                                           {"forwardKinematics", "v[" + std::to_string(i) + "]", "slider"});
}

TEST(BadInput, NaNInANamesArgumentAndCoordinate) {
  const Model model = quietModel(true);
  Data<double> data(model);
  const VecX<double> q = neutralConfiguration(model), v = VecX<double>::Zero(model.nv);
  VecX<double> a = v;
  a[4] = kNaN;  // root_joint/wy
  expectThrowNaming<std::invalid_argument>([&] { rnea<double>(model, data, q, v, a); },
                                           {"rnea", "a[4]", "root_joint/wy"});
  expectThrowNaming<std::invalid_argument>([&] { forwardKinematics<double>(model, data, q, v, a); },
                                           {"forwardKinematics", "a[4]", "root_joint/wy"});
}

TEST(BadInput, NaNInTauNamesArgumentAndCoordinate) {
  const Model model = quietModel(true);
  Data<double> data(model);
  const VecX<double> q = neutralConfiguration(model), v = VecX<double>::Zero(model.nv);
  VecX<double> tau = v;
  const int i = model.joints[model.jointIndex("aux_yaw")].idx_v;
  tau[i] = std::numeric_limits<double>::infinity();
  expectThrowNaming<std::invalid_argument>([&] { aba<double>(model, data, q, v, tau); },
                                           {"aba", "tau[" + std::to_string(i) + "]", "aux_yaw"});
}

TEST(BadInput, NaNInExternalWrenchNamesTheFrame) {
  const Model model = quietModel(false);
  Data<double> data(model);
  const VecX<double> q = neutralConfiguration(model), v = VecX<double>::Zero(model.nv);
  const FrameWrench<double> w{model.frameIndex("tool"), Force<double>(Vec3<double>(0, kNaN, 0), Vec3<double>::Zero()),
                              ReferenceFrame::World};
  expectThrowNaming<std::invalid_argument>(
      [&] { aba<double>(model, data, q, v, v, std::span<const FrameWrench<double>>(&w, 1)); }, {"aba", "'tool'"});
}

TEST(BadInput, ZeroQuaternionNamesTheJoint) {
  const Model model = quietModel(true);
  Data<double> data(model);
  VecX<double> q = neutralConfiguration(model);
  q.segment<4>(3).setZero();
  const VecX<double> v = VecX<double>::Zero(model.nv);
  expectThrowNaming<std::invalid_argument>([&] { rnea<double>(model, data, q, v, v); },
                                           {"rnea", "'root_joint'", "zero norm"});
  expectThrowNaming<std::invalid_argument>([&] { forwardKinematics<double>(model, data, q); },
                                           {"forwardKinematics", "'root_joint'"});
  expectThrowNaming<std::invalid_argument>([&] { integrate(model, q, v); }, {"integrate", "'root_joint'"});
  expectThrowNaming<std::invalid_argument>([&] { normalizeConfiguration(model, q); },
                                           {"normalizeConfiguration", "'root_joint'"});
}

// ---------------------------------------------------------------------------------------------
// Dynamics that cannot be computed

TEST(BadInput, SingularMassMatrixInForwardDynamicsNamesTheJoint) {
  // A massless leaf link on a revolute joint: nothing resists that joint's acceleration.
  const std::string urdf = R"(<?xml version="1.0"?>
<robot name="massless_leaf">
  <link name="base"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="arm"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="arm">
    <inertial><origin xyz="0.2 0 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="tip_spinner" type="revolute">
    <parent link="arm"/><child link="tip"/>
    <origin xyz="0.4 0 0"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="tip"/>
</robot>)";
  std::vector<std::string> warnings;
  UrdfOptions opt;
  opt.on_warning = [&](const std::string& w) { warnings.push_back(w); };
  const Model model = buildModelFromUrdfString(urdf, opt);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("'tip'"), std::string::npos) << warnings[0];
  Data<double> data(model);
  const VecX<double> q = VecX<double>::Zero(model.nq), v = VecX<double>::Zero(model.nv);
  expectThrowNaming<std::domain_error>([&] { aba<double>(model, data, q, v, v); }, {"aba", "'tip_spinner'", "singular"});
  // The same for Jets (the check reads the value part).
  Data<Jet> data_jet(model);
  const VecX<Jet> qj = q.cast<Jet>(), vj = v.cast<Jet>();
  expectThrowNaming<std::domain_error>([&] { aba<Jet>(model, data_jet, qj, vj, vj); }, {"'tip_spinner'"});
}

TEST(BadInput, CenterOfMassOfMasslessModelIsAnError) {
  const std::string urdf = oneJointUrdf("", kGoodLimit);
  const Model model = quietModelFromString(urdf);
  Data<double> data(model);
  expectThrowNaming<std::domain_error>([&] { centerOfMass<double>(model, data, VecX<double>::Zero(model.nq)); },
                                       {"centerOfMass", "no mass"});
}

// Data made from one model and used with another would index past the end of its arrays: every
// algorithm checks that the Data matches the Model.
TEST(BadInput, DataFromAnotherModelIsRejected) {
  const Model small = quietModel(false);  // 6 joints
  const Model big = quietModel(true);     // 7 joints
  Data<double> data(small);
  const VecX<double> q = neutralConfiguration(big), v = VecX<double>::Zero(big.nv);
  expectThrowNaming<std::invalid_argument>([&] { rnea<double>(big, data, q, v, v); }, {"rnea", "Data"});
  expectThrowNaming<std::invalid_argument>([&] { forwardKinematics<double>(big, data, q); }, {"forwardKinematics", "Data"});
}

}  // namespace
}  // namespace marmot
