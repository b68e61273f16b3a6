// Model-derived joint gains (executor/default_gains.hpp) and the reflected inertia they use
// (executor/reflected_inertia.hpp), on a planar chain whose numbers can be checked by hand:
//
//   base (m0 at x = -0.5, I = 0.01 m0) -a- A (2 kg at 0.5, I = 0.01) -b- B (1 kg at 0.5, I = 0.01)
//   -c- tip (0.1 kg at 0.1, I = 0.001); foot: a massless frame at the end of B (x = 2 at q = 0).
//   Joints a, b, c about z at x = 0, 1, 2 (q = 0); effort limits 40, 10 and none (c is continuous).
//
// At q = 0 every centre of mass lies on the x axis, so a joint's reflected inertia is
// sum (I_i + m_i d_i^2) over the bodies it moves, d_i the distance from the joint.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "marmot/dynamics/urdf.hpp"
#include "marmot/executor/default_gains.hpp"
#include "marmot/executor/dry_run_controller.hpp"
#include "marmot/executor/executor.hpp"
#include "marmot/executor/mujoco_simulation.hpp"
#include "marmot/executor/reflected_inertia.hpp"

namespace marmot::executor {
namespace {

const std::vector<std::string> kJoints = {"a", "b", "c"};

std::string chainUrdf(double base_mass) {
  const auto link = [](const std::string& name, double m, double x, double I) {
    return "<link name=\"" + name + "\"><inertial><origin xyz=\"" + std::to_string(x) + " 0 0\"/><mass value=\"" +
           std::to_string(m) + "\"/><inertia ixx=\"" + std::to_string(I) + "\" iyy=\"" + std::to_string(I) +
           "\" izz=\"" + std::to_string(I) + "\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>";
  };
  return "<robot name=\"chain\">" + link("base", base_mass, -0.5, 0.01 * base_mass) + link("A", 2, 0.5, 0.01) +
         link("B", 1, 0.5, 0.01) + link("tip", 0.1, 0.1, 0.001) +
         "<link name=\"foot\"/>"
         "<joint name=\"a\" type=\"revolute\"><parent link=\"base\"/><child link=\"A\"/><axis xyz=\"0 0 1\"/>"
         "<limit lower=\"-3\" upper=\"3\" effort=\"40\" velocity=\"5\"/></joint>"
         "<joint name=\"b\" type=\"revolute\"><parent link=\"A\"/><child link=\"B\"/><origin xyz=\"1 0 0\"/>"
         "<axis xyz=\"0 0 1\"/><limit lower=\"-3\" upper=\"3\" effort=\"10\" velocity=\"5\"/></joint>"
         "<joint name=\"c\" type=\"continuous\"><parent link=\"B\"/><child link=\"tip\"/><origin xyz=\"1 0 0\"/>"
         "<axis xyz=\"0 0 1\"/></joint>"
         "<joint name=\"foot_joint\" type=\"fixed\"><parent link=\"B\"/><child link=\"foot\"/>"
         "<origin xyz=\"1 0 0\"/></joint></robot>";
}

Model chain(bool floating, double base_mass = 4.0) {
  UrdfOptions o;
  o.floating_base = floating;
  o.on_warning = [](const std::string&) {};
  return buildModelFromUrdfString(chainUrdf(base_mass), o);
}

/// q of the chain with the joints at (a, b, c), a free flyer at the identity.
Eigen::VectorXd at(const Model& m, const Eigen::Vector3d& joints) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nq);
  if (m.hasFreeFlyerRoot()) q[m.joints[1].idx_q + 6] = 1.0;  // qw
  for (int j = 0; j < 3; ++j) q[m.joints[m.jointIndex(kJoints[j])].idx_q] = joints[j];
  return q;
}

Eigen::Vector3d jointEntries(const Model& m, const Eigen::VectorXd& per_v) {
  Eigen::Vector3d out;
  for (int j = 0; j < 3; ++j) out[j] = per_v[m.joints[m.jointIndex(kJoints[j])].idx_v];
  return out;
}

JointTrajectory pose(const Eigen::Vector3d& q) {
  JointTrajectory t;
  t.joint_names = kJoints;
  t.times = {0.0, 1.0};
  t.q = {q, q};
  t.v = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  return t;
}

