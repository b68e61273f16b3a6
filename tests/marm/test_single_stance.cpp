// The MARM single-stance scenario (problems/marm/single_stance.hpp, registry name
// marm-single-stance-1g): the problem as built (sockets, the least-effort start posture, the
// pivot guess, every term's Jacobian against finite differences), then a solve with the default
// backend: converged within every limit, and the dumped trajectory's inverse dynamics consistent
// with dynamics/ (tau recomputed from q, v, a, f; free-flyer rows below 1e-6), and the trajectory
// streamed into the MuJoCo robot by the executor (the Ceres backend: test_single_stance_ceres.cpp).
//
// Building runs the start-posture search (a few small Ipopt solves); each TEST builds once.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>

#include "dumped_dynamics.hpp"
#include "marmot/dynamics/kinematics.hpp"
#include "marmot/dynamics/urdf.hpp"
#include "marmot/executor/executor.hpp"
#include "marmot/executor/loop_clock.hpp"
#include "marmot/executor/mujoco_controller.hpp"
#include "marmot/executor/mujoco_simulation.hpp"
#include "marmot/executor/trajectory_csv.hpp"
#include "marmot/ocp/derivative_check.hpp"
#include "marmot/ocp/trajectory_io.hpp"
#include "marmot/ocp/transcription.hpp"
#include "marmot/problems/contact_trajectory.hpp"
#include "marmot/problems/marm/marm_scenarios.hpp"
#include "marmot/problems/marm/marm_urdf.hpp"
#include "marmot/problems/marm/single_stance.hpp"
#include "marmot/problems/problem_spec.hpp"
#include "marmot/solvers/solver.hpp"

