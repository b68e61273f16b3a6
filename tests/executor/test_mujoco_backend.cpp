// The in-process MuJoCo backend: gravity compensation from marmot alone (stiffness and damping
// zero), tracking with impedance + inverse-dynamics feed-forward, repeatability of cyclic reaches,
// and the weld that latches a link.
#include <gtest/gtest.h>

#include <cmath>

#include "executor/executor_fixtures.hpp"
#include "marmot/dynamics/kinematics.hpp"
#include "marmot/executor/executor.hpp"
#include "marmot/executor/mujoco_controller.hpp"

namespace marmot::executor {
namespace {

const std::vector<std::string> kJoints = {"shoulder", "elbow", "wrist"};

MujocoSimulationOptions startAt(const Eigen::Vector3d& q) {
  MujocoSimulationOptions o;
  for (int j = 0; j < 3; ++j) o.initial_positions.emplace_back(kJoints[j], q[j]);
  return o;
}

Eigen::VectorXd effortLimits() {
  const Model& m = test::planarArm();
  return Eigen::Vector3d(m.effort_limit[0], m.effort_limit[1], m.effort_limit[2]);
}

/// Holds q with zero gains for `seconds`; returns the largest joint drift (rad).
double drift(const Eigen::Vector3d& q, Feedforward ff, double seconds) {
  MujocoSimulation sim(test::planarArmUrdf(), kJoints, startAt(q));
  sim.setEffortLimits(effortLimits());
  MujocoController robot(sim);
  SimulatedClock clock;
  ExecutorOptions options;
  options.stiffness = 0;
  options.damping = 0;
  options.feedforward = ff;
  options.final_hold = 0;
  options.min_ramp_time = 0;
  options.safety.max_tracking_error = 10;  // measure the drift, do not abort on it
  options.safety.joint_limit_margin = 0;
  Executor executor(test::planarArm(), robot, options, &clock);
  const ExecutorResult r = executor.run(test::constantPose(kJoints, q, seconds));
  if (ff != Feedforward::None) EXPECT_TRUE(r.completed()) << r.abort.text;  // without, it falls to a limit
  return (sim.q() - q).cwiseAbs().maxCoeff();
}

TEST(MujocoBackend, GravityCompensationFromMarmotHoldsTheArm) {
  for (const Eigen::Vector3d q : {Eigen::Vector3d(0.3, -0.6, 0.2), Eigen::Vector3d(-1.0, 1.2, -0.5)}) {
    const double with = drift(q, Feedforward::GravityCompensation, 5.0);
    const double without = drift(q, Feedforward::None, 1.0);
    std::cout << "q = " << q.transpose() << ": drift over 5 s with g(q) feed-forward " << with * 180 / M_PI
              << " deg; without, over 1 s: " << without * 180 / M_PI << " deg\n";
    EXPECT_LT(with, 1.0 * M_PI / 180);   // the paper's criterion: below 1 degree over 5 s
    EXPECT_GT(without, 10.0 * M_PI / 180);  // the test is not vacuous: the arm falls without it
  }
}

TEST(MujocoBackend, TracksAMoveWithImpedanceAndInverseDynamics) {
  const Eigen::Vector3d q0(0.1, -0.2, 0.3), q1(0.9, -1.1, 0.8);
  MujocoSimulation sim(test::planarArmUrdf(), kJoints, startAt(q0));
  sim.setEffortLimits(effortLimits());
  MujocoController robot(sim);
  SimulatedClock clock;
  ExecutorOptions options;  // feed-forward: inverse dynamics
  // Gains for the link inertias (the hand's is ~2e-3 kg m^2: damping 5 would be stiff for the
  // 0.5 ms explicit simulation step).
  options.stiffness_per_joint = Eigen::Vector3d(200, 100, 10);
  options.damping_per_joint = Eigen::Vector3d(10, 5, 0.2);
  Executor executor(test::planarArm(), robot, options, &clock);
  const ExecutorResult r = executor.run(test::restToRest(kJoints, q0, q1, 1.5, 31));
  std::cout << r.summary() << "\n";
  ASSERT_TRUE(r.completed()) << r.abort.text;
  EXPECT_LT(r.max_tracking_error, 2e-3);  // rad, over the move and the final hold
  EXPECT_LT((sim.q() - q1).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_EQ(sim.saturatedSteps(), 0u);
}

TEST(MujocoBackend, TenCyclicReachesEndInsideA012mmRadius) {
  const Eigen::Vector3d home(0.2, -0.3, 0.1), target(1.0, -1.4, 0.9);
  MujocoSimulation sim(test::planarArmUrdf(), kJoints, startAt(home));
  sim.setEffortLimits(effortLimits());
  MujocoController robot(sim);
  SimulatedClock clock;
  ExecutorOptions options;
  options.final_hold = 0.5;
  options.stiffness_per_joint = Eigen::Vector3d(200, 100, 10);
  options.damping_per_joint = Eigen::Vector3d(10, 5, 0.2);
  std::vector<Eigen::Vector3d> tcp;
  for (int cycle = 0; cycle < 10; ++cycle) {
    Executor out(test::planarArm(), robot, options, &clock);
    ASSERT_TRUE(out.run(test::restToRest(kJoints, home, target, 1.0, 21)).completed());
    tcp.push_back(sim.bodyPosition("tool0"));
    Executor back(test::planarArm(), robot, options, &clock);
    ASSERT_TRUE(back.run(test::restToRest(kJoints, target, home, 1.0, 21)).completed());
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : tcp) mean += p / 10.0;
  double radius = 0;
  for (const auto& p : tcp) radius = std::max(radius, (p - mean).norm());
  // Accuracy against marmot's forward kinematics of the target.
  const Model& model = test::planarArm();
  Data<double> data(model);
  forwardKinematics(model, data, Eigen::VectorXd(target));
  const Eigen::Vector3d planned = framePlacement(model, data, model.frameIndex("tool0")).p;
  std::cout << "10 reaches: TCP repeatability radius " << radius * 1e3 << " mm; mean distance to the planned TCP "
            << (mean - planned).norm() * 1e3 << " mm\n";
  EXPECT_LT(radius, 0.12e-3);
  EXPECT_LT((mean - planned).norm(), 1e-3);
}

TEST(MujocoBackend, AWeldLatchesALinkWhereItStarts) {
  const Eigen::Vector3d q(0.4, -0.9, 0.5);
  MujocoSimulationOptions options = startAt(q);
  options.weld_link = "hand";
  MujocoSimulation welded(test::planarArmUrdf(), kJoints, options);
  MujocoSimulation free(test::planarArmUrdf(), kJoints, startAt(q));
  ASSERT_EQ(welded.equalityCount(), 1);
  const Eigen::Vector3d hand0 = welded.bodyPosition("hand"), tool0 = welded.bodyPosition("tool0");
  std::vector<JointCommand> push(3);
  for (int j = 0; j < 3; ++j) {
    push[j].mode = kModeEffort;
    push[j].effort = (j % 2 ? -2.0 : 3.0);
  }
  welded.step(push, 1.0);
  free.step(push, 1.0);
  const double moved = (welded.bodyPosition("hand") - hand0).norm();
  const double tool_moved = (welded.bodyPosition("tool0") - tool0).norm();  // also checks orientation
  const double free_moved = (free.bodyPosition("hand") - hand0).norm();
  std::cout << "welded hand moved " << moved * 1e3 << " mm (tool0 " << tool_moved * 1e3 << " mm) under gravity and "
            << "pushing torques; without the weld " << free_moved * 1e3 << " mm\n";
  EXPECT_LT(moved, 1e-3);
  EXPECT_LT(tool_moved, 1e-3);
  EXPECT_GT(free_moved, 0.1);
}

TEST(MujocoBackend, BadInputIsNamed) {
  try {
    MujocoSimulation sim(test::planarArmUrdf(), {"shoulder", "knee"});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no joint 'knee'"), std::string::npos) << e.what();
  }
  MujocoSimulationOptions o;
  o.weld_link = "foot";
  try {
    MujocoSimulation sim(test::planarArmUrdf(), kJoints, o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot weld link 'foot'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace marmot::executor