// Hand values at q = 0 (base mass 4): fixed base, joint a moves A, B, tip; b moves B, tip; c the tip.
const double kFixedA = (0.01 + 2 * 0.25) + (0.01 + 1 * 2.25) + (0.001 + 0.1 * 2.1 * 2.1);  // 3.212
const double kFixedB = (0.01 + 1 * 0.25) + (0.001 + 0.1 * 1.1 * 1.1);                     // 0.382
const double kTip = 0.001 + 0.1 * 0.1 * 0.1;                                              // 0.002
// Welded at the foot (on B): a and b lie between the foot and the base, so they move the other
// side: a the base (0.5 m away), b the base (1.5 m) and A (0.5 m). c still moves the tip.
const double kWeldedA = 0.04 + 4 * 0.25;                       // 1.04
const double kWeldedB = (0.04 + 4 * 1.5 * 1.5) + (0.01 + 2 * 0.25);  // 9.55

TEST(ReflectedInertia, FixedBaseIsTheMassMatrixDiagonal) {
  const Model m = chain(false);
  EXPECT_TRUE(jointEntries(m, reflectedInertia(m, at(m, {0, 0, 0}))).isApprox(Eigen::Vector3d(kFixedA, kFixedB, kTip), 1e-12));
  // a = 0.3, b = pi/2: B's centre is at (1, 0.5) from joint a, the tip's at (1, 1.1); the rotation
  // by a changes nothing.
  const double a = (0.01 + 2 * 0.25) + (0.01 + 1 * 1.25) + (0.001 + 0.1 * 2.21);
  const Eigen::Vector3d got = jointEntries(m, reflectedInertia(m, at(m, {0.3, M_PI / 2, 0})));
  EXPECT_NEAR(got[0], a, 1e-12);
  EXPECT_NEAR(got[1], kFixedB, 1e-12);
  EXPECT_NEAR(got[2], kTip, 1e-12);
}

TEST(ReflectedInertia, AWeldedFootMakesItsJointsMoveTheRestOfTheRobot) {
  const Model m = chain(true);
  const Eigen::Vector3d got = jointEntries(m, reflectedInertia(m, at(m, {0, 0, 0}), "foot"));
  EXPECT_NEAR(got[0], kWeldedA, 1e-10);
  EXPECT_NEAR(got[1], kWeldedB, 1e-10);
  EXPECT_NEAR(got[2], kTip, 1e-10);
  // Welding the base link is the fixed base again; the base's own rows are 0.
  const Eigen::VectorXd base = reflectedInertia(m, at(m, {0.3, M_PI / 2, 0}), "base");
  EXPECT_TRUE(base.head<6>().isZero(0.0));
  const Model fixed = chain(false);
  EXPECT_TRUE(jointEntries(m, base).isApprox(jointEntries(fixed, reflectedInertia(fixed, at(fixed, {0.3, M_PI / 2, 0}))),
                                             1e-10));
}

/// Two planar bodies on a hinge, floating free with zero momentum, centres on a line through the
/// hinge at r1 and r2 on either side: with A = I1 + mu r1^2, B = mu r1 r2, C = I2 + mu r2^2 and
/// mu = m1 m2 / (m1 + m2), the hinge sees (A C - B^2) / (A + 2 B + C).
double freeHinge(double m1, double r1, double I1, double m2, double r2, double I2) {
  const double mu = m1 * m2 / (m1 + m2), A = I1 + mu * r1 * r1, B = mu * r1 * r2, C = I2 + mu * r2 * r2;
  return (A * C - B * B) / (A + 2 * B + C);
}

TEST(ReflectedInertia, AFreeBaseTakesUpTheReaction) {
  const Model m = chain(true);
  const Eigen::Vector3d got = jointEntries(m, reflectedInertia(m, at(m, {0, 0, 0})));
  // Joint b: base + A (6 kg, centre at x = -1/6) against B + tip (1.1 kg, centre at 17/11).
  const double x1 = (4 * -0.5 + 2 * 0.5) / 6.0, x2 = (1 * 1.5 + 0.1 * 2.1) / 1.1;
  const double I1 = 0.04 + 4 * std::pow(-0.5 - x1, 2) + 0.01 + 2 * std::pow(0.5 - x1, 2);
  const double I2 = 0.01 + 1 * std::pow(1.5 - x2, 2) + 0.001 + 0.1 * std::pow(2.1 - x2, 2);
  EXPECT_NEAR(got[1], freeHinge(6, 1 - x1, I1, 1.1, x2 - 1, I2), 1e-10);
  // A base a million times heavier (and wider) nearly holds still: the fixed-base values (1.6e-4
  // relative error measured).
  const Model heavy = chain(true, 4e6);
  EXPECT_TRUE(jointEntries(heavy, reflectedInertia(heavy, at(heavy, {0, 0, 0})))
                  .isApprox(Eigen::Vector3d(kFixedA, kFixedB, kTip), 1e-3));
}