namespace marmot::marm {
namespace {

TEST(SingleStance, BuiltProblemHasTheSocketsAFeasibleStartAndExactDerivatives) {
  SingleStanceSettings s;
  s.nodes = 6;
  const SingleStanceProblem built = buildSingleStance(singleStanceParameters(), s);
  // Sockets: an equilateral triangle of 1.5 m sides on the ground.
  EXPECT_NEAR((built.s1 - built.s0).norm(), 1.5, 1e-12);
  EXPECT_NEAR((built.s2 - built.s0).norm(), 1.5, 1e-12);
  EXPECT_NEAR((built.s2 - built.s1).norm(), 1.5, 1e-12);
  EXPECT_NEAR(built.s1.z(), 0.0, 1e-15);
  EXPECT_NEAR(built.model->totalMass(), 94.4 + 12.0, 1e-9);  // the tile rides on limb 3

  // The least-effort start posture holds the robot within the URDF efforts (co-designed links).
  std::cout << "[ start    ] effort ratio " << built.start.effort_ratio << " (" << built.start.worst_joint << "), "
            << built.start.converged << "/" << built.start.starts << " starts converged\n";
  EXPECT_LT(built.start.effort_ratio, 1.0);
  EXPECT_GE(built.start.converged, 1);

  // The guess: start and goal postures exact (the pivot about S0 is a rigid rotation about the
  // vertical), the blend towards the lifted posture in between nearly so.
  const ocp::Transcription nlp(*built.problem);
  const ocp::Solution guess = nlp.solution(nlp.initialPoint());
  const ocp::TermReport& lock = guess.term("stance_lock");
  EXPECT_LT(lock.violation.front(), 1e-6);
  EXPECT_LT(lock.violation.back(), 1e-6);
  EXPECT_LT(lock.maxViolation(), 1e-2);
  EXPECT_LT(guess.term("swing_start").maxViolation(), 1e-6);
  EXPECT_LT(guess.term("swing_goal").maxViolation(), 1e-6);
  EXPECT_LT(guess.term("joint_torque").violation.front(), 2.0);  // N m: within (1 - reserve) x effort + the start's slack
  // Node times: the cosine law s(t) = (1 - cos(pi t / T)) / 2 over the duration, so the path
  // (one node per step of s) spends longer on the first step than on a middle one.
  EXPECT_NEAR(guess.times.back(), s.duration, 1e-12);
  EXPECT_NEAR(guess.times[1], s.duration * std::acos(1.0 - 2.0 / 6) / M_PI, 1e-12);
  EXPECT_GT(guess.times[1] - guess.times[0], guess.times[4] - guess.times[3]);

  // Every term's Jacobian against central differences, except self-collision (checked where it
  // is smooth in tests/constraints: parallel faces give the distance a kink).
  ocp::DerivativeCheckOptions options;
  options.tolerance = 1e-5;
  for (const ocp::Term& t : built.problem->terms())
    if (t.name != "self_collision") options.terms.push_back(t.name);
  const ocp::DerivativeCheckReport report = ocp::checkDerivatives(nlp, nlp.initialPoint(), options);
  EXPECT_TRUE(report.ok) << report.summary();
  EXPECT_GT(report.columns_checked, 1000);
}

TEST(SingleStance, SolvesWithinEveryLimitAndDumpsConsistentInverseDynamics) {
  const problems::ProblemSpec& spec = problems::findProblem("marm-single-stance-1g");
  const problems::BuiltProblem built = spec.build({10, ""});
  EXPECT_EQ(built.integrator, "none");
  solvers::Options options;
  const solvers::Result r = solvers::makeSolver("ipopt")->solve(*built.problem, options);
  std::cout << "[ solve    ] " << solvers::toString(r.status) << " cost " << r.cost << " violation " << r.max_violation
            << " iterations " << r.iterations << " time " << r.time_s << " s\n";
  ASSERT_EQ(r.status, solvers::Status::Converged) << r.message;
  EXPECT_LE(r.max_violation, 1e-6);

  // The dump: q, w, and the Derived v, a, tau, f_arm_1_TCP on every node.
  const ocp::Solution traj = built.trajectory(r.solution);
  const SingleStanceSetup setup = singleStanceSetup(singleStanceParameters(), SingleStanceSettings{});
  const Model& m = *setup.model;
  const auto &q = traj["q"], &v = traj["v"];
  ASSERT_EQ(q.size(), 11u);
  EXPECT_TRUE(v.front().isZero(0.0));
  EXPECT_TRUE(v.back().isZero(0.0));
  const testing::DumpedDynamics dd = testing::recomputeDumpedDynamics(m, traj, {marmTcpFrame(1)});
  EXPECT_LT(dd.tau_error, 1e-9);
  EXPECT_LT(dd.base_residual, 1e-6);

  // Written and read back, the report holds every figure within its limit: hip and knee <= 200,
  // wrist <= 100 N m, SIROM loads, collision margin, tilt, clearance.
  const std::string path = testing::temporaryPath("marmot_single_stance_test.csv");
  const problems::TrajectoryReport report = testing::reportWritten(traj, spec.name, solvers::toString(r.status), path);
  int torque_rows = 0, sirom_rows = 0;
  for (const problems::ReportRow& row : report.rows) {
    EXPECT_TRUE(row.within()) << row.group << " / " << row.name << ": " << row.value << " vs " << row.limit << " ("
                              << row.detail << ")";
    if (row.group == "joint torque") {
      ++torque_rows;
      const bool wrist = row.name.back() >= '4';  // arm_i_joint_4..6: the wrist/ankle modules
      EXPECT_LE(row.value, wrist ? 100.0 : 200.0) << row.name;
    }
    if (row.group.rfind("SIROM", 0) == 0) ++sirom_rows;
  }
  EXPECT_EQ(torque_rows, 18);
  EXPECT_EQ(sirom_rows, 5);
  EXPECT_TRUE(report.withinLimits());

  // Streamed into the MuJoCo MARM (floating base, stance foot welded where it starts) with the
  // dumped feed-forward torques and the executor's default gains: the swing TCP ends within 2.5 mm
  // of the plan. The defaults come from the model (executor/default_gains.hpp): stiffness from the
  // effort limits (6667 / 3333 N m/rad, far above the ~830 N m/rad gravity stiffness of the robot
  // balanced on one foot), damping from the reflected inertia of the robot standing on the welded
  // foot, which the executor gets from the floating-base model.
  const std::string urdf_path = path + ".urdf";
  {
    std::ofstream u(urdf_path);
    u << built.urdf;
  }
  UrdfOptions fixed;
  fixed.on_warning = [](const std::string&) {};
  const Model arm_model = buildModelFromUrdfFile(urdf_path, fixed);
  const executor::LoadedTrajectory loaded = executor::loadTrajectoryCsv(path, arm_model);
  executor::MujocoSimulationOptions so;
  so.weld_link = marmTcpFrame(1);
  so.floating_base = true;
  for (int c = 0; c < 7; ++c) so.base_pose[c] = q.front()[c];
  for (int j = 0; j < loaded.trajectory.joints(); ++j)
    so.initial_positions.emplace_back(loaded.trajectory.joint_names[j], loaded.trajectory.q.front()[j]);
  executor::MujocoSimulation sim(urdf_path, loaded.trajectory.joint_names, so);
  executor::MujocoController robot(sim);
  executor::SimulatedClock clock;
  executor::ExecutorOptions eo;
  UrdfOptions floating = fixed;
  floating.floating_base = true;
  const Model standing = buildModelFromUrdfFile(urdf_path, floating);
  eo.model_gains.floating_model = &standing;
  eo.model_gains.welded_link = marmTcpFrame(1);
  executor::Executor ex(arm_model, robot, eo, &clock);
  const executor::ExecutorResult streamed = ex.run(loaded.trajectory);
  std::filesystem::remove(path);
  std::filesystem::remove(path + ".json");
  std::filesystem::remove(urdf_path);
  ASSERT_TRUE(streamed.completed()) << streamed.abort.text;
  Data<double> fk(m);
  forwardKinematics<double>(m, fk, q.back());
  const Vec3<double> planned = framePlacement<double>(m, fk, m.frameIndex(marmTcpFrame(2))).p;
  const double tcp_error = (sim.bodyPosition(marmTcpFrame(2)) - planned).norm();
  std::cout << "[ stream   ] gains " << streamed.gains.summary() << "\n[ stream   ] max joint tracking error "
            << streamed.max_tracking_error << " rad, swing TCP error at the goal " << tcp_error * 1e3 << " mm\n";
  EXPECT_LT(tcp_error, 2.5e-3);
  EXPECT_LT(streamed.max_tracking_error, 0.01);
}

}  // namespace
}  // namespace marmot::marm