TEST(ReflectedInertia, BadInputIsNamed) {
  const Model fixed = chain(false), floating = chain(true);
  EXPECT_THROW(reflectedInertia(fixed, at(fixed, {0, 0, 0}), "foot"), std::invalid_argument);
  EXPECT_THROW(reflectedInertia(floating, at(floating, {0, 0, 0}), "hand"), std::invalid_argument);
  EXPECT_THROW(reflectedInertia(fixed, Eigen::VectorXd::Zero(2)), std::invalid_argument);
}

// MuJoCo as the measurement: the chain on its welded foot, gravity off, from rest; a small torque
// on one joint (the others free) accelerates the joints by M_w^-1 tau, M_w the joint-space
// inertia under the weld. The soft weld rings for about 0.1 s (measured: the acceleration within
// 1e-5 of its final value from 0.1 s on), so the acceleration is taken from the velocities at
// 0.14 and 0.16 s. Three such runs give M_w^-1; its inverse holds the reflected inertias.
TEST(ReflectedInertia, MatchesTheWeldedRobotInMujoco) {
  const std::string path = (std::filesystem::temp_directory_path() / "marmot_test_chain.urdf").string();
  {
    std::ofstream(path) << chainUrdf(4.0);
  }
  const Model m = chain(true);
  const Eigen::MatrixXd planned = standingJointInertia(m, at(m, {0, 0, 0}), "foot");
  Eigen::Matrix3d inverse;
  for (int j = 0; j < 3; ++j) {
    MujocoSimulationOptions o;
    o.floating_base = true;
    o.weld_link = "foot";
    o.gravity = false;
    MujocoSimulation sim(path, kJoints, o);
    std::vector<JointCommand> push(3);
    for (JointCommand& c : push) c.mode = kModeEffort;
    const double tau = 1e-3 * planned(j, j);
    push[j].effort = tau;
    sim.step(push, 0.14);
    const Eigen::VectorXd v1 = sim.v();
    sim.step(push, 0.02);
    inverse.col(j) = (sim.v() - v1) / (0.02 * tau);
  }
  std::filesystem::remove(path);
  EXPECT_TRUE(inverse.isApprox(planned.inverse(), 1e-4)) << inverse << "\nplanned\n" << planned.inverse();
  const Eigen::Vector3d measured = inverse.inverse().diagonal();
  const Model fixed = chain(false);
  std::cout << "reflected inertia on the welded foot: planned " << planned.diagonal().transpose() << ", MuJoCo "
            << measured.transpose() << " kg m^2 (fixed-base model: "
            << jointEntries(fixed, reflectedInertia(fixed, at(fixed, {0, 0, 0}))).transpose() << ")\n";
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(measured[j], planned(j, j), 1e-3 * planned(j, j)) << kJoints[j];
}

TEST(ModelGains, StiffnessFromTheEffortLimitDampingFromTheReflectedInertia) {
  const Model m = chain(false);
  const JointGains g = modelGains(m, kJoints, pose({0, 0, 0}), {}, {}, ModelGainOptions{});
  EXPECT_NEAR(g.stiffness[0], 40 / 0.03, 1e-9);  // the default saturation angle, 0.03 rad
  EXPECT_NEAR(g.stiffness[1], 10 / 0.03, 1e-9);
  EXPECT_EQ(g.stiffness[2], 100.0);  // c has no effort limit: the fallback pair
  EXPECT_NEAR(g.damping[0], 2 * std::sqrt(40 / 0.03 * kFixedA), 1e-9);
  EXPECT_NEAR(g.damping[1], 2 * std::sqrt(10 / 0.03 * kFixedB), 1e-9);
  EXPECT_EQ(g.damping[2], 5.0);
  EXPECT_EQ(g.stiffness_source[0], GainSource::EffortLimit);
  EXPECT_EQ(g.damping_source[1], GainSource::ReflectedInertia);
  EXPECT_EQ(g.damping_source[2], GainSource::Fallback);
  std::cout << g.summary() << "\n";
  EXPECT_NE(g.summary().find("stiffness 100 to 1333 N m/rad, damping 5 to 131 N m s/rad"), std::string::npos)
      << g.summary();

  // Standing on the welded foot, with another rule.
  const Model floating = chain(true);
  ModelGainOptions o;
  o.saturation_angle = 0.1;
  o.damping_ratio = 0.5;
  o.floating_model = &floating;
  o.welded_link = "foot";
  const JointGains w = modelGains(m, kJoints, pose({0, 0, 0}), {}, {}, o);
  EXPECT_NEAR(w.stiffness[0], 400, 1e-9);
  EXPECT_NEAR(w.damping[0], std::sqrt(400 * kWeldedA), 1e-9);
  EXPECT_NEAR(w.damping[1], std::sqrt(100 * kWeldedB), 1e-9);
  EXPECT_NEAR(w.inertia[1], kWeldedB, 1e-10);
}

TEST(ModelGains, GivenGainsWin) {
  const Model m = chain(false);
  // Stiffness given: the damping follows it on the reflected inertia, also for c.
  const JointGains k = modelGains(m, kJoints, pose({0, 0, 0}), Eigen::Vector3d(50, 60, 70), {}, ModelGainOptions{});
  EXPECT_EQ(k.stiffness, Eigen::Vector3d(50, 60, 70));
  EXPECT_NEAR(k.damping[1], 2 * std::sqrt(60 * kFixedB), 1e-9);
  EXPECT_NEAR(k.damping[2], 2 * std::sqrt(70 * kTip), 1e-9);
  const JointGains d = modelGains(m, kJoints, pose({0, 0, 0}), {}, Eigen::Vector3d(1, 2, 3), ModelGainOptions{});
  EXPECT_NEAR(d.stiffness[0], 40 / 0.03, 1e-9);
  EXPECT_EQ(d.damping, Eigen::Vector3d(1, 2, 3));

  // Through the executor: one value for every joint, per-joint values, or the model; run() sends
  // what gains() says.
  DryRunController robot(kJoints, Eigen::Vector3d::Zero());
  ExecutorOptions options;
  options.final_hold = 0;
  SimulatedClock clock;
  {
    Executor ex(m, robot, options, &clock);
    const ExecutorResult r = ex.run(pose({0, 0, 0}));
    ASSERT_TRUE(r.completed()) << r.abort.text;
    EXPECT_NEAR(robot.lastCommand().joints[0].stiffness, 40 / 0.03, 1e-9);
    EXPECT_NEAR(robot.lastCommand().joints[1].damping, 2 * std::sqrt(10 / 0.03 * kFixedB), 1e-9);
    EXPECT_EQ(r.gains.stiffness, ex.gains(pose({0, 0, 0})).stiffness);
  }
  options.stiffness = 0;
  options.damping = 0;
  options.damping_per_joint = Eigen::Vector3d(1, 2, 3);
  Executor ex(m, robot, options, &clock);
  const JointGains g = ex.gains(pose({0, 0, 0}));
  EXPECT_TRUE(g.stiffness.isZero(0.0));
  EXPECT_EQ(g.damping, Eigen::Vector3d(1, 2, 3));
}

TEST(ModelGains, BadOptionsAreNamed) {
  const Model m = chain(false);
  ModelGainOptions o;
  o.welded_link = "foot";  // without the floating model
  EXPECT_THROW(modelGains(m, kJoints, pose({0, 0, 0}), {}, {}, o), std::invalid_argument);
  o = {};
  o.saturation_angle = 0;
  EXPECT_THROW(modelGains(m, kJoints, pose({0, 0, 0}), {}, {}, o), std::invalid_argument);
  o = {};
  o.floating_model = &m;  // has no free flyer
  EXPECT_THROW(modelGains(m, kJoints, pose({0, 0, 0}), {}, {}, o), std::invalid_argument);
  EXPECT_THROW(modelGains(m, {"a", "knee"}, pose({0, 0, 0}), {}, {}, ModelGainOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace marmot::executor
